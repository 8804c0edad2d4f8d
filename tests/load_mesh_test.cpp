#include "trigrasp/mesh/load_mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <sys/stat.h>

#include "trigrasp/error.h"
#include "trigrasp/mesh/load_options.h"
#include "trigrasp/mesh/read_soup.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

// A fresh folder per test under the GoogleTest temporary directory.
std::string TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / "trigrasp_load_mesh" /
                       (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string Write(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The unit cube [0,1]^3: 8 corners, 12 outward triangles.
const double kCorners[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                               {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
const int kTriangles[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                               {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
// The same cube as 6 quads.
const int kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                          {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

std::string CubeOff() {
  std::string s = "OFF\n# unit cube\n8 12 0\n";
  for (const auto& c : kCorners)
    s += std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + "\n";
  for (const auto& t : kTriangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
         "\n";
  return s;
}

std::string CubeObj() {
  std::string s = "# unit cube\no cube\n";
  for (const auto& c : kCorners)
    s += "v " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) +
         "\n";
  s += "vn 0 0 1\n";
  for (const auto& t : kTriangles)
    s += "f " + std::to_string(t[0] + 1) + "//1 " + std::to_string(t[1] + 1) + "//1 " +
         std::to_string(t[2] + 1) + "//1\n";
  return s;
}

std::string CubeStlAscii() {
  std::string s = "solid cube\n";
  for (const auto& t : kTriangles) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto& c = kCorners[t[k]];
      s += "      vertex " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " +
           std::to_string(c[2]) + "\n";
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid cube\n";
}

template <typename T>
void Append(std::string& s, T x) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &x, sizeof(T));  // little-endian host
  s.append(bytes, sizeof(T));
}

std::string CubeStlBinary() {
  std::string s(80, ' ');
  Append<std::uint32_t>(s, 12);
  for (const auto& t : kTriangles) {
    for (int k = 0; k < 3; ++k) Append<float>(s, 0.0f);
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) Append<float>(s, static_cast<float>(kCorners[t[k]][j]));
    Append<std::uint16_t>(s, 0);
  }
  return s;
}

std::string PlyHeader(const std::string& format, int nv, int nf) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(nv) +
         "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
         std::to_string(nf) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string CubePlyAscii() {
  std::string s = PlyHeader("ascii", 8, 12);
  for (const auto& c : kCorners)
    s += std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + "\n";
  for (const auto& t : kTriangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
         "\n";
  return s;
}

std::string CubePlyBinary() {
  std::string s = PlyHeader("binary_little_endian", 8, 12);
  for (const auto& c : kCorners)
    for (int j = 0; j < 3; ++j) Append<double>(s, c[j]);
  for (const auto& t : kTriangles) {
    Append<std::uint8_t>(s, 3);
    for (int k = 0; k < 3; ++k) Append<std::int32_t>(s, t[k]);
  }
  return s;
}

void ExpectUnitCube(const TriangleMesh& mesh) {
  EXPECT_EQ(mesh.num_vertices(), 8);
  EXPECT_EQ(mesh.num_faces(), 12);
  EXPECT_TRUE(mesh.closed());
  EXPECT_EQ(mesh.diagnostics().components, 1);
  ASSERT_TRUE(mesh.volume().has_value());
  EXPECT_NEAR(*mesh.volume(), 1.0, 1e-12);
  EXPECT_NEAR(mesh.area(), 6.0, 1e-12);
  EXPECT_TRUE(mesh.center_of_mass().isApprox(Eigen::Vector3d(0.5, 0.5, 0.5), 1e-12));
  for (int f = 0; f < 12; ++f)
    for (int e = 0; e < 3; ++e) EXPECT_NE(mesh.neighbours()(f, e), kNoFace);
}

TEST(LoadMesh, ReadsACubeInEveryFormat) {
  const std::string dir = TempDir();
  ExpectUnitCube(LoadMesh(Write(dir, "cube.off", CubeOff())));
  ExpectUnitCube(LoadMesh(Write(dir, "cube.OBJ", CubeObj())));
  ExpectUnitCube(LoadMesh(Write(dir, "cube_ascii.stl", CubeStlAscii())));
  ExpectUnitCube(LoadMesh(Write(dir, "cube_binary.stl", CubeStlBinary())));
  ExpectUnitCube(LoadMesh(Write(dir, "cube_ascii.ply", CubePlyAscii())));
  ExpectUnitCube(LoadMesh(Write(dir, "cube_binary.ply", CubePlyBinary())));
}

TEST(LoadMesh, QuadsBecomeTwiceAsManyTrianglesAndPatchIdsFollow) {
  const std::string dir = TempDir();
  std::string s = "OFF\n8 6 0\n";
  for (const auto& c : kCorners)
    s += std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + "\n";
  for (const auto& q : kQuads)
    s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
         " " + std::to_string(q[3]) + "\n";
  const TriangleMesh mesh = LoadMesh(Write(dir, "quads.off", s), {10, 11, 12, 13, 14, 15});
  ExpectUnitCube(mesh);
  EXPECT_EQ(mesh.diagnostics().polygons_triangulated, 6);
  EXPECT_EQ(mesh.diagnostics().input_polygons, 6);
  ASSERT_EQ(mesh.patch_ids().size(), 12u);
  // Both triangles of a quad carry its id and lie in its plane (the same outward normal).
  for (int p = 10; p < 16; ++p) {
    std::vector<int> faces;
    for (int f = 0; f < 12; ++f)
      if (mesh.patch_ids()[f] == p) faces.push_back(f);
    ASSERT_EQ(faces.size(), 2u) << p;
    EXPECT_TRUE(mesh.face_normals().row(faces[0]).isApprox(mesh.face_normals().row(faces[1])));
  }
}

TEST(LoadMesh, ConcavePolygonIsEarClipped) {
  const std::string dir = TempDir();
  // An L-shaped hexagon (area 3); a fan from vertex 0 would leave the polygon.
  const std::string s = "OFF\n6 1 0\n1 1 0\n1 2 0\n0 2 0\n0 0 0\n2 0 0\n2 1 0\n6 0 1 2 3 4 5\n";
  const TriangleMesh mesh = LoadMesh(Write(dir, "l.off", s));
  EXPECT_EQ(mesh.num_faces(), 4);
  EXPECT_NEAR(mesh.area(), 3.0, 1e-14);
  for (int f = 0; f < 4; ++f) EXPECT_NEAR(mesh.face_normals()(f, 2), 1.0, 1e-14);
}

TEST(LoadMesh, DuplicatedVerticesPerPatchAreMerged) {
  const std::string dir = TempDir();
  // Each quad with its own four vertices, as meshes saved patch by patch are.
  std::string s = "OFF\n24 6 0\n";
  std::string faces;
  for (int q = 0; q < 6; ++q) {
    faces += "4";
    for (int k = 0; k < 4; ++k) {
      const auto& c = kCorners[kQuads[q][k]];
      s += std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + "\n";
      faces += " " + std::to_string(4 * q + k);
    }
    faces += "\n";
  }
  const TriangleMesh mesh = LoadMesh(Write(dir, "patches.off", s + faces));
  ExpectUnitCube(mesh);
  EXPECT_EQ(mesh.diagnostics().duplicate_vertices_merged, 16);
}

TEST(LoadMesh, InconsistentAndInwardFacesAreOrientedOutward) {
  const std::string dir = TempDir();
  std::string s = "OFF\n8 12 0\n";
  for (const auto& c : kCorners)
    s += std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + "\n";
  for (int f = 0; f < 12; ++f) {
    const auto& t = kTriangles[f];
    const bool flip = f != 3 && f != 7;  // mostly inward, two faces outward
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(flip ? t[2] : t[1]) + " " +
         std::to_string(flip ? t[1] : t[2]) + "\n";
  }
  const TriangleMesh mesh = LoadMesh(Write(dir, "mixed.off", s));
  ExpectUnitCube(mesh);
  EXPECT_TRUE(mesh.diagnostics().reoriented);
}

TEST(LoadMesh, OpenMeshIsAccepted) {
  const std::string dir = TempDir();
  const TriangleMesh mesh =
      LoadMesh(Write(dir, "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  EXPECT_EQ(mesh.num_faces(), 2);
  EXPECT_FALSE(mesh.closed());
  EXPECT_EQ(mesh.diagnostics().boundary_edges, 4);
  EXPECT_FALSE(mesh.volume().has_value());
}

TEST(LoadMesh, DegenerateAndRepeatedFacesAreDropped) {
  const std::string dir = TempDir();
  std::string s = CubeOff();
  s.replace(s.find("8 12 0"), 6, "8 14 0");
  s += "3 0 0 1\n3 7 6 4\n";  // a face with a repeated corner; a repeat of face 3
  const TriangleMesh mesh = LoadMesh(Write(dir, "dirty.off", s));
  ExpectUnitCube(mesh);
  EXPECT_EQ(mesh.diagnostics().degenerate_faces_dropped, 1);
  EXPECT_EQ(mesh.diagnostics().duplicate_faces_dropped, 1);
}

TEST(WriteMesh, RoundTripsOffAndObjAtFullPrecision) {
  const std::string dir = TempDir();
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1.0 / 3, 0, 0, 0, M_PI, 0, 0, 0, 1e-7 / 3;
  Eigen::MatrixX3i F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  const TriangleMesh mesh(V, F);
  for (const std::string name : {"out.off", "out.obj"}) {
    const std::string path = dir + "/" + name;
    WriteMesh(mesh, path);
    const TriangleMesh back = LoadMesh(path);
    EXPECT_EQ(back.vertices(), mesh.vertices()) << name;
    EXPECT_EQ(back.faces(), mesh.faces()) << name;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  EXPECT_THAT([&] { WriteMesh(mesh, dir + "/out.stl"); },
              ThrowsMessage<InputError>(dir + "/out.stl: cannot write mesh format '.stl' "
                                              "(expected .off or .obj)"));
  EXPECT_THROW(WriteMesh(mesh, dir + "/no/such/folder/out.off"), InputError);
}

// path: reason, exactly.
void ExpectError(const std::string& path, const std::string& reason) {
  EXPECT_THAT([&] { LoadMesh(path); }, ThrowsMessage<InputError>(path + ": " + reason));
}

// The same with LoadOptions::strict, which keeps the refusals of a loader without the repairs.
void ExpectStrictError(const std::string& path, const std::string& reason) {
  LoadOptions strict;
  strict.strict = true;
  EXPECT_THAT([&] { LoadMesh(path, {}, strict); }, ThrowsMessage<InputError>(path + ": " + reason));
}

TEST(LoadMesh, ExactErrorTextForEachKindOfBadInput) {
  const std::string dir = TempDir();
  ExpectError(dir + "/missing.off", "cannot open file");
  ExpectError(Write(dir, "empty.off", ""), "empty file");
  ExpectError(Write(dir, "blank.obj", "  \n\n"), "empty file");
  ExpectError(Write(dir, "cube.xyz", CubeOff()),
              "unknown mesh format '.xyz' (expected .off, .obj, .stl or .ply)");
  ExpectError(Write(dir, "noext", CubeOff()),
              "unknown mesh format '' (expected .off, .obj, .stl or .ply)");
  ExpectError(Write(dir, "garbage.off", "hello world\n"),
              "cannot parse OFF: line 1: expected the keyword OFF, got 'hello'");
  ExpectError(Write(dir, "garbage.obj", "hello world\n"),
              "cannot parse OBJ: line 1: unsupported element 'hello'");
  ExpectError(Write(dir, "garbage.ply", "hello world\n"), "cannot parse PLY: no 'ply' magic word");
  ExpectError(Write(dir, "garbage.stl", "hello world\n"),
              "cannot parse STL: truncated: 12 bytes, a binary STL has at least 84");

  const std::string cube = CubeOff();
  const std::string truncated = cube.substr(0, cube.rfind("3 1 3 7"));
  ExpectError(Write(dir, "truncated.off", truncated),
              "cannot parse OFF: truncated: the header promises 12 faces, the file has 10");
  ExpectError(Write(dir, "cut_line.off", truncated + "3 1 3"),
              "cannot parse OFF: line 22: face 10 lists fewer than 3 vertex indices");
  ExpectError(Write(dir, "few_vertices.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n"),
              "cannot parse OFF: truncated: the header promises 8 vertices, the file has 2 more "
              "lines");
  ExpectError(Write(dir, "range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
              "face 0 has vertex index 3 out of range (3 vertices)");
  ExpectError(Write(dir, "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
              "face 0 has vertex index 4 out of range (3 vertices)");
  ExpectError(Write(dir, "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
              "face 0 has vertex index 0 out of range (3 vertices); OBJ indices start at 1");
  ExpectError(Write(dir, "range.ply", PlyHeader("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"),
              "face 0 has vertex index 5 out of range (3 vertices)");
  ExpectError(Write(dir, "nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"),
              "vertex 1 has a non-finite coordinate (nan)");
  ExpectError(Write(dir, "inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 -inf\nf 1 2 3\n"),
              "vertex 2 has a non-finite coordinate (-inf)");
  std::string nan_stl = CubeStlBinary();
  const float nan = std::nanf("");
  std::memcpy(&nan_stl[84 + 12 + 4], &nan, 4);  // y of the first corner of the first triangle
  ExpectError(Write(dir, "nan.stl", nan_stl), "vertex 0 has a non-finite coordinate (nan)");
  ExpectStrictError(
      Write(dir, "nonmanifold.off",
            "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n"),
      "1 non-manifold edge(s) (shared by more than two faces), e.g. the edge between "
      "vertices 0 and 1");
  ExpectError(Write(dir, "nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "no faces");
  ExpectError(Write(dir, "points.obj", "v 0 0 0\nv 1 0 0\n"), "no faces");
  ExpectError(Write(dir, "line.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n"),
              "no faces (all 1 are degenerate)");
  ExpectError(Write(dir, "short.stl", CubeStlAscii().substr(0, 300)),
              "cannot parse STL: truncated ASCII STL (no 'endsolid')");
  std::string short_ply = CubePlyBinary();
  short_ply.resize(short_ply.size() - 7);
  EXPECT_THAT([&] { LoadMesh(Write(dir, "short.ply", short_ply)); },
              ThrowsMessage<InputError>(StartsWith(dir + "/short.ply: cannot parse PLY")));
  EXPECT_THAT(
      [&] {
        LoadMesh(Write(dir, "quads.off", CubeOff()), {1, 2});
      },
      ThrowsMessage<InputError>(dir + "/quads.off: 2 patch ids for 12 polygons"));
}

// One file per reason the check, CGAL's readers or the repair give, each with its exact text
// (beside the kinds above): the one-pass readers must leave every one of them to the reference.
TEST(LoadMesh, ExactErrorTextForEveryRefusalReason) {
  const std::string dir = TempDir();
  const std::vector<std::array<std::string, 3>> cases = {
      {"off_after_keyword.off", "OFF\n", "cannot parse OFF: truncated after the keyword"},
      // CGAL's reader would take the next line's first number for the edge count, and the
      // following one, 500000000000001, for the corners of the face "0".
      {"off_no_edge_count.off", "OFF\n0 1\n0\n500000000000001\n0 0 0\n",
       "cannot parse OFF: line 2: expected the vertex, face and edge counts, got two numbers"},
      {"off_counts.off", "OFF\nabc 1 0\n",
       "cannot parse OFF: line 2: expected the vertex and face counts, got 'abc'"},
      {"off_coordinate.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n",
       "cannot parse OFF: line 4: vertex 1: expected 3 coordinates, got 'x'"},
      {"off_short_vertex.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
       "cannot parse OFF: line 4: vertex 1: expected 3 coordinates, got ''"},
      {"off_face_count.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\nthree 0 1 2\n",
       "cannot parse OFF: line 6: face 0: expected a vertex count, got 'three'"},
      {"off_two_sided.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       "no faces (all 1 faces have fewer than 3 vertices)"},
      {"off_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 one 2\n",
       "cannot parse OFF: line 6: face 0: expected a vertex index, got 'one'"},
      {"off_negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
       "face 0 has vertex index -1 out of range (3 vertices)"},
      {"obj_short_vertex.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
       "cannot parse OBJ: line 1: a vertex needs 3 coordinates"},
      {"obj_coordinate.obj", "v 0 0 zero\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
       "cannot parse OBJ: line 1: expected a coordinate, got 'zero'"},
      {"obj_two_sided.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
       "no faces (all 1 faces have fewer than 3 vertices)"},
      {"obj_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n",
       "cannot parse OBJ: line 4: expected a vertex index, got 'x'"},
      {"obj_negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",
       "face 0 has vertex index -4 out of range (3 vertices)"},
      {"stl_promise.stl",
       std::string(80, 'x') + std::string("\x05\0\0\0", 4) + std::string(60, '\0'),
       "cannot parse STL: truncated: the header promises 5 triangles (334 bytes), the file has 144 "
       "bytes"},
      {"ply_no_end.ply", "ply\nformat ascii 1.0\n", "cannot parse PLY: no end_header"},
      {"ply_first_line.ply", "ply extra\nformat ascii 1.0\nend_header\n",
       "cannot parse PLY: line 1: expected 'ply'"},
      {"ply_format.ply", "ply\nformat utf8 1.0\nend_header\n",
       "cannot parse PLY: line 2: unknown format 'utf8'"},
      {"ply_count.ply", "ply\nformat ascii 1.0\nelement vertex many\nend_header\n",
       "cannot parse PLY: line 3: element 'vertex' has count 'many'"},
      {"ply_orphan.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
       "cannot parse PLY: line 3: a property before any element"},
      {"ply_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
       "cannot parse PLY: unknown property type 'quad'"},
      {"ply_list_type.ply",
       "ply\nformat ascii 1.0\nelement face 1\nproperty list byte int vertex_indices\nend_header\n",
       "cannot parse PLY: unknown property type 'byte'"},
      {"ply_nameless.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float\nend_header\n",
       "cannot parse PLY: line 4: a property without a name"},
      {"ply_unexpected.ply", "ply\nformat ascii 1.0\nvertices 3\nend_header\n",
       "cannot parse PLY: line 3: unexpected 'vertices' in the header"},
      {"ply_no_format.ply", "ply\nelement vertex 1\nproperty float x\nend_header\n0\n",
       "cannot parse PLY: no format line"},
      {"ply_lines.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
       "float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 "
       "0\n",
       "cannot parse PLY: truncated: the header promises 4 lines of elements, the file has 2"},
      {"ply_no_indices.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
       "float z\nelement face 1\nproperty list uchar int corners\nend_header\n0 0 0\n1 0 0\n0 1 "
       "0\n3 0 1 2\n",
       "cannot parse PLY: the face element has no list vertex_indices (or vertex_index)"},
      {"off_all_degenerate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 0 0\n3 0 1 2\n",
       "no faces (all polygons are degenerate)"},
      // Positions missing: every vertex read as the origin, every face "degenerate".
      {"ply_no_xyz.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float a\nproperty float b\nproperty "
       "float c\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 "
       "0\n0 1 0\n3 0 1 2\n",
       "cannot parse PLY: the vertex element has no property x"},
      {"ply_no_z.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nelement "
       "face 1\nproperty list uchar int vertex_indices\nend_header\n0 0\n1 0\n0 1\n3 0 1 2\n",
       "cannot parse PLY: the vertex element has no property z"},
      {"ply_no_vertex.ply",
       "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
       "end_header\n3 0 1 2\n",
       "cannot parse PLY: no vertex element"},
      // The homogeneous and n-dimensional OFF variants: counts held against the numbers there
      // are (a 30-byte file once allocated 2.3 GB).
      {"off4_counts.off", "4OFF\n300000000 100000000 0\n0 0 0 1\n",
       "cannot parse OFF: truncated: the header promises 300000000 vertices of 4 coordinates and "
       "100000000 faces, the file has 7 numbers"},
      {"offn_counts.off", "nOFF\n4\n300000000 100000000 0\n0 0 0 1\n",
       "cannot parse OFF: truncated: the header promises 300000000 vertices of 4 coordinates and "
       "100000000 faces, the file has 8 numbers"},
      {"offn_dimension.off", "nOFF\n100000000\n3 1 0\n0 0 0 1\n",
       "cannot parse OFF: truncated: the header promises 3 vertices of 100000000 coordinates and 1 "
       "faces, the file has 8 numbers"},
      {"off4n_no_dimension.off", "4nOFF\n", "cannot parse OFF: expected the dimension after 4nOFF"},
      {"offn_dimension_2.off", "nOFF\n2\n3 1 0\n0 0\n1 0\n0 1\n3 0 1 2\n",
       "cannot parse OFF: only points in 3 dimensions are read, nOFF has 2"},
      {"off4_float_index.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 -1.0 2\n",
       "cannot parse OFF: line 6: face 0: expected a vertex index, got '-1.0'"},
      {"off_edge_count.off", "OFF\n3 1 2000000000\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "cannot parse OFF: line 2: the edge count must be in [0, 1073741823], got 2000000000"},
      {"off_texture.off", "STOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "cannot parse OFF: STOFF has texture coordinates, which are not read"},
      {"off_normals_missing.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0\n0 1 0 0 0 1\n3 0 1 2\n",
       "cannot parse OFF: line 4: vertex 1: NOFF needs at least 6 numbers, got 3"},
      {"off_unknown_keyword.off", "XOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "cannot parse OFF: unknown keyword 'XOFF'"},
      {"off_binary_n.off", "nOFF BINARY\n",
       "cannot parse OFF: a binary nOFF (n-dimensional) is not read"},
      {"ply_list_y.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty list uchar float "
       "y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
       "end_header\n0 1 0 0\n1 1 0 0\n0 1 1 0\n3 0 1 2\n",
       "cannot parse PLY: vertex property y is a list"},
      {"ply_float_indices.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
       "float z\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 "
       "0 0\n0 1 0\n3 0 1 2\n",
       "cannot parse PLY: the face list vertex_indices has values of type 'float'; vertex indices "
       "are integers"},
      {"ply_float_count.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
       "float z\nelement face 1\nproperty list float int vertex_indices\nend_header\n0 0 0\n1 0 "
       "0\n0 1 0\n3 0 1 2\n",
       "cannot parse PLY: element 'face': a list count of type 'float'"},
      {"ply_bad_value.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
       "float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 "
       "zero 0\n0 1 0\n3 0 1 2\n",
       "cannot parse PLY: element 'vertex' item 1: expected a float for y, got 'zero'"},
      {"ply_short_line.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
       "float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 "
       "0\n0 1 0\n3 0 1 2\n",
       "cannot parse PLY: truncated: element 'vertex' item 1 is cut short"},
      {"stl_quad_facet.stl",
       "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
       "vertex 0 1 0\nendloop\nendfacet\nendsolid q\n",
       "cannot parse STL: facet 0 has more than 3 vertices (an STL facet is a triangle)"},
  };
  for (const auto& [name, bytes, reason] : cases) ExpectError(Write(dir, name, bytes), reason);
}

// The tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1) in ASCII STL, with a facet of two vertices
// after its second triangle.
std::string TetrahedronStlWithAShortFacet() {
  const char* const corners[4] = {"0 0 0", "1 0 0", "0 1 0", "0 0 1"};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string s = "solid t\n";
  for (int f = 0; f < 4; ++f) {
    s += "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) s += std::string("vertex ") + corners[faces[f][k]] + "\n";
    s += "endloop\nendfacet\n";
    if (f == 1)
      s += "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n";
  }
  return s + "endsolid t\n";
}

// What LoadOptions::strict refuses that the repair accepts, each with the text of a loader
// without the repairs.
TEST(LoadMesh, StrictKeepsTheRefusalsOfFacesOfFewerThanThreeCornersAndNonManifoldEdges) {
  const std::string dir = TempDir();
  const std::string tetrahedron = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  const std::vector<std::array<std::string, 3>> cases = {
      {"short.off",
       "OFF\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n2 0 1\n"
       "3 0 3 2\n3 1 2 3\n",
       "cannot parse OFF: line 9: face 2 has 2 vertices (at least 3 needed)"},
      {"short.obj", tetrahedron + "f 1 3 2\nf 1 2 4\nf 1 3\nf 1 4 3\nf 2 3 4\n",
       "cannot parse OBJ: line 7: face 2 has 2 vertices (at least 3 needed)"},
      {"short.ply",
       "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty "
       "float z\nelement face 5\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 "
       "0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n1 2\n3 0 3 2\n3 1 2 3\n",
       "face 2 has 1 vertices (at least 3 needed)"},
      {"short.stl", TetrahedronStlWithAShortFacet(), "cannot parse STL file"},
      {"fin.obj", tetrahedron + "v 1 1 0\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 2 5\n",
       "1 non-manifold edge(s) (shared by more than two faces), e.g. the edge between vertices 0 "
       "and 1"},
  };
  for (const auto& [name, bytes, reason] : cases) {
    const std::string path = Write(dir, name, bytes);
    ExpectStrictError(path, reason);
    const TriangleMesh mesh = LoadMesh(path);
    const MeshDiagnostics& d = mesh.diagnostics();
    EXPECT_EQ(d.faces_skipped_short + d.non_manifold_edges_split, 1) << name;
    if (name != "fin.obj") {
      EXPECT_TRUE(mesh.closed()) << name;
      EXPECT_NEAR(*mesh.volume(), 1.0 / 6.0, 1e-15) << name;
    }
  }
}

template <typename T>
void AppendBigEndian(std::string& s, T x) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &x, sizeof(T));
  for (int i = static_cast<int>(sizeof(T)) - 1; i >= 0; --i) s += bytes[i];
}

// Counts beyond what the file holds are refused before anything is allocated for them (they
// once took 2 GB and 10 s to fail), and only regular files are read (a pipe once waited
// forever, /dev/zero read without end).
TEST(LoadMesh, RefusesCountsBeyondTheFileAndWhatIsNotARegularFile) {
  const std::string dir = TempDir();
  auto binary_off = [](std::int32_t nv, std::int32_t nf, std::int32_t corners) {
    std::string s = "OFF BINARY\n";
    for (const std::int32_t x : {nv, nf, 0}) AppendBigEndian(s, x);
    for (const float x : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) AppendBigEndian(s, x);
    for (const std::int32_t x : {corners, 0, 1, 2, 0}) AppendBigEndian(s, x);
    return s;
  };
  ExpectError(Write(dir, "faces.off", binary_off(3, 100000000, 3)),
              "cannot parse OFF: truncated: the header promises 3 vertices and 100000000 faces "
              "(at least 800000036 bytes), the file has 56");
  ExpectError(Write(dir, "corners.off", binary_off(3, 1, 1 << 30)),
              "cannot parse OFF: face 0 has 1073741824 vertex indices, more than the file holds");
  ExpectError(Write(dir, "negative.off", binary_off(-3, 1, 3)),
              "cannot parse OFF: the binary counts must be >= 0, got -3 vertices and 1 faces");
  const std::string header =
      "ply\nformat %s 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n";
  auto ply = [&](const std::string& format, std::uint32_t count, bool big) {
    std::string s = header;
    s.replace(s.find("%s"), 2, format);
    for (int k = 0; k < 9; ++k) big ? AppendBigEndian(s, 0.5f) : Append(s, 0.5f);
    big ? AppendBigEndian(s, count) : Append(s, count);
    for (const std::int32_t x : {0, 1, 2}) big ? AppendBigEndian(s, x) : Append(s, x);
    return s;
  };
  const std::string huge =
      "cannot parse PLY: element 'face' item 0 has a list of 536870912 values, "
      "more than the file holds";
  ExpectError(Write(dir, "list_le.ply", ply("binary_little_endian", 1u << 29, false)), huge);
  ExpectError(Write(dir, "list_be.ply", ply("binary_big_endian", 1u << 29, true)), huge);
  std::string ascii = header;
  ascii.replace(ascii.find("%s"), 2, "ascii");
  ExpectError(Write(dir, "list_ascii.ply", ascii + "0 0 0\n1 0 0\n0 1 0\n536870912 0 1 2\n"), huge);
  ExpectError(Write(dir, "hollow.ply",
                    "ply\nformat binary_little_endian 1.0\nelement nothing "
                    "2000000000\nend_header\n"),
              "cannot parse PLY: element 'nothing' has 2000000000 items and no properties");
  // A non-finite corner of a binary STL, which CGAL's merge of equal corners could swallow.
  std::string stl = CubeStlBinary();
  const float nan = std::nanf("");
  std::memcpy(&stl[84 + 3 * 50 + 12 + 12 + 4], &nan, 4);  // corner 1 of triangle 3
  ExpectError(Write(dir, "corner.stl", stl), "vertex 10 has a non-finite coordinate (nan)");
  // Not regular files.
  const std::string fifo = dir + "/pipe.off";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectError(fifo, "not a regular file (a pipe, a device or a socket)");
  const std::string zero = dir + "/zero.off";
  fs::create_symlink("/dev/zero", zero);
  ExpectError(zero, "not a regular file (a pipe, a device or a socket)");
  fs::create_directory(dir + "/folder.stl");
  ExpectError(dir + "/folder.stl", "is a directory, not a mesh file");
}

std::string FormatOfPath(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return ext.empty() ? "" : ext.substr(1);
}

// The one-pass reader either gives up on the file or reads exactly what the reference (the line
// check and CGAL's reader) reads from it; returns whether it read it.
bool ExpectFastAgreesWithReference(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::optional<PolygonSoup> fast = internal::ReadPolygonSoupFast(bytes, FormatOfPath(path));
  if (!fast) return false;
  try {
    const PolygonSoup reference = internal::ReadPolygonSoupReference(path);
    EXPECT_EQ(fast->points, reference.points) << path;
    EXPECT_EQ(fast->starts, reference.starts) << path;
    EXPECT_EQ(fast->indices, reference.indices) << path;
    EXPECT_EQ(fast->format, reference.format) << path;
    EXPECT_EQ(fast->line_elements_ignored, reference.line_elements_ignored) << path;
    EXPECT_EQ(fast->point_elements_ignored, reference.point_elements_ignored) << path;
  } catch (const InputError& e) {
    ADD_FAILURE() << path << ": the one pass read it, the reference refused it: " << e.what();
  }
  return true;
}

// The plain layouts of every format are read in one pass, and read as the reference reads them.
TEST(ReadPolygonSoup, TheOnePassReadsThePlainLayoutsAsTheReferenceDoes) {
  const std::string dir = TempDir();
  std::string off = CubeOff();
  off.erase(off.find("# unit cube\n"), 12);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"cube.off", off},
      {"cube.obj", CubeObj()},
      {"cube_ascii.stl", CubeStlAscii()},
      {"cube_binary.stl", CubeStlBinary()},
      {"cube_ascii.ply", CubePlyAscii()},
      {"cube_binary.ply", CubePlyBinary()},
      {"quads.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf 1 2 5\n"},
      {"float.ply",
       "ply\nformat ascii 1.0\ncomment c\nelement vertex 3\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\n"
       "property list uchar uint vertex_index\nend_header\n0.1 0.2 0.3\n1 0 0\n"
       "0 1 0\n3 0 1 2\n"},
      {"solid_named_binary.stl", "solid" + CubeStlBinary().substr(5)},
      {"lines.obj", CubeObj() + "l 1 2 3\nl 4 5\np 6\n"},
  };
  for (const auto& [name, bytes] : files)
    EXPECT_TRUE(ExpectFastAgreesWithReference(Write(dir, name, bytes))) << name;
  // What it leaves to the reference: a comment between the counts, Windows line ends, extra
  // vertex properties, big-endian PLY.
  EXPECT_FALSE(ExpectFastAgreesWithReference(Write(dir, "comment.off", CubeOff())));
  std::string crlf;
  for (const char c : CubeObj()) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_FALSE(ExpectFastAgreesWithReference(Write(dir, "crlf.obj", crlf)));
  EXPECT_FALSE(
      ExpectFastAgreesWithReference(Write(dir, "big.ply", PlyHeader("binary_big_endian", 8, 12))));
  // Continued lines (in a face, and in a comment, which takes the next line with it), a face of
  // two corners.
  std::string continued = CubeObj();
  continued.replace(continued.find("f 1//1 3//1 4//1"), 16, "f 1//1 3//1 \\\n 4//1");
  EXPECT_FALSE(ExpectFastAgreesWithReference(Write(dir, "continued.obj", continued)));
  const TriangleMesh joined = LoadMesh(dir + "/continued.obj");
  EXPECT_EQ(joined.num_faces(), 12);
  EXPECT_FALSE(ExpectFastAgreesWithReference(
      Write(dir, "comment.obj", "# two lines \\\nf 1 2 3\n" + CubeObj())));
  EXPECT_EQ(LoadMesh(dir + "/comment.obj").num_faces(), 12);
  EXPECT_FALSE(ExpectFastAgreesWithReference(Write(dir, "short.obj", CubeObj() + "f 1 2\n")));
  EXPECT_EQ(LoadMesh(dir + "/short.obj").diagnostics().faces_skipped_short, 1);
}

// Whatever the bytes, LoadMesh returns a mesh or throws InputError naming the file; it never
// crashes (run under AddressSanitizer by ./reproduce test). The one pass agrees with the
// reference on each of them.
// Returns whether the one pass read it.
bool ExpectLoadsOrInputError(const std::string& path) {
  const bool fast = ExpectFastAgreesWithReference(path);
  try {
    const TriangleMesh mesh = LoadMesh(path);
    EXPECT_GT(mesh.num_faces(), 0);
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith(path + ": "));
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": unexpected exception " << e.what();
  }
  return fast;
}

TEST(LoadMesh, TruncationsAndRandomBytesNeverCrash) {
  const std::string dir = TempDir();
  const std::vector<std::pair<std::string, std::string>> files = {
      {"off", CubeOff()},       {"obj", CubeObj()},      {"stl", CubeStlAscii()},
      {"stl", CubeStlBinary()}, {"ply", CubePlyAscii()}, {"ply", CubePlyBinary()}};
  Rng rng(20240601);
  int n = 0, fast = 0;
  for (const auto& [ext, good] : files) {
    // Every 7th truncation point, and all of the last bytes.
    for (size_t len = 0; len < good.size(); len += (len + 40 < good.size() ? 7 : 1))
      fast += ExpectLoadsOrInputError(
          Write(dir, "t" + std::to_string(n++) + "." + ext, good.substr(0, len)));
    // Random byte flips of a valid file.
    for (int trial = 0; trial < 40; ++trial) {
      std::string bad = good;
      const int flips = 1 + UniformInt(rng, 4);
      for (int k = 0; k < flips; ++k)
        bad[UniformInt(rng, static_cast<int>(bad.size()))] =
            static_cast<char>(UniformInt(rng, 256));
      fast += ExpectLoadsOrInputError(Write(dir, "f" + std::to_string(n++) + "." + ext, bad));
    }
    // Random bytes, and random bytes after a valid-looking header.
    for (int trial = 0; trial < 20; ++trial) {
      std::string bytes(1 + UniformInt(rng, 600), '\0');
      for (char& c : bytes) c = static_cast<char>(UniformInt(rng, 256));
      ExpectLoadsOrInputError(Write(dir, "r" + std::to_string(n++) + "." + ext, bytes));
      ExpectLoadsOrInputError(
          Write(dir, "h" + std::to_string(n++) + "." + ext, good.substr(0, 60) + bytes));
    }
  }
  // The one pass read some of the damaged files (and agreed with the reference on each).
  EXPECT_GT(fast, 0) << "of " << n;
  std::printf("the one pass read %d of %d damaged files\n", fast, n);
  // Headers promising absurd counts.
  ExpectLoadsOrInputError(Write(dir, "huge.off", "OFF\n2000000000 2000000000 0\n0 0 0\n"));
  ExpectLoadsOrInputError(Write(dir, "huge.ply", PlyHeader("binary_little_endian", 2000000000, 5)));
  ExpectLoadsOrInputError(Write(dir, "huge.ply", PlyHeader("ascii", 2000000000, 2000000000)));
  std::string huge_stl(80, ' ');
  Append<std::uint32_t>(huge_stl, 0xFFFFFFFFu);
  ExpectLoadsOrInputError(Write(dir, "huge.stl", huge_stl));
}

}  // namespace
}  // namespace trigrasp

namespace trigrasp {
namespace {

// CGAL's readers run with std::cerr silenced; readers on several threads at once leave it as it
// was (each used to save and restore it alone, so that the last restored a buffer of a reader
// already gone, and the next write to std::cerr crashed).
TEST(ReadPolygonSoup, ReadersOnManyThreadsLeaveStdCerrAsItWas) {
  const std::string dir = TempDir();
  const std::string path = dir + "/comment.off";  // a comment: the reference path, CGAL's reader
  {
    std::ifstream sphere(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/sphere.off");
    std::ofstream(path) << "# a sphere\n" << sphere.rdbuf();
  }
  std::streambuf* const original = std::cerr.rdbuf();
  std::atomic<int> ready{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      ++ready;
      while (ready.load() < 8) {
      }
      for (int i = 0; i < 10; ++i) internal::ReadPolygonSoupReference(path);
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(std::cerr.rdbuf(), original);
}

}  // namespace
}  // namespace trigrasp
