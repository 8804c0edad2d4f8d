#include "trigrasp/mesh/triangle_mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/mesh/repair_soup.h"

namespace trigrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TriangleMesh Tetrahedron() {
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Eigen::MatrixX3i F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return TriangleMesh(V, F);
}

// Axis-aligned box [lo, hi], 12 triangles, outward.
std::pair<Eigen::MatrixX3d, Eigen::MatrixX3i> Box(const Eigen::Vector3d& lo,
                                                  const Eigen::Vector3d& hi) {
  Eigen::MatrixX3d V(8, 3);
  for (int i = 0; i < 8; ++i)
    V.row(i) << (i & 1 ? hi.x() : lo.x()), (i & 2 ? hi.y() : lo.y()), (i & 4 ? hi.z() : lo.z());
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 3, 0, 3, 1,  // z = lo
      4, 5, 7, 4, 7, 6,   // z = hi
      0, 1, 5, 0, 5, 4,   // y = lo
      2, 6, 7, 2, 7, 3,   // y = hi
      0, 4, 6, 0, 6, 2,   // x = lo
      1, 3, 7, 1, 7, 5;   // x = hi
  return {V, F};
}

// Unit icosphere subdivided `levels` times, vertices on the sphere of radius r around c.
std::pair<Eigen::MatrixX3d, Eigen::MatrixX3i> Icosphere(int levels, double r,
                                                        const Eigen::Vector3d& c) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                cc = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, cc});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], cc, b});
      g.push_back({a, b, cc});
    }
    f = g;
  }
  Eigen::MatrixX3d V(v.size(), 3);
  for (size_t i = 0; i < v.size(); ++i) V.row(i) = (c + r * v[i]).transpose();
  Eigen::MatrixX3i F(f.size(), 3);
  for (size_t i = 0; i < f.size(); ++i) F.row(i) << f[i][0], f[i][1], f[i][2];
  return {V, F};
}

// Each neighbour relation is symmetric and the two faces share exactly the edge's vertices.
void ExpectNeighboursConsistent(const TriangleMesh& mesh) {
  const auto& F = mesh.faces();
  const auto& adj = mesh.neighbours();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int e = 0; e < 3; ++e) {
      const int g = adj(f, e);
      if (g == kNoFace) continue;
      ASSERT_GE(g, 0);
      ASSERT_LT(g, mesh.num_faces());
      const std::set<int> edge = {F(f, e), F(f, (e + 1) % 3)};
      std::set<int> shared;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          if (F(f, a) == F(g, b)) shared.insert(F(f, a));
      EXPECT_EQ(shared, edge) << "faces " << f << " and " << g;
      int back = 0;
      for (int k = 0; k < 3; ++k) {
        if (adj(g, k) != f) continue;
        ++back;
        EXPECT_EQ((std::set<int>{F(g, k), F(g, (k + 1) % 3)}), edge);
        // Consistent orientation: the neighbour runs along the edge the other way.
        EXPECT_EQ(F(g, k), F(f, (e + 1) % 3));
      }
      EXPECT_EQ(back, 1);
    }
  }
}

void ExpectNormalsOutward(const TriangleMesh& mesh, const Eigen::Vector3d& inside) {
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d centroid =
        (mesh.vertices().row(mesh.faces()(f, 0)) + mesh.vertices().row(mesh.faces()(f, 1)) +
         mesh.vertices().row(mesh.faces()(f, 2)))
            .transpose() /
        3.0;
    EXPECT_GT(mesh.face_normals().row(f).dot(centroid - inside), 0.0) << "face " << f;
    EXPECT_NEAR(mesh.face_normals().row(f).norm(), 1.0, 1e-14);
  }
}

TEST(TriangleMesh, TetrahedronNeighboursVolumeAndCentroid) {
  const TriangleMesh mesh = Tetrahedron();
  ExpectNeighboursConsistent(mesh);
  for (int f = 0; f < 4; ++f)
    for (int e = 0; e < 3; ++e) EXPECT_NE(mesh.neighbours()(f, e), kNoFace);
  EXPECT_TRUE(mesh.closed());
  EXPECT_EQ(mesh.diagnostics().components, 1);
  ASSERT_TRUE(mesh.volume().has_value());
  EXPECT_NEAR(*mesh.volume(), 1.0 / 6.0, 1e-15);
  EXPECT_TRUE(mesh.center_of_mass().isApprox(Eigen::Vector3d(0.25, 0.25, 0.25), 1e-14));
  EXPECT_NEAR(mesh.max_radius(), std::sqrt(0.75 * 0.75 + 2 * 0.25 * 0.25), 1e-14);
  EXPECT_NEAR(mesh.area(), 1.5 + std::sqrt(3.0) / 2.0, 1e-14);
  EXPECT_FALSE(mesh.diagnostics().reoriented);
  ExpectNormalsOutward(mesh, mesh.center_of_mass());
}

TEST(TriangleMesh, InwardTetrahedronIsFlippedOutward) {
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Eigen::MatrixX3i F(4, 3);
  F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
  const TriangleMesh mesh(V, F);
  EXPECT_TRUE(mesh.diagnostics().reoriented);
  EXPECT_NEAR(*mesh.volume(), 1.0 / 6.0, 1e-15);
  ExpectNormalsOutward(mesh, Eigen::Vector3d(0.25, 0.25, 0.25));
  ExpectNeighboursConsistent(mesh);
  // Each face's corners are reversed, (a, b, c) to (c, b, a): a file written with every face
  // reversed so reads as the original exactly.
  for (int f = 0; f < 4; ++f)
    EXPECT_EQ(mesh.faces().row(f), Eigen::RowVector3i(F(f, 2), F(f, 1), F(f, 0)));
}

TEST(TriangleMesh, CubeKeepsFaceOrderAndHasAnalyticMeasures) {
  const auto [V, F] = Box({0, 1, 2}, {2, 3, 4});
  const TriangleMesh mesh(V, F);
  EXPECT_EQ(mesh.faces(), F);
  EXPECT_EQ(mesh.vertices(), V);
  ExpectNeighboursConsistent(mesh);
  EXPECT_TRUE(mesh.closed());
  EXPECT_NEAR(*mesh.volume(), 8.0, 1e-13);
  EXPECT_NEAR(mesh.area(), 24.0, 1e-13);
  EXPECT_TRUE(mesh.center_of_mass().isApprox(Eigen::Vector3d(1, 2, 3), 1e-14));
  EXPECT_NEAR(mesh.max_radius(), std::sqrt(3.0), 1e-14);
  EXPECT_EQ(mesh.bbox_min(), Eigen::Vector3d(0, 1, 2));
  EXPECT_EQ(mesh.bbox_max(), Eigen::Vector3d(2, 3, 4));
  ExpectNormalsOutward(mesh, Eigen::Vector3d(1, 2, 3));
  const auto& cdf = mesh.area_cdf();
  EXPECT_EQ(cdf(11), 1.0);
  for (int f = 0; f < 12; ++f) EXPECT_NEAR(cdf(f), (f + 1) / 12.0, 1e-15);
}

TEST(TriangleMesh, InconsistentFaceIsReorientedInPlace) {
  auto [V, F] = Box({0, 0, 0}, {1, 1, 1});
  std::swap(F(5, 1), F(5, 2));  // one inward face
  const TriangleMesh mesh(V, F);
  EXPECT_TRUE(mesh.diagnostics().reoriented);
  ASSERT_EQ(mesh.num_faces(), 12);
  for (int f = 0; f < 12; ++f) {
    EXPECT_EQ((std::set<int>{mesh.faces()(f, 0), mesh.faces()(f, 1), mesh.faces()(f, 2)}),
              (std::set<int>{F(f, 0), F(f, 1), F(f, 2)}));
  }
  ExpectNormalsOutward(mesh, Eigen::Vector3d(0.5, 0.5, 0.5));
  ExpectNeighboursConsistent(mesh);
  EXPECT_NEAR(*mesh.volume(), 1.0, 1e-14);
}

TEST(TriangleMesh, FineSphereVolumeAndCentreWithinDiscretisationBound) {
  const Eigen::Vector3d c(1.0, -2.0, 0.5);
  const double r = 1.5;
  const auto [V, F] = Icosphere(4, r, c);
  const TriangleMesh mesh(V, F);
  ASSERT_EQ(mesh.num_faces(), 20 * 256);
  ExpectNeighboursConsistent(mesh);
  // The polyhedron lies between the sphere and the ball of radius r_in, the nearest face plane.
  double r_in = r;
  for (int f = 0; f < mesh.num_faces(); ++f)
    r_in = std::min(r_in, mesh.face_normals().row(f).dot(V.row(F(f, 0)) - c.transpose()));
  const double ball = 4.0 / 3.0 * M_PI;
  EXPECT_LT(*mesh.volume(), ball * r * r * r);
  EXPECT_GT(*mesh.volume(), ball * r_in * r_in * r_in);
  EXPECT_LT(mesh.area(), 4.0 * M_PI * r * r);
  EXPECT_GT(mesh.area(), 4.0 * M_PI * r_in * r_in);
  // The icosphere is centrally symmetric, so its centroid is c up to rounding.
  EXPECT_LT((mesh.center_of_mass() - c).norm(), 1e-12);
  EXPECT_NEAR(mesh.max_radius(), r, 1e-12);
}

TEST(TriangleMesh, OpenBoxReportsBoundaryAndAreaCentroid) {
  auto [V, F] = Box({0, 0, 0}, {1, 1, 1});
  Eigen::MatrixX3i open(10, 3);
  open << F.topRows(2), F.bottomRows(8);  // without the top (z = 1)
  const TriangleMesh mesh(V, open);
  EXPECT_FALSE(mesh.closed());
  EXPECT_EQ(mesh.diagnostics().boundary_edges, 4);
  EXPECT_FALSE(mesh.volume().has_value());
  int boundary = 0;
  for (int f = 0; f < 10; ++f)
    for (int e = 0; e < 3; ++e) {
      if (mesh.neighbours()(f, e) != kNoFace) continue;
      ++boundary;
      EXPECT_EQ(mesh.vertices()(open(f, e), 2), 1.0);
      EXPECT_EQ(mesh.vertices()(open(f, (e + 1) % 3), 2), 1.0);
    }
  EXPECT_EQ(boundary, 4);
  ExpectNeighboursConsistent(mesh);
  EXPECT_TRUE(mesh.center_of_mass().isApprox(Eigen::Vector3d(0.5, 0.5, 0.4), 1e-14));
  EXPECT_EQ(mesh.faces(), open);
}

TEST(TriangleMesh, TwoBoxesAreTwoComponents) {
  const auto [V1, F1] = Box({0, 0, 0}, {1, 1, 1});
  const auto [V2, F2] = Box({3, 0, 0}, {5, 2, 2});
  Eigen::MatrixX3d V(16, 3);
  V << V1, V2;
  Eigen::MatrixX3i F(24, 3);
  F << F1, (F2.array() + 8).matrix();
  const TriangleMesh mesh(V, F);
  EXPECT_EQ(mesh.diagnostics().components, 2);
  EXPECT_NEAR(*mesh.volume(), 9.0, 1e-13);
  // Volume centroid: (1 * 0.5 + 8 * 4) / 9 in x.
  EXPECT_NEAR(mesh.center_of_mass().x(), (0.5 + 32.0) / 9.0, 1e-13);
}

// Three triangles on the edge 0-1: each becomes a sheet of its own, with its own copy of the
// edge, which is a boundary edge of each; LoadOptions::strict refuses the edge instead.
TEST(TriangleMesh, NonManifoldEdgeIsSplitIntoSheetsOrRefusedWhenStrict) {
  Eigen::MatrixX3d V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  Eigen::MatrixX3i F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  LoadOptions strict;
  strict.strict = true;
  EXPECT_THAT([&] { TriangleMesh{RepairTriangles(V, F, {}, {}, strict)}; },
              ThrowsMessage<InputError>(
                  "1 non-manifold edge(s) (shared by more than two faces), e.g. the edge between "
                  "vertices 0 and 1"));
  const TriangleMesh mesh(V, F);
  EXPECT_EQ(mesh.diagnostics().non_manifold_edges_split, 1);
  EXPECT_EQ(mesh.diagnostics().non_manifold_vertices, 0);
  EXPECT_EQ(mesh.diagnostics().components, 3);
  EXPECT_EQ(mesh.diagnostics().boundary_edges, 9);
  EXPECT_EQ(mesh.num_vertices(), 9);  // the edge's two ends in each of the three sheets
  for (int f = 0; f < 3; ++f)
    for (int e = 0; e < 3; ++e) EXPECT_EQ(mesh.neighbours()(f, e), kNoFace);
  // Each sheet keeps its geometry: the same three corners, each face's area 1/2.
  for (int f = 0; f < 3; ++f) EXPECT_NEAR(mesh.face_areas()(f), 0.5, 1e-15);
  ExpectNeighboursConsistent(mesh);
}

TEST(TriangleMesh, NonManifoldVertexIsSplitAndCounted) {
  // Two tetrahedra touching at vertex 0.
  Eigen::MatrixX3d V(7, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  Eigen::MatrixX3i F(8, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,  //
      0, 5, 4, 0, 4, 6, 0, 6, 5, 4, 5, 6;
  const TriangleMesh mesh(V, F);
  EXPECT_EQ(mesh.diagnostics().non_manifold_vertices, 1);
  EXPECT_EQ(mesh.num_vertices(), 8);
  EXPECT_EQ(mesh.diagnostics().components, 2);
  EXPECT_TRUE(mesh.closed());
  EXPECT_NEAR(*mesh.volume(), 2.0 / 6.0, 1e-15);
  ExpectNeighboursConsistent(mesh);
}

TEST(TriangleMesh, DegenerateFacesAreDroppedWithTheirPatchIds) {
  Eigen::MatrixX3d V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5, 0.5, 0;  // vertex 4 on edge 1-2
  Eigen::MatrixX3i F(6, 3);
  F << 0, 2, 1, 1, 4, 2, 0, 1, 3, 0, 0, 3, 0, 3, 2, 1, 2, 3;
  const TriangleMesh mesh(V, F, {10, 11, 12, 13, 14, 15});
  EXPECT_EQ(mesh.diagnostics().degenerate_faces_dropped, 2);
  EXPECT_EQ(mesh.num_faces(), 4);
  EXPECT_EQ(mesh.patch_ids(), (std::vector<int>{10, 12, 14, 15}));
  EXPECT_TRUE(mesh.closed());
}

TEST(TriangleMesh, BadArraysAreRefusedWithTheOffendingValue) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  Eigen::MatrixX3d nan_v = V;
  nan_v(1, 2) = std::nan("");
  EXPECT_THAT([&] { TriangleMesh(nan_v, F); },
              ThrowsMessage<InputError>("vertex 1 has a non-finite coordinate (nan)"));
  Eigen::MatrixX3d inf_v = V;
  inf_v(2, 0) = -INFINITY;
  EXPECT_THAT([&] { TriangleMesh(inf_v, F); },
              ThrowsMessage<InputError>("vertex 2 has a non-finite coordinate (-inf)"));
  Eigen::MatrixX3i bad_f(1, 3);
  bad_f << 0, 1, 9;
  EXPECT_THAT([&] { TriangleMesh(V, bad_f); },
              ThrowsMessage<InputError>("face 0 has vertex index 9 out of range (3 vertices)"));
  EXPECT_THAT([&] { TriangleMesh(V, Eigen::MatrixX3i(0, 3)); },
              ThrowsMessage<InputError>("no faces"));
  EXPECT_THAT(
      [&] {
        TriangleMesh(V, F, {1, 2});
      },
      ThrowsMessage<InputError>("2 patch ids for 1 faces"));
  Eigen::MatrixX3i flat(1, 3);
  flat << 0, 0, 1;
  EXPECT_THAT([&] { TriangleMesh(V, flat); },
              ThrowsMessage<InputError>("no faces (all 1 are degenerate)"));
}

TEST(TriangleMesh, SingleTriangleIsOpen) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 2, 0, 0, 0, 2, 0;
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  const TriangleMesh mesh(V, F);
  EXPECT_EQ(mesh.diagnostics().boundary_edges, 3);
  EXPECT_EQ(mesh.neighbours(), Eigen::MatrixX3i::Constant(1, 3, kNoFace));
  EXPECT_EQ(mesh.face_normals().row(0), Eigen::RowVector3d(0, 0, 1));
  EXPECT_NEAR(mesh.area(), 2.0, 1e-15);
  EXPECT_TRUE(mesh.center_of_mass().isApprox(Eigen::Vector3d(2.0 / 3, 2.0 / 3, 0), 1e-15));
}

}  // namespace
}  // namespace trigrasp
