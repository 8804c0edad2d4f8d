// Every repair of the loader on a generated case written to a file (a bowtie vertex, three and
// four faces on an edge, repeated faces and an inner wall, float32 seams of separately welded
// faces, an inward and inconsistent sheet, small and large holes), what it reports, and a plan
// on each repaired mesh: the walk keeps to the sheet it starts on (a split edge is a boundary
// edge of the sheets cut there, and the walk stops at it as at any boundary edge).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_meshes.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/repair_soup.h"
#include "trigrasp/mesh/trace.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::ThrowsMessage;

std::string TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / "trigrasp_mesh_repair" /
                       (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string Full(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", x);
  return text;
}

// A polygon soup as an OFF file: the points as given, the faces of any size.
struct Soup {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> faces;

  int Add(const Eigen::Vector3d& p) {
    points.push_back(p);
    return static_cast<int>(points.size()) - 1;
  }
  void Append(const Soup& other) {
    const int offset = static_cast<int>(points.size());
    points.insert(points.end(), other.points.begin(), other.points.end());
    for (std::vector<int> f : other.faces) {
      for (int& v : f) v += offset;
      faces.push_back(f);
    }
  }
  std::string Write(const std::string& dir, const std::string& name) const {
    std::string s =
        "OFF\n" + std::to_string(points.size()) + " " + std::to_string(faces.size()) + " 0\n";
    for (const Eigen::Vector3d& p : points)
      s += Full(p.x()) + " " + Full(p.y()) + " " + Full(p.z()) + "\n";
    for (const std::vector<int>& f : faces) {
      s += std::to_string(f.size());
      for (const int v : f) s += " " + std::to_string(v);
      s += "\n";
    }
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << s;
    return path;
  }
};

// The box [lo, hi] as 12 outward triangles over its own 8 corners (corner k has bit 0 for x,
// bit 1 for y, bit 2 for z).
Soup Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Soup s;
  for (int k = 0; k < 8; ++k)
    s.Add(
        Eigen::Vector3d(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z()));
  s.faces = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return s;
}

// The edge-connected sheet of each face, from the mesh's neighbours (breadth first).
std::vector<int> Sheets(const TriangleMesh& mesh, int* count) {
  std::vector<int> sheet(mesh.num_faces(), -1);
  *count = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (sheet[f] >= 0) continue;
    std::vector<int> stack{f};
    sheet[f] = *count;
    while (!stack.empty()) {
      const int g = stack.back();
      stack.pop_back();
      for (int e = 0; e < 3; ++e) {
        const int h = mesh.neighbours()(g, e);
        if (h != kNoFace && sheet[h] < 0) {
          sheet[h] = *count;
          stack.push_back(h);
        }
      }
    }
    ++*count;
  }
  return sheet;
}

// The signed volume of the faces `which` (a closed sheet facing outward: positive).
double VolumeOf(const TriangleMesh& mesh, const std::vector<int>& which) {
  double v = 0.0;
  for (const int f : which) {
    const Eigen::Vector3d a = mesh.vertices().row(mesh.faces()(f, 0)),
                          b = mesh.vertices().row(mesh.faces()(f, 1)),
                          c = mesh.vertices().row(mesh.faces()(f, 2));
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// A plan on the repaired mesh: it completes with a valid contact per finger, every step of every
// finger's walk goes to the same face or a neighbour across an edge, and so every walk stays on
// the sheet it started on. Returns the plan.
PlanResult ExpectPlansOnItsSheets(const TriangleMesh& mesh, std::uint64_t seed) {
  PlannerOptions options;
  options.K = 30;
  options.restarts = 4;
  options.seed = seed;
  options.threads = 1;
  const MeshSurface surface(mesh);
  const PlanResult r = PlanGrasp(surface, MeshGraspModel(mesh, 0.5, 8), options);
  EXPECT_EQ(r.termination, PlanTermination::kCompleted) << r.message;
  EXPECT_EQ(static_cast<int>(r.contacts.size()), options.fingers);
  for (const SurfacePoint& c : r.contacts) EXPECT_NO_THROW(c.Validate(mesh));
  EXPECT_TRUE(std::isfinite(r.q));
  int count = 0;
  const std::vector<int> sheet = Sheets(mesh, &count);
  int steps = 0;
  for (const RestartResult& restart : r.restarts)
    for (const auto& path : restart.paths)
      for (std::size_t k = 1; k < path.size(); ++k) {
        const int f = path[k - 1].face, g = path[k].face;
        bool across = f == g;
        for (int e = 0; e < 3; ++e) across |= mesh.neighbours()(f, e) == g;
        EXPECT_TRUE(across) << f << " -> " << g;
        EXPECT_EQ(sheet[f], sheet[g]) << f << " -> " << g;
        ++steps;
      }
  EXPECT_GT(steps, 0);
  return r;
}

LoadOptions Strict() {
  LoadOptions o;
  o.strict = true;
  return o;
}

// Two unit cubes touching at one corner: the shared vertex is split, each cube a closed solid.
TEST(Repair, ABowtieVertexIsSplitIntoTwoClosedSolidsThatPlan) {
  const std::string dir = TempDir();
  Soup soup = Box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  Soup other = Box(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2));
  // The second cube uses the first one's corner 7, (1, 1, 1), for its corner 0.
  other.points.erase(other.points.begin());
  for (auto& f : other.faces)
    for (int& v : f) v = v == 0 ? 7 - 8 : v - 1;
  soup.Append(other);
  const TriangleMesh mesh = LoadMesh(soup.Write(dir, "bowtie.off"));
  const MeshDiagnostics& d = mesh.diagnostics();
  EXPECT_EQ(d.input_vertices, 15);
  EXPECT_EQ(d.non_manifold_vertices, 1);
  EXPECT_EQ(d.non_manifold_edges_split, 0);
  EXPECT_EQ(mesh.num_vertices(), 16);
  EXPECT_EQ(d.components, 2);
  EXPECT_TRUE(mesh.closed());
  EXPECT_NEAR(*mesh.volume(), 2.0, 1e-14);
  EXPECT_TRUE(mesh.center_of_mass().isApprox(Eigen::Vector3d(1, 1, 1), 1e-14));
  EXPECT_EQ(mesh.center_of_mass_basis(), CenterOfMassBasis::kVolume);
  ExpectPlansOnItsSheets(mesh, 3);
}

// A cube with a fin (a triangle on one of its edges, sticking out): the cube stays a closed solid
// whose two faces at the edge still meet there, the fin becomes a sheet of its own on which the
// edge is a boundary edge. A walk on the fin toward the edge stops on it; a walk on the cube goes
// across it.
TEST(Repair, ThreeFacesOnAnEdgeLeaveTheSolidWholeAndTheFinASheetTheWalkStopsAt) {
  const std::string dir = TempDir();
  Soup soup = Box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  const int tip = soup.Add(Eigen::Vector3d(0.5, -1, -1));
  soup.faces.push_back({0, 1, tip});  // on the cube's edge (0,0,0)-(1,0,0)
  const std::string path = soup.Write(dir, "fin.off");
  EXPECT_THAT([&] { LoadMesh(path, {}, Strict()); },
              ThrowsMessage<InputError>(path + ": 1 non-manifold edge(s) (shared by more than two "
                                               "faces), e.g. the edge between vertices 0 and 1"));
  const TriangleMesh mesh = LoadMesh(path);
  const MeshDiagnostics& d = mesh.diagnostics();
  EXPECT_EQ(d.non_manifold_edges_split, 1);
  EXPECT_EQ(d.non_manifold_vertices, 0);
  EXPECT_EQ(d.components, 2);
  EXPECT_EQ(mesh.num_faces(), 13);
  EXPECT_EQ(mesh.num_vertices(), 11);  // the fin's own copy of the edge's two ends
  EXPECT_EQ(d.boundary_edges, 3);
  ASSERT_FALSE(mesh.closed());
  int count = 0;
  const std::vector<int> sheet = Sheets(mesh, &count);
  ASSERT_EQ(count, 2);
  std::vector<int> cube;
  for (int f = 0; f < 13; ++f)
    if (sheet[f] == sheet[0]) cube.push_back(f);
  ASSERT_EQ(cube.size(), 12u);
  EXPECT_NEAR(VolumeOf(mesh, cube), 1.0, 1e-15);  // closed and facing outward
  for (const int f : cube)
    for (int e = 0; e < 3; ++e) EXPECT_NE(mesh.neighbours()(f, e), kNoFace);
  const int fin = 12;
  for (int e = 0; e < 3; ++e) EXPECT_EQ(mesh.neighbours()(fin, e), kNoFace);

  // From the fin's centroid toward the edge's midpoint (0.5, 0, 0): stops on the edge.
  const SurfacePoint centre{fin, 1.0 / 3.0, 1.0 / 3.0};
  const Eigen::Vector3d towards = Eigen::Vector3d(0.5, 0, 0) - centre.Position(mesh);
  const TraceResult on_fin = TraceOnMesh(mesh, centre, towards, 2.0 * towards.norm());
  EXPECT_TRUE(on_fin.stopped_at_boundary);
  EXPECT_EQ(on_fin.crossings, 0);
  EXPECT_EQ(on_fin.end.face, fin);
  EXPECT_NEAR((on_fin.end.Position(mesh) - Eigen::Vector3d(0.5, 0, 0)).norm(), 0.0, 1e-12);
  // On the cube's bottom (z = 0) toward -y: over the edge onto the side y = 0.
  int bottom = -1;
  SurfacePoint on_bottom;
  for (const int f : cube) {
    const SurfacePoint p = ProjectToFace(mesh, f, Eigen::Vector3d(0.6, 0.2, 0));
    if (mesh.face_normals()(f, 2) < -0.5 &&
        (p.Position(mesh) - Eigen::Vector3d(0.6, 0.2, 0)).norm() < 1e-12) {
      bottom = f;
      on_bottom = p;
    }
  }
  ASSERT_GE(bottom, 0);
  const TraceResult across = TraceOnMesh(mesh, on_bottom, Eigen::Vector3d(0, -1, 0), 0.5);
  EXPECT_FALSE(across.stopped_at_boundary);
  EXPECT_GE(across.crossings, 1);
  EXPECT_EQ(sheet[across.end.face], sheet[bottom]);
  EXPECT_NEAR(mesh.face_normals()(across.end.face, 1), -1.0, 1e-12);

  ExpectPlansOnItsSheets(mesh, 5);
}

// Three square pages on one spine: three sheets, the spine a boundary edge of each.
TEST(Repair, PagesOnOneSpineBecomeSheetsEachBoundedByTheSpine) {
  const std::string dir = TempDir();
  Soup soup;
  soup.Add(Eigen::Vector3d(0, 0, 0));
  soup.Add(Eigen::Vector3d(0, 0, 1));
  for (int page = 0; page < 3; ++page) {
    const double a = 2.0 * M_PI * page / 3.0;
    const Eigen::Vector3d out(std::cos(a), std::sin(a), 0);
    const int p = soup.Add(out), q = soup.Add(out + Eigen::Vector3d(0, 0, 1));
    soup.faces.push_back({0, p, q, 1});
  }
  const TriangleMesh mesh = LoadMesh(soup.Write(dir, "book.off"));
  EXPECT_EQ(mesh.diagnostics().non_manifold_edges_split, 1);
  EXPECT_EQ(mesh.diagnostics().components, 3);
  EXPECT_EQ(mesh.num_vertices(), 12);
  EXPECT_EQ(mesh.diagnostics().boundary_edges, 12);  // four sides of each page
  // Every edge on the spine (x = y = 0) is a boundary edge.
  int spine = 0;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d a = mesh.vertices().row(mesh.faces()(f, e)),
                            b = mesh.vertices().row(mesh.faces()(f, (e + 1) % 3));
      if (a.head<2>().norm() + b.head<2>().norm() > 0.0) continue;
      ++spine;
      EXPECT_EQ(mesh.neighbours()(f, e), kNoFace);
    }
  EXPECT_EQ(spine, 3);
  ExpectPlansOnItsSheets(mesh, 2);
}

// Two closed tetrahedra sharing an edge (four faces on it): two closed solids.
TEST(Repair, TwoTetrahedraOnOneEdgeAreTwoClosedSolids) {
  const std::string dir = TempDir();
  Soup soup;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0),
        Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(-1, -1, 0)})
    soup.Add(p);
  for (const int a : {2, 4}) {
    const int b = a + 1;  // tetrahedron 0, 1, a, b
    soup.faces.push_back({0, 1, a});
    soup.faces.push_back({0, a, b});
    soup.faces.push_back({0, b, 1});
    soup.faces.push_back({1, b, a});
  }
  const TriangleMesh mesh = LoadMesh(soup.Write(dir, "tetrahedra.off"));
  EXPECT_EQ(mesh.diagnostics().non_manifold_edges_split, 1);
  EXPECT_EQ(mesh.diagnostics().components, 2);
  EXPECT_EQ(mesh.num_vertices(), 8);
  EXPECT_TRUE(mesh.closed());
  EXPECT_NEAR(*mesh.volume(), 2.0 / 6.0, 1e-15);
  ExpectPlansOnItsSheets(mesh, 4);
}

// Repeated faces (the same and the reversed winding) are dropped; a face listed by both of two
// boxes glued there is their inner wall and goes with its copies, leaving the union's surface.
TEST(Repair, RepeatedFacesAreDroppedAndAnInnerWallGoesWithItsCopies) {
  const std::string dir = TempDir();
  Soup cube = Box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  cube.faces.push_back(cube.faces[0]);
  cube.faces.push_back({cube.faces[5][2], cube.faces[5][1], cube.faces[5][0]});
  const TriangleMesh repeated = LoadMesh(cube.Write(dir, "repeated.off"));
  EXPECT_EQ(repeated.diagnostics().duplicate_faces_dropped, 2);
  EXPECT_EQ(repeated.diagnostics().inner_faces_dropped, 0);
  EXPECT_EQ(repeated.num_faces(), 12);
  EXPECT_NEAR(*repeated.volume(), 1.0, 1e-15);

  // [0,1]^3 and [1,2]x[0,1]^2, each closed: the square x = 1 is listed by both.
  Soup boxes = Box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  boxes.Append(Box(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 1, 1)));
  const std::string path = boxes.Write(dir, "glued.off");
  EXPECT_THAT([&] { LoadMesh(path, {}, Strict()); },
              ThrowsMessage<InputError>(::testing::HasSubstr("non-manifold edge(s)")));
  const TriangleMesh glued = LoadMesh(path);
  const MeshDiagnostics& d = glued.diagnostics();
  EXPECT_EQ(d.duplicate_vertices_merged, 4);
  EXPECT_EQ(d.duplicate_faces_dropped, 2);
  EXPECT_EQ(d.inner_faces_dropped, 2);
  EXPECT_EQ(d.non_manifold_edges_split, 0);
  EXPECT_EQ(glued.num_faces(), 20);
  EXPECT_EQ(glued.num_vertices(), 12);
  EXPECT_EQ(d.components, 1);
  EXPECT_TRUE(glued.closed());
  EXPECT_NEAR(*glued.volume(), 2.0, 1e-15);
  EXPECT_TRUE(glued.center_of_mass().isApprox(Eigen::Vector3d(1, 0.5, 0.5), 1e-14));
  const PlanResult plan = ExpectPlansOnItsSheets(glued, 6);
  EXPECT_GT(plan.q, 0.0);  // a box: force closure
}

template <typename T>
void Append(std::string& s, T x) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &x, sizeof(T));  // little-endian host
  s.append(bytes, sizeof(T));
}

// A cube of side 2 turned by a seeded rotation, each of its faces an n x n grid written with its
// own vertices, in float32, each computed from its own face's corner and edges: the seams' two
// sides are the same points rounded along different ways, a few float32 units apart.
struct SeamedCube {
  std::vector<std::array<float, 3>> points;
  std::vector<std::array<int, 3>> triangles;
};

SeamedCube MakeSeamedCube(int n, std::uint64_t seed) {
  Rng rng(seed);
  const Eigen::Quaterniond q(Uniform01(rng) - 0.5, Uniform01(rng) - 0.5, Uniform01(rng) - 0.5,
                             Uniform01(rng) - 0.5);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const Eigen::Vector3d shift(0.3, -0.7, 0.45);
  SeamedCube cube;
  // Each face: a corner and two edges, counter-clockwise seen from outside.
  for (int axis = 0; axis < 3; ++axis)
    for (const int side : {-1, 1}) {
      const Eigen::Vector3d normal = side * Eigen::Vector3d::Unit(axis);
      Eigen::Vector3d u = Eigen::Vector3d::Unit((axis + 1) % 3),
                      v = Eigen::Vector3d::Unit((axis + 2) % 3);
      if (side < 0) std::swap(u, v);
      const Eigen::Vector3d corner = normal - u - v;
      const Eigen::Vector3d o = R * corner + shift, du = R * (2.0 * u), dv = R * (2.0 * v);
      const int first = static_cast<int>(cube.points.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          std::array<float, 3> p;
          for (int k = 0; k < 3; ++k) {
            const float a = static_cast<float>(i) / n, b = static_cast<float>(j) / n;
            p[k] = static_cast<float>(o(k)) + a * static_cast<float>(du(k)) +
                   b * static_cast<float>(dv(k));
          }
          cube.points.push_back(p);
        }
      const auto at = [&](int i, int j) { return first + i * (n + 1) + j; };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          cube.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
          cube.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
  return cube;
}

TEST(Repair, Float32SeamsOfSeparatelyWeldedFacesAreMergedWithinTheTolerance) {
  const std::string dir = TempDir();
  const int n = 4;
  const SeamedCube cube = MakeSeamedCube(n, 20240917);
  // Binary STL (every corner written out) and a binary PLY of float x, y, z with each face's own
  // vertices.
  std::string stl(80, ' ');
  Append<std::uint32_t>(stl, static_cast<std::uint32_t>(cube.triangles.size()));
  for (const auto& t : cube.triangles) {
    for (int k = 0; k < 3; ++k) Append<float>(stl, 0.0f);
    for (const int v : t)
      for (const float x : cube.points[v]) Append<float>(stl, x);
    Append<std::uint16_t>(stl, 0);
  }
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                    std::to_string(cube.points.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(cube.triangles.size()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : cube.points)
    for (const float x : p) Append<float>(ply, x);
  for (const auto& t : cube.triangles) {
    Append<std::uint8_t>(ply, 3);
    for (const int v : t) Append<std::int32_t>(ply, v);
  }
  float largest = 0.0f;
  for (const auto& p : cube.points)
    for (const float x : p) largest = std::max(largest, std::abs(x));
  for (const auto& [name, bytes] : {std::pair{"seams.stl", stl}, {"seams.ply", ply}}) {
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << bytes;
    // Equal coordinates alone leave the seams open: they are not exactly equal.
    const TriangleMesh exact = LoadMesh(path, {}, Strict());
    EXPECT_FALSE(exact.closed()) << name;
    EXPECT_GT(exact.diagnostics().boundary_edges, 0) << name;
    EXPECT_GT(exact.num_vertices(), 6 * n * n + 2) << name;
    const TriangleMesh mesh = LoadMesh(path);
    const MeshDiagnostics& d = mesh.diagnostics();
    EXPECT_TRUE(mesh.closed()) << name;
    EXPECT_EQ(d.components, 1) << name;
    EXPECT_EQ(mesh.num_vertices(), 6 * n * n + 2) << name;
    EXPECT_EQ(mesh.num_faces(), 12 * n * n) << name;
    EXPECT_EQ(d.degenerate_faces_dropped, 0) << name;
    EXPECT_EQ(d.vertices_merged_within_tolerance,
              d.input_vertices - d.duplicate_vertices_merged - mesh.num_vertices())
        << name;
    EXPECT_EQ(d.merge_distance, LoadOptions::kDefaultMergeTolerance * largest) << name;
    EXPECT_NEAR(*mesh.volume(), 8.0, 8.0 * 1e-6) << name;
    EXPECT_TRUE(mesh.center_of_mass().isApprox(Eigen::Vector3d(0.3, -0.7, 0.45), 1e-6)) << name;
    // merge_tolerance 0: exact merging only, as strict.
    LoadOptions exact_only;
    exact_only.merge_tolerance = 0.0;
    EXPECT_EQ(LoadMesh(path, {}, exact_only).num_vertices(), exact.num_vertices()) << name;
    const PlanResult plan = ExpectPlansOnItsSheets(mesh, 8);
    EXPECT_GT(plan.q, 0.0) << name;
  }
}

// The fraction of faces whose normal points away from `centre`.
double OutwardShare(const TriangleMesh& mesh, const Eigen::Vector3d& centre) {
  int out = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += mesh.vertices().row(mesh.faces()(f, k)).transpose() / 3.0;
    out += mesh.face_normals().row(f).dot(c - centre) > 0.0;
  }
  return static_cast<double>(out) / mesh.num_faces();
}

// A bowl (a cap of the unit sphere) written facing inward, a third of its faces the other way:
// made consistent and outward (away from the sphere's centre).
TEST(Repair, AnInwardInconsistentSheetIsTurnedConsistentlyOutwardAndPlans) {
  const std::string dir = TempDir();
  const TriangleMesh sphere = testing_meshes::UvSphere(24, 12);
  Soup bowl;
  for (int v = 0; v < sphere.num_vertices(); ++v) bowl.Add(sphere.vertices().row(v));
  for (int f = 0; f < sphere.num_faces(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += sphere.vertices().row(sphere.faces()(f, k)).transpose();
    if (c.z() < 0.6) continue;
    const auto t = sphere.faces().row(f);
    if (bowl.faces.size() % 3 == 0)
      bowl.faces.push_back({t(0), t(1), t(2)});
    else
      bowl.faces.push_back({t(2), t(1), t(0)});
  }
  const TriangleMesh mesh = LoadMesh(bowl.Write(dir, "bowl.off"));
  EXPECT_FALSE(mesh.closed());
  EXPECT_TRUE(mesh.diagnostics().reoriented);
  EXPECT_EQ(mesh.diagnostics().orientation_ambiguous, 0);
  EXPECT_EQ(OutwardShare(mesh, Eigen::Vector3d::Zero()), 1.0);
  EXPECT_EQ(mesh.center_of_mass_basis(), CenterOfMassBasis::kArea);
  ExpectPlansOnItsSheets(mesh, 9);
}

// The projective plane in 6 vertices and 10 triangles (each edge on two of them), at seeded
// points: a closed surface with one side only, which no winding of its faces orients. It is cut
// open along edges until it can be, and says so; each cut edge is a boundary edge of both faces.
TEST(Repair, AOneSidedSurfaceIsCutOpenToBeOrientedAndSaysSo) {
  const std::string dir = TempDir();
  Rng rng(606);
  Soup soup;
  for (int v = 0; v < 6; ++v)
    soup.Add(Eigen::Vector3d(Uniform01(rng), Uniform01(rng), Uniform01(rng)));
  soup.faces = {{0, 1, 3}, {0, 1, 5}, {0, 2, 3}, {0, 2, 4}, {0, 4, 5},
                {1, 2, 4}, {1, 2, 5}, {1, 3, 4}, {2, 3, 5}, {3, 4, 5}};
  const TriangleMesh mesh = LoadMesh(soup.Write(dir, "projective_plane.off"));
  const MeshDiagnostics& d = mesh.diagnostics();
  EXPECT_GT(d.one_sided_edges_cut, 0);
  EXPECT_EQ(d.boundary_edges, 2 * d.one_sided_edges_cut);
  EXPECT_EQ(d.non_manifold_edges_split + d.non_manifold_vertices, 0);
  EXPECT_GT(mesh.num_vertices(), 6);
  EXPECT_EQ(mesh.num_faces(), 10);
  ExpectPlansOnItsSheets(mesh, 12);
}

// The UV sphere without its top fan: a small hole, a regular polygon of `segments` sides at
// z = cos(pi / rings). Filled for the centre of mass (the faces stay open), the volume is the
// closed sphere's less the pyramid over the hole, and the centre of mass moves accordingly.
TEST(FillHoles, ASmallHoleIsClosedForTheCentreOfMassOnlyAndALargeOneIsNot) {
  const int segments = 24, rings = 12;
  const TriangleMesh sphere = testing_meshes::UvSphere(segments, rings);
  ASSERT_NEAR(sphere.center_of_mass().norm(), 0.0, 1e-15);
  const auto without = [&](auto drop) {
    std::vector<int> kept;
    for (int f = 0; f < sphere.num_faces(); ++f)
      if (!drop(f)) kept.push_back(f);
    Eigen::MatrixX3i F(kept.size(), 3);
    for (std::size_t i = 0; i < kept.size(); ++i) F.row(i) = sphere.faces().row(kept[i]);
    return F;
  };
  const Eigen::MatrixX3i open = without([&](int f) { return f < segments; });
  LoadOptions fill;
  fill.fill_holes = true;
  const TriangleMesh as_is(RepairTriangles(sphere.vertices(), open));
  const TriangleMesh filled(RepairTriangles(sphere.vertices(), open, {}, {}, fill));
  EXPECT_EQ(as_is.diagnostics().holes, 1);
  EXPECT_EQ(as_is.diagnostics().holes_filled, 0);
  EXPECT_EQ(as_is.center_of_mass_basis(), CenterOfMassBasis::kArea);
  EXPECT_FALSE(as_is.volume().has_value());
  EXPECT_EQ(filled.diagnostics().holes, 1);
  EXPECT_EQ(filled.diagnostics().holes_filled, 1);
  EXPECT_EQ(filled.center_of_mass_basis(), CenterOfMassBasis::kVolumeFilledHoles);
  // The walked faces are the same.
  EXPECT_FALSE(filled.closed());
  EXPECT_EQ(filled.faces(), as_is.faces());
  EXPECT_EQ(filled.neighbours(), as_is.neighbours());
  const double c1 = std::cos(M_PI / rings), rho = std::sin(M_PI / rings);
  const double base = 0.5 * segments * rho * rho * std::sin(2.0 * M_PI / segments);
  const double pyramid = base * (1.0 - c1) / 3.0, pyramid_z = c1 + (1.0 - c1) / 4.0;
  ASSERT_TRUE(filled.volume().has_value());
  const double volume = *sphere.volume() - pyramid;
  EXPECT_NEAR(*filled.volume(), volume, 1e-13);
  EXPECT_NEAR(filled.center_of_mass().z(), -pyramid * pyramid_z / volume, 1e-13);
  EXPECT_NEAR(filled.center_of_mass().head<2>().norm(), 0.0, 1e-13);

  // The lower hemisphere: its rim is about twice the diagonal of its box, not a small hole.
  const Eigen::MatrixX3i bowl = without([&](int f) {
    double z = 0.0;
    for (int k = 0; k < 3; ++k) z += sphere.vertices()(sphere.faces()(f, k), 2);
    return z > 0.0;
  });
  const TriangleMesh large(RepairTriangles(sphere.vertices(), bowl, {}, {}, fill));
  EXPECT_EQ(large.diagnostics().holes, 1);
  EXPECT_EQ(large.diagnostics().holes_filled, 0);
  EXPECT_EQ(large.center_of_mass_basis(), CenterOfMassBasis::kArea);
  fill.max_hole_perimeter = 3.0;
  const TriangleMesh closed_bowl(RepairTriangles(sphere.vertices(), bowl, {}, {}, fill));
  EXPECT_EQ(closed_bowl.diagnostics().holes_filled, 1);
  EXPECT_EQ(closed_bowl.center_of_mass_basis(), CenterOfMassBasis::kVolumeFilledHoles);
  EXPECT_NEAR(*closed_bowl.volume(), *sphere.volume() / 2.0, 1e-13);
  ExpectPlansOnItsSheets(filled, 10);
}

TEST(LoadOptions, IsValidNamesTheValueOutOfRange) {
  LoadOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.merge_tolerance = -1e-9;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why,
            "merge_tolerance must be in [0, 0.001] (relative to the largest coordinate), got "
            "-1.0000000000000001e-09");
  o.merge_tolerance = 0.0;
  o.max_hole_perimeter = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "max_hole_perimeter must be > 0 (relative to the bounding box's diagonal), got 0");
  EXPECT_THAT(
      [&] {
        RepairTriangles(testing_meshes::Cube().vertices(), testing_meshes::Cube().faces(), {}, {},
                        o);
      },
      ThrowsMessage<InputError>(why));
}

}  // namespace
}  // namespace trigrasp
