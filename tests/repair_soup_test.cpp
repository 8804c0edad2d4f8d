// The repair unit: what RepairPolygonSoup reports and maps back, the refusals of
// TriangleMesh(CleanTriangles), and the plain-array edge table and point merge against
// brute-force versions built on ordered maps.
#include "trigrasp/mesh/repair_soup.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <numeric>
#include <set>
#include <utility>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/mesh/internal/edge_table.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

using ::testing::ThrowsMessage;

// The unit cube [0,1]^3 as six outward quads, each with its own four corners (as a mesh saved
// per patch repeats its seams): 24 points.
PolygonSoup CubeOfQuads() {
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  PolygonSoup soup;
  for (const auto& q : quads) {
    int corners[4];
    for (int k = 0; k < 4; ++k) {
      corners[k] = static_cast<int>(soup.points.size());
      soup.points.push_back({double(q[k] & 1), double((q[k] >> 1) & 1), double((q[k] >> 2) & 1)});
    }
    soup.AddPolygon(corners, 4);
  }
  return soup;
}

TEST(RepairPolygonSoup, ReportsWhatItMergedTriangulatedAndDroppedAndMapsFacesBack) {
  PolygonSoup soup = CubeOfQuads();
  const int repeat[4] = {4, 5, 6, 7};  // the second quad again, from the first one's points
  const int sliver[3] = {0, 4, 4};     // two distinct corners: degenerate
  soup.AddPolygon(repeat, 4);
  soup.AddPolygon(sliver, 3);
  const CleanTriangles clean = RepairPolygonSoup(soup, {10, 11, 12, 13, 14, 15, 16, 17});
  const MeshDiagnostics& d = clean.diagnostics;
  EXPECT_EQ(d.input_vertices, 24);
  EXPECT_EQ(d.input_polygons, 8);
  EXPECT_EQ(d.duplicate_vertices_merged, 16);
  EXPECT_EQ(d.polygons_triangulated, 7);
  EXPECT_EQ(d.degenerate_faces_dropped, 1);
  EXPECT_EQ(d.duplicate_faces_dropped, 2);
  EXPECT_FALSE(d.reoriented);
  ASSERT_EQ(clean.F.rows(), 12);
  EXPECT_EQ(clean.V.rows(), 8);
  // Points in the order of their first appearance: the first quad's four corners first.
  EXPECT_EQ(Eigen::Vector3d(clean.V.row(1)), Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(clean.source_polygon, (std::vector<int>{0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5}));
  EXPECT_EQ(clean.patch_ids, (std::vector<int>{10, 10, 11, 11, 12, 12, 13, 13, 14, 14, 15, 15}));
  const TriangleMesh mesh(clean);
  EXPECT_NEAR(*mesh.volume(), 1.0, 1e-15);
  EXPECT_EQ(mesh.source_polygons(), clean.source_polygon);
}

TEST(RepairPolygonSoup, TurnsAnInwardMeshOutwardAndSaysSo) {
  PolygonSoup soup = CubeOfQuads();
  for (int p = 0; p < soup.num_polygons(); ++p)
    std::reverse(soup.indices.begin() + soup.starts[p], soup.indices.begin() + soup.starts[p + 1]);
  const CleanTriangles clean = RepairPolygonSoup(soup);
  EXPECT_TRUE(clean.diagnostics.reoriented);
  EXPECT_NEAR(*TriangleMesh(clean).volume(), 1.0, 1e-15);
}

TEST(RepairPolygonSoup, RefusesABrokenSoupInItsOwnWords) {
  PolygonSoup soup = CubeOfQuads();
  EXPECT_THAT(
      [&] {
        RepairPolygonSoup(soup, {1, 2});
      },
      ThrowsMessage<InputError>("2 patch ids for 6 polygons"));
  soup.indices[5] = 24;
  EXPECT_THAT([&] { RepairPolygonSoup(soup); },
              ThrowsMessage<InputError>("face 1 has vertex index 24 out of range (24 vertices)"));
  EXPECT_THAT([&] { RepairPolygonSoup(PolygonSoup{}); }, ThrowsMessage<InputError>("no faces"));
}

// A tetrahedron's clean triangles, then one thing wrong at a time.
TEST(TriangleMesh, BuiltFromCleanTrianglesOnlyValidates) {
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Eigen::MatrixX3i F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  const CleanTriangles clean = RepairTriangles(V, F);
  EXPECT_EQ(TriangleMesh(clean).faces(), F);
  CleanTriangles flipped_one = clean;
  std::swap(flipped_one.F(1, 1), flipped_one.F(1, 2));
  EXPECT_THAT([&] { TriangleMesh{flipped_one}; },
              ThrowsMessage<InputError>(
                  "the faces are not consistently oriented (RepairTriangles orients them)"));
  CleanTriangles inward = clean;
  for (int f = 0; f < 4; ++f) std::swap(inward.F(f, 1), inward.F(f, 2));
  EXPECT_THAT(
      [&] { TriangleMesh{inward}; },
      ThrowsMessage<InputError>("the closed mesh faces inward (RepairTriangles turns it outward)"));
  CleanTriangles flat = clean;
  flat.V.row(3) << 0.5, 0.5, 0.0;
  flat.F.row(3) << 1, 2, 3;  // on the edge 1-2
  EXPECT_THAT([&] { TriangleMesh{flat}; },
              ThrowsMessage<InputError>("face 3 is degenerate (RepairTriangles drops it)"));
}

// The edge table against an ordered map of edges, on random triangles over few vertices (so
// that many edges have one, two or more faces, in both directions).
TEST(EdgeTable, AgreesWithAnOrderedMapOfEdges) {
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int nv = 4 + UniformInt(rng, 8), nf = 1 + UniformInt(rng, 12);
    Eigen::MatrixX3i F(nf, 3);
    for (int f = 0; f < nf; ++f) {
      do {
        for (int k = 0; k < 3; ++k) F(f, k) = UniformInt(rng, nv);
      } while (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2));
    }
    std::map<std::pair<int, int>, std::vector<int>> edges;  // half-edges 3 f + e
    for (int f = 0; f < nf; ++f)
      for (int e = 0; e < 3; ++e) {
        const int a = F(f, e), b = F(f, (e + 1) % 3);
        edges[{std::min(a, b), std::max(a, b)}].push_back(3 * f + e);
      }
    int non_manifold = 0, boundary = 0;
    bool consistent = true;
    std::pair<int, int> example{-1, -1};
    for (const auto& [edge, half] : edges) {
      if (half.size() == 1) ++boundary;
      if (half.size() > 2 && non_manifold++ == 0) example = edge;
      if (half.size() == 2) {
        auto forward = [&](int h) { return F(h / 3, h % 3) < F(h / 3, (h % 3 + 1) % 3); };
        consistent = consistent && forward(half[0]) != forward(half[1]);
      }
    }
    const internal::EdgeTable table = internal::BuildEdgeTable(F, nv);
    EXPECT_EQ(table.non_manifold, non_manifold);
    EXPECT_EQ(table.example, example);
    EXPECT_EQ(table.boundary, boundary);
    if (non_manifold > 0) continue;
    EXPECT_EQ(table.consistent, consistent);
    for (const auto& [edge, half] : edges) {
      const int f = half[0] / 3, e = half[0] % 3;
      EXPECT_EQ(table.neighbours(f, e), half.size() == 2 ? half[1] / 3 : kNoFace);
    }
    // Fans at each vertex: faces at v joined when they share a second vertex.
    int non_manifold_vertices = 0;
    for (int v = 0; v < nv; ++v) {
      std::vector<int> at;
      for (int f = 0; f < nf; ++f)
        if (F(f, 0) == v || F(f, 1) == v || F(f, 2) == v) at.push_back(f);
      std::vector<int> fan(at.size());
      std::iota(fan.begin(), fan.end(), 0);
      for (bool changed = true; changed;) {
        changed = false;
        for (size_t i = 0; i < at.size(); ++i)
          for (size_t j = 0; j < at.size(); ++j) {
            int shared = 0;
            for (int a = 0; a < 3; ++a)
              for (int b = 0; b < 3; ++b) shared += F(at[i], a) == F(at[j], b);
            if (shared >= 2 && fan[j] < fan[i]) fan[i] = fan[j], changed = true;
          }
      }
      non_manifold_vertices += std::set<int>(fan.begin(), fan.end()).size() > 1;
    }
    EXPECT_EQ(internal::CountNonManifoldVertices(F, table, nv), non_manifold_vertices);
  }
}

// The point merge against an ordered map (which also takes -0 for 0).
TEST(MergeIdenticalPoints, AgreesWithAnOrderedMapAndKeepsFirstAppearances) {
  Rng rng(11);
  std::vector<std::array<double, 3>> points;
  const double values[] = {0.0, -0.0, 1.0, 0.5, -2.0};
  for (int i = 0; i < 2000; ++i)
    points.push_back(
        {values[UniformInt(rng, 5)], values[UniformInt(rng, 5)], values[UniformInt(rng, 5)]});
  std::vector<std::array<double, 3>> unique;
  const std::vector<int> remap = internal::MergeIdenticalPoints(points, &unique);
  std::map<std::array<double, 3>, int> seen;
  std::vector<std::array<double, 3>> expected;
  for (size_t i = 0; i < points.size(); ++i) {
    const auto [it, inserted] = seen.emplace(points[i], static_cast<int>(expected.size()));
    if (inserted) expected.push_back(points[i]);
    EXPECT_EQ(remap[i], it->second);
  }
  EXPECT_EQ(unique.size(), 64u);  // 4 distinct values per coordinate
  for (size_t j = 0; j < unique.size(); ++j)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::signbit(unique[j][k]), std::signbit(expected[j][k]));  // the first kept
}

}  // namespace
}  // namespace trigrasp
