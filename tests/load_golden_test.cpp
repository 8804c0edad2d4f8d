// The loader's output, bit for bit: every mesh of datasets/meshes, and the five paper meshes
// written in each format the loader reads, load to the vertices, faces and derived quantities
// recorded here (a 64-bit FNV-1a hash of all of them). The hashes were recorded with the loader
// built on CGAL's readers and a CGAL Surface_mesh; the fast readers and the plain adjacency that
// replaced them must not change a bit, and neither must the repairs added since (the tolerance
// merge, the split of non-manifold edges), which find nothing to do on these meshes.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tests/mesh_encodings.h"
#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp {
namespace {

namespace fs = std::filesystem;

class Fnv {
 public:
  void Bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 1099511628211ull;
  }
  template <typename T>
  void Value(const T& x) {
    Bytes(&x, sizeof(T));
  }
  template <typename Matrix>
  void Matrix_(const Matrix& m) {
    Value(static_cast<std::int64_t>(m.rows()));
    Value(static_cast<std::int64_t>(m.cols()));
    Bytes(m.data(), sizeof(typename Matrix::Scalar) * m.size());
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

std::uint64_t Hash(const TriangleMesh& mesh) {
  Fnv h;
  h.Matrix_(mesh.vertices());
  h.Matrix_(mesh.faces());
  h.Matrix_(mesh.face_normals());
  h.Matrix_(mesh.face_areas());
  h.Matrix_(mesh.area_cdf());
  h.Bytes(mesh.area_guide().data(), sizeof(int) * mesh.area_guide().size());
  h.Matrix_(mesh.neighbours());
  h.Bytes(mesh.patch_ids().data(), sizeof(int) * mesh.patch_ids().size());
  h.Value(mesh.area());
  h.Value(mesh.volume().value_or(-1.0));
  h.Matrix_(mesh.center_of_mass());
  h.Value(mesh.max_radius());
  h.Matrix_(mesh.bbox_min());
  h.Matrix_(mesh.bbox_max());
  const MeshDiagnostics& d = mesh.diagnostics();
  for (const int x :
       {d.input_vertices, d.input_polygons, d.polygons_triangulated, d.degenerate_faces_dropped,
        d.duplicate_vertices_merged, d.non_manifold_vertices, d.boundary_edges, d.components,
        static_cast<int>(d.reoriented), d.duplicate_faces_dropped})
    h.Value(x);
  return h.value();
}

std::string TempDir() {
  const fs::path dir = fs::path(::testing::TempDir()) / "trigrasp_load_golden";
  fs::create_directories(dir);
  return dir.string();
}

const std::map<std::string, std::uint64_t>& Golden() {
  static const std::map<std::string, std::uint64_t> kGolden = {
#include "load_golden.inc"
  };
  return kGolden;
}

// The repairs a strict load would not make (LoadOptions): none of them touches these meshes, so
// the repairing default reads them as the strict loader does (the hashes hold either way).
void ExpectNoNewRepair(const TriangleMesh& mesh, const std::string& name) {
  const MeshDiagnostics& d = mesh.diagnostics();
  EXPECT_EQ(d.vertices_merged_within_tolerance, 0) << name;
  EXPECT_EQ(d.non_manifold_edges_split, 0) << name;
  EXPECT_EQ(d.one_sided_edges_cut, 0) << name;
  EXPECT_EQ(d.inner_faces_dropped, 0) << name;
  EXPECT_EQ(d.faces_skipped_short, 0) << name;
  EXPECT_EQ(d.line_elements_ignored + d.point_elements_ignored, 0) << name;
  EXPECT_EQ(d.holes_filled, 0) << name;
}

TEST(LoadMesh, EveryDatasetMeshAndEveryEncodingLoadsBitIdentically) {
  const std::string dir = TempDir();
  std::map<std::string, std::uint64_t> got;
  const fs::path meshes = fs::path(TRIGRASP_SOURCE_DIR) / "datasets" / "meshes";
  for (const fs::path& folder : {meshes, meshes / "native"}) {
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.path().extension() != ".off") continue;
      const std::string name = fs::relative(entry.path(), meshes).string();
      const TriangleMesh mesh = LoadMesh(entry.path().string());
      got[name] = Hash(mesh);
      ExpectNoNewRepair(mesh, name);
      LoadOptions strict;
      strict.strict = true;
      EXPECT_EQ(Hash(LoadMesh(entry.path().string(), {}, strict)), got[name]) << name;
      if (folder != meshes) continue;
      const std::string stem = dir + "/" + entry.path().stem().string();
      testing_meshes::WriteEncodings(mesh, stem);
      for (const char* suffix :
           {".obj", "_ascii.ply", "_binary.ply", "_ascii.stl", "_binary.stl"}) {
        const std::string encoded = entry.path().stem().string() + suffix;
        const TriangleMesh loaded = LoadMesh(stem + suffix);
        got[encoded] = Hash(loaded);
        ExpectNoNewRepair(loaded, encoded);
        EXPECT_EQ(Hash(LoadMesh(stem + suffix, {}, strict)), got[encoded]) << encoded;
      }
    }
  }
  if (std::getenv("TRIGRASP_PRINT_GOLDEN") != nullptr) {
    for (const auto& [name, hash] : got)
      std::printf("{\"%s\", 0x%016llxull},\n", name.c_str(), static_cast<unsigned long long>(hash));
  }
  EXPECT_EQ(got.size(), Golden().size());
  for (const auto& [name, hash] : Golden()) {
    ASSERT_TRUE(got.count(name)) << name;
    EXPECT_EQ(got[name], hash) << name;
  }
}

}  // namespace
}  // namespace trigrasp
