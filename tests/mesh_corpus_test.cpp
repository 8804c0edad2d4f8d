// Meshes as users have them, from two public corpora: every file of Debian's CGAL data set
// (/usr/share/doc/libcgal-dev/data.tar.gz, package libcgal-demo) and of the npm package
// stl-models (installed into the build folder from tests/data/stl_models). Each mesh file loads
// to a mesh with the invariants every consumer relies on, or is refused with a reason a user can
// act on: the refusals are listed here, each with its reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "trigrasp/error.h"
#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp {
namespace {

namespace fs = std::filesystem;

// What every consumer of a TriangleMesh relies on.
void ExpectUsable(const TriangleMesh& mesh, const std::string& name) {
  ASSERT_GT(mesh.num_faces(), 0) << name;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    ASSERT_NEAR(mesh.face_normals().row(f).norm(), 1.0, 1e-9) << name << " face " << f;
    for (int e = 0; e < 3; ++e) {
      const int g = mesh.neighbours()(f, e);
      if (g == kNoFace) continue;
      const auto back = mesh.neighbours().row(g);
      ASSERT_TRUE(back(0) == f || back(1) == f || back(2) == f) << name << " face " << f;
    }
  }
  EXPECT_TRUE(mesh.center_of_mass().allFinite()) << name;
  EXPECT_GT(mesh.max_radius(), 0.0) << name;
  EXPECT_EQ(mesh.closed(), mesh.diagnostics().boundary_edges == 0) << name;
  EXPECT_EQ(mesh.volume().has_value(),
            mesh.closed() || mesh.center_of_mass_basis() == CenterOfMassBasis::kVolumeFilledHoles)
      << name;
}

bool IsMeshFile(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".off" || ext == ".obj" || ext == ".stl" || ext == ".ply";
}

struct Outcome {
  int accepted = 0, repaired = 0;
  std::map<std::string, std::string> refused;  // relative path -> reason (without the path)
};

// Loads every regular file under `root` (paths relative to it, sorted).
Outcome LoadEvery(const fs::path& root) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  Outcome out;
  for (const fs::path& path : files) {
    const std::string name = fs::relative(path, root).string();
    try {
      const TriangleMesh mesh = LoadMesh(path.string());
      ExpectUsable(mesh, name);
      ++out.accepted;
      const MeshDiagnostics& d = mesh.diagnostics();
      out.repaired += d.non_manifold_edges_split + d.vertices_merged_within_tolerance +
                          d.inner_faces_dropped + d.faces_skipped_short >
                      0;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path.string() + ": ", 0), 0u) << what;
      out.refused[name] = what.substr(path.string().size() + 2);
    }
  }
  return out;
}

TEST(MeshCorpus, EveryFileOfCgalsDataSetLoadsOrIsRefusedWithAReason) {
  const std::string archive = "/usr/share/doc/libcgal-dev/data.tar.gz";
  if (!fs::exists(archive)) GTEST_SKIP() << archive << " is missing: install Debian's libcgal-demo";
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("trigrasp-cgal-data-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(std::system(("tar -xzf " + archive + " -C '" + dir.string() + "'").c_str()), 0);
  const Outcome out = LoadEvery(dir / "data");
  fs::remove_all(dir);
  // Point sets (no faces), and the files of other formats.
  const std::vector<std::string> point_sets = {
      "meshes/b9.ply",         "points_3/b9_training.ply", "points_3/ball.ply",
      "points_3/building.ply", "points_3/circles.ply",     "points_3/colors.ply",
      "points_3/example.ply",  "points_3/hippo1.ply",      "points_3/hippo2.ply",
      "points_3/kitten.off",   "points_3/oni.ply",         "points_3/spheres.ply"};
  int other_formats = 0;
  for (const auto& [name, reason] : out.refused) {
    if (!IsMeshFile(name)) {
      EXPECT_THAT(reason, ::testing::StartsWith("unknown mesh format '")) << name;
      ++other_formats;
      continue;
    }
    EXPECT_EQ(reason, "no faces") << name;
    EXPECT_NE(std::find(point_sets.begin(), point_sets.end(), name), point_sets.end()) << name;
  }
  EXPECT_EQ(static_cast<int>(out.refused.size()) - other_formats,
            static_cast<int>(point_sets.size()));
  EXPECT_EQ(out.accepted, 142);
  EXPECT_GT(out.repaired, 0);  // diplodocus.off, whose two non-manifold edges are split
  std::printf(
      "CGAL's data set: %d meshes loaded (%d repaired beyond the plain repairs), %zu "
      "point sets refused, %d files of other formats\n",
      out.accepted, out.repaired, point_sets.size(), other_formats);
}

// The build folder's copy of the stl-models package (npm ci from tests/data/stl_models), or an
// empty path with the reason in *why.
fs::path StlModels(std::string* why) {
  const fs::path work = fs::current_path() / "stl_models";
  const fs::path package = work / "node_modules" / "stl-models";
  if (fs::exists(package / "package.json")) return package;
  if (std::system("command -v npm > /dev/null 2>&1") != 0) {
    *why = "npm is not installed (apt-get install npm)";
    return {};
  }
  fs::create_directories(work);
  const fs::path source = fs::path(TRIGRASP_TEST_DATA) / "stl_models";
  for (const char* file : {"package.json", "package-lock.json"})
    fs::copy_file(source / file, work / file, fs::copy_options::overwrite_existing);
  const std::string command = "cd '" + work.string() +
                              "' && npm ci --ignore-scripts --no-audit --no-fund "
                              "--loglevel=error > npm.log 2>&1";
  if (std::system(command.c_str()) != 0 || !fs::exists(package / "package.json")) {
    *why = "npm ci failed (no network?), see " + (work / "npm.log").string();
    return {};
  }
  return package;
}

TEST(MeshCorpus, EveryFileOfTheStlModelsPackageLoadsOrIsRefusedWithAReason) {
  std::string why;
  const fs::path package = StlModels(&why);
  if (package.empty()) GTEST_SKIP() << why;
  Outcome out = LoadEvery(package);
  // The package's own files beside its models.
  for (auto it = out.refused.begin(); it != out.refused.end();)
    it = IsMeshFile(it->first) ? std::next(it) : out.refused.erase(it);
  const std::map<std::string, std::string> expected = {
      {"broken/empty.stl", "empty file"},
      {"broken/fourVertices.ascii.stl",
       "cannot parse STL: facet 0 has more than 3 vertices (an STL facet is a triangle)"},
      {"broken/quad.ascii.stl",
       "cannot parse STL: facet 0 has more than 3 vertices (an STL facet is a triangle)"},
      {"broken/incorrectFaceCounter.bin.stl",
       "cannot parse STL: truncated: the header promises 66 triangles (3384 bytes), the file has "
       "284 bytes"},
      {"broken/missingEndsolid.ascii.stl", "cannot parse STL: truncated ASCII STL (no 'endsolid')"},
      {"misc/faceless.ascii.stl", "no faces"},
  };
  EXPECT_EQ(out.refused, expected);
  // Among the accepted: a facet of two vertices skipped (twoVertices), the bunny and the gear.
  EXPECT_EQ(out.accepted, 29);
  std::printf("stl-models: %d files loaded, %zu refused\n", out.accepted, out.refused.size());
}

}  // namespace
}  // namespace trigrasp
