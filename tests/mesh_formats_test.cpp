// The same object in every format and encoding the loader reads (OFF, OBJ with what else an OBJ
// holds, ASCII and binary STL, ASCII PLY and binary PLY of both byte orders with extra
// properties, lists and elements) loads to the same mesh and plans the same grasp for a seed.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/read_soup.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

namespace fs = std::filesystem;

std::string Full(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", x);
  return text;
}

// A closed, non-convex solid: a torus (24 x 12 quads, 576 triangles) whose tube radius varies
// with a seeded noise per vertex, its coordinates float32 values (so that STL holds them
// exactly).
struct Object {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;
};

// x rounded to float32. Through a volatile: GCC 12's vectorizer drops a narrowing to float that
// is widened again at once (at -O2 and above, in the loop below).
double Float32(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

Object Torus(std::uint64_t seed) {
  constexpr int kAround = 24, kTube = 12;
  Rng rng(seed);
  Object o;
  for (int i = 0; i < kAround; ++i)
    for (int j = 0; j < kTube; ++j) {
      const double u = 2.0 * M_PI * i / kAround, v = 2.0 * M_PI * j / kTube;
      const double r = 0.35 * (1.0 + 0.2 * (Uniform01(rng) - 0.5));
      const double p[3] = {(1.0 + r * std::cos(v)) * std::cos(u),
                           (1.0 + r * std::cos(v)) * std::sin(u), r * std::sin(v)};
      o.points.push_back({Float32(p[0] + 0.25), Float32(p[1] - 0.5), Float32(p[2] + 0.125)});
    }
  const auto at = [](int i, int j) { return (i % kAround) * kTube + (j % kTube); };
  for (int i = 0; i < kAround; ++i)
    for (int j = 0; j < kTube; ++j) {
      o.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      o.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return o;
}

template <typename T>
void Put(std::string& s, T x, bool big_endian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &x, sizeof(T));  // little-endian host
  if (big_endian)
    for (int i = static_cast<int>(sizeof(T)) - 1; i >= 0; --i) s += bytes[i];
  else
    s.append(bytes, sizeof(T));
}

std::string Off(const Object& o) {
  std::string s =
      "OFF\n" + std::to_string(o.points.size()) + " " + std::to_string(o.triangles.size()) + " 0\n";
  for (const auto& p : o.points) s += Full(p[0]) + " " + Full(p[1]) + " " + Full(p[2]) + "\n";
  for (const auto& t : o.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
         "\n";
  return s;
}

// With texture coordinates and normals per corner, groups, smoothing, a polyline (l), a point
// element (p), comments and faces continued on the next line.
std::string Obj(const Object& o) {
  std::string s = "# a torus\nmtllib torus.mtl\no torus\n";
  for (const auto& p : o.points)
    s += "v " + Full(p[0]) + " " + Full(p[1]) + " " + Full(p[2]) + "\n";
  s += "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\ng ring\ns 1\nusemtl metal\nl 1 2 3 4\np 5\n";
  for (std::size_t f = 0; f < o.triangles.size(); ++f) {
    const auto& t = o.triangles[f];
    s += "f " + std::to_string(t[0] + 1) + "/1/1 " + std::to_string(t[1] + 1) + "/2/1";
    s += f % 7 == 0 ? " \\\n  " : " ";
    s += std::to_string(t[2] + 1) + "/3/1\n";
  }
  return s;
}

std::string StlAscii(const Object& o) {
  std::string s = "solid torus\n";
  for (const auto& t : o.triangles) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (const int v : t)
      s += "      vertex " + Full(o.points[v][0]) + " " + Full(o.points[v][1]) + " " +
           Full(o.points[v][2]) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid torus\n";
}

std::string StlBinary(const Object& o) {
  std::string s(80, ' ');
  Put<std::uint32_t>(s, static_cast<std::uint32_t>(o.triangles.size()), false);
  for (const auto& t : o.triangles) {
    for (int k = 0; k < 3; ++k) Put<float>(s, 0.0f, false);
    for (const int v : t)
      for (int k = 0; k < 3; ++k) Put<float>(s, static_cast<float>(o.points[v][k]), false);
    Put<std::uint16_t>(s, 0, false);
  }
  return s;
}

// ASCII: a colour before x, y, z, a normal and a list after; an element between the vertices and
// the faces; per face a list of texture coordinates and flags; an element of edges at the end.
std::string PlyAscii(const Object& o) {
  std::string s =
      "ply\nformat ascii 1.0\ncomment written by a test\nelement vertex " +
      std::to_string(o.points.size()) +
      "\nproperty uchar red\nproperty double x\nproperty double y\nproperty double z\n"
      "property float nx\nproperty float ny\nproperty float nz\nproperty list uchar float uv\n"
      "element material 1\nproperty float shine\nelement face " +
      std::to_string(o.triangles.size()) +
      "\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\n"
      "property int flags\nelement edge 2\nproperty int vertex1\nproperty int vertex2\n"
      "end_header\n";
  for (std::size_t v = 0; v < o.points.size(); ++v)
    s += "200 " + Full(o.points[v][0]) + " " + Full(o.points[v][1]) + " " + Full(o.points[v][2]) +
         " 0 0 1 " + (v % 2 ? "2 0.5 0.25" : "0") + "\n";
  s += "0.5\n";
  for (const auto& t : o.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
         " 6 0 0 1 0 0 1 7\n";
  return s + "0 1\n1 2\n";
}

// Binary: x, y, z as float between a colour and a short, a list of unsigned shorts per vertex;
// per face flags before the indices (uint8 counts, uint32 indices) and a list of doubles after.
std::string PlyBinary(const Object& o, bool big_endian) {
  std::string s = std::string("ply\nformat ") +
                  (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex " + std::to_string(o.points.size()) +
                  "\nproperty uchar red\nproperty float x\nproperty float y\nproperty float z\n"
                  "property short s\nproperty list uchar ushort wedges\nelement face " +
                  std::to_string(o.triangles.size()) +
                  "\nproperty uchar flags\nproperty list uint8 uint32 vertex_indices\n"
                  "property list uchar double texcoord\nend_header\n";
  for (std::size_t v = 0; v < o.points.size(); ++v) {
    Put<std::uint8_t>(s, 200, big_endian);
    for (int k = 0; k < 3; ++k) Put<float>(s, static_cast<float>(o.points[v][k]), big_endian);
    Put<std::int16_t>(s, -7, big_endian);
    Put<std::uint8_t>(s, static_cast<std::uint8_t>(v % 3), big_endian);
    for (std::size_t k = 0; k < v % 3; ++k) Put<std::uint16_t>(s, 65535, big_endian);
  }
  for (const auto& t : o.triangles) {
    Put<std::uint8_t>(s, 1, big_endian);
    Put<std::uint8_t>(s, 3, big_endian);
    for (const int v : t) Put<std::uint32_t>(s, static_cast<std::uint32_t>(v), big_endian);
    Put<std::uint8_t>(s, 2, big_endian);
    Put<double>(s, 0.25, big_endian);
    Put<double>(s, 0.75, big_endian);
  }
  return s;
}

PlanResult Plan(const TriangleMesh& mesh) {
  PlannerOptions options;
  options.K = 40;
  options.restarts = 4;
  options.seed = 17;
  options.threads = 1;
  const MeshSurface surface(mesh);
  return PlanGrasp(surface, MeshGraspModel(mesh, 0.5, 8), options);
}

std::string FormatOf(const std::string& name) {
  std::string ext = fs::path(name).extension().string().substr(1);
  for (char& c : ext) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return ext;
}

TEST(MeshFormats, TheSameObjectInEveryFormatLoadsToTheSameMeshAndPlansTheSameGrasp) {
  const fs::path dir = fs::path(::testing::TempDir()) / "trigrasp_mesh_formats";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Object torus = Torus(424242);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"torus.off", Off(torus)},
      {"torus.obj", Obj(torus)},
      {"torus_ascii.stl", StlAscii(torus)},
      {"torus_binary.stl", StlBinary(torus)},
      {"torus_ascii.ply", PlyAscii(torus)},
      {"torus_little.ply", PlyBinary(torus, false)},
      {"torus_big.ply", PlyBinary(torus, true)},
  };
  std::optional<TriangleMesh> reference;
  std::optional<PlanResult> reference_plan;
  for (const auto& [name, bytes] : files) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    const TriangleMesh mesh = LoadMesh(path);
    const MeshDiagnostics& d = mesh.diagnostics();
    // Nothing to repair, the same read without the repairs.
    EXPECT_EQ(d.degenerate_faces_dropped + d.duplicate_faces_dropped + d.faces_skipped_short +
                  d.vertices_merged_within_tolerance + d.non_manifold_edges_split +
                  d.non_manifold_vertices,
              0)
        << name;
    LoadOptions strict;
    strict.strict = true;
    const TriangleMesh exact = LoadMesh(path, {}, strict);
    EXPECT_EQ(exact.vertices(), mesh.vertices()) << name;
    EXPECT_EQ(exact.faces(), mesh.faces()) << name;
    if (name == "torus.obj") {
      EXPECT_EQ(d.line_elements_ignored, 1);
      EXPECT_EQ(d.point_elements_ignored, 1);
    }
    // When the one pass reads the file, it reads what the reference reads.
    const std::optional<PolygonSoup> fast = internal::ReadPolygonSoupFast(bytes, FormatOf(name));
    if (fast) {
      const PolygonSoup slow = internal::ReadPolygonSoupReference(path);
      EXPECT_EQ(fast->points, slow.points) << name;
      EXPECT_EQ(fast->indices, slow.indices) << name;
      EXPECT_EQ(fast->starts, slow.starts) << name;
    }
    const PlanResult plan = Plan(mesh);
    if (!reference) {
      EXPECT_TRUE(mesh.closed());
      EXPECT_EQ(mesh.num_vertices(), 288);
      EXPECT_EQ(mesh.num_faces(), 576);
      EXPECT_GT(plan.q, 0.0);
      reference = mesh;
      reference_plan = plan;
      continue;
    }
    const TriangleMesh& r = *reference;
    EXPECT_EQ(mesh.num_vertices(), r.num_vertices()) << name;
    EXPECT_EQ(mesh.num_faces(), r.num_faces()) << name;
    EXPECT_EQ(mesh.closed(), r.closed()) << name;
    EXPECT_EQ(d.components, r.diagnostics().components) << name;
    ASSERT_TRUE(mesh.volume().has_value()) << name;
    EXPECT_NEAR(*mesh.volume(), *r.volume(), 1e-9 * *r.volume()) << name;
    EXPECT_NEAR((mesh.center_of_mass() - r.center_of_mass()).norm(), 0.0, 1e-9 * r.max_radius())
        << name;
    // The faces in the file's order: the same grasp, face by face.
    EXPECT_NEAR(plan.q, reference_plan->q, 1e-9 * reference_plan->q) << name;
    ASSERT_EQ(plan.contacts.size(), reference_plan->contacts.size()) << name;
    for (std::size_t k = 0; k < plan.contacts.size(); ++k) {
      EXPECT_EQ(plan.contacts[k].face, reference_plan->contacts[k].face) << name;
      EXPECT_NEAR(
          (plan.contacts[k].Position(mesh) - reference_plan->contacts[k].Position(r)).norm(), 0.0,
          1e-9 * r.max_radius())
          << name;
    }
  }
}

}  // namespace
}  // namespace trigrasp
