#pragma once

// Repairing a polygon soup into clean triangles: the loader's second unit, between reading
// (read_soup.h) and the TriangleMesh, which only validates and derives.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "trigrasp/mesh/load_options.h"
#include "trigrasp/mesh/polygon_soup.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp {

// A triangle array the TriangleMesh accepts as it is: finite, no degenerate face, no repeated
// triangle, no unused vertex, every edge on at most two faces, consistently oriented, and a
// closed mesh facing outward. `diagnostics` reports what the repair did (its counts of the input,
// merges, drops, triangulations, splits and flips); the mesh adds what it derives.
struct CleanTriangles {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  std::vector<int> patch_ids;       // empty, or one per face
  std::vector<int> source_polygon;  // per face, the input polygon it came from (empty when the
                                    // repair started from triangles: RepairTriangles)
  // With LoadOptions::fill_holes: triangles over V that close holes of F, oriented as F, for the
  // centre of mass and the volume only (the planner walks on F). Empty otherwise.
  Eigen::MatrixX3i hole_faces;
  MeshDiagnostics diagnostics;
};

// The whole repair of a soup: polygons of fewer than 3 corners skipped (refused when
// options.strict), identical points merged (first appearance kept), repeated corners removed,
// polygons with fewer than 3 distinct corners dropped, polygons ear-clipped, repeated triangles
// dropped (the first kept), unused vertices dropped, then RepairTriangles. When `patch_ids` is
// not empty it holds one id per polygon, and the ids follow their polygons. The soup's reader
// counts are carried into the diagnostics. Throws InputError (without a path) for invalid
// options, a wrong number of patch ids, no faces left, non-finite coordinates, indices out of
// range, and with options.strict a short polygon or a non-manifold edge.
CleanTriangles RepairPolygonSoup(const PolygonSoup& soup, const std::vector<int>& patch_ids = {},
                                 const LoadOptions& options = {});

// The triangle part of the repair, in this order:
//  1. degenerate triangles (height below 1e-12 of the longest edge) dropped;
//  2. when the faces have boundary edges, the vertices on them merged within the tolerance
//     (LoadOptions::merge_tolerance; not when strict): each in increasing index order takes every
//     later one within the distance that no earlier one took; the faces this makes degenerate or
//     repeated dropped, unused vertices dropped;
//  3. non-manifold edges (more than two faces) and vertices split apart and an inconsistent
//     orientation made consistent (CGAL's orient_polygon_soup, which gives each sheet that meets
//     at a non-manifold edge its own copies of the edge's vertices); with strict a non-manifold
//     edge is refused instead;
//  4. a closed mesh turned outward (one shell by the sign of its volume, several by CGAL's
//     orient_to_bound_a_volume), an open one component by component: out is the side from which
//     the component, closed by the cone from its area centroid to its boundary, encloses a
//     positive volume, and for a sheet (no volume) the side its summed area vector points along
//     on its largest axis (counted in orientation_ambiguous);
//  5. with fill_holes, the holes no longer than max_hole_perimeter closed by CGAL's
//     triangulate_hole into hole_faces.
// A flipped face (a, b, c) becomes (c, b, a), so reversing every face of the input changes
// nothing. Throws InputError for invalid options, no faces, a wrong number of patch ids, a
// non-finite coordinate, an index out of range, a one-sided surface (a Klein bottle), or with
// strict a non-manifold edge.
CleanTriangles RepairTriangles(Eigen::MatrixX3d V, Eigen::MatrixX3i F,
                               std::vector<int> patch_ids = {}, MeshDiagnostics diagnostics = {},
                               const LoadOptions& options = {});

namespace internal {

// Numbers points one at a time, identical coordinates (== on each, so -0 and 0 are one) as one
// point, in the order of their first appearance (an open-addressing hash table that grows).
class PointMerger {
 public:
  explicit PointMerger(std::size_t expected = 0);
  // The index of p among the distinct points added so far (a new one when p is new).
  int Add(const std::array<double, 3>& p);
  std::size_t size() const { return points_.size(); }
  // The distinct points, in order; the merger is empty afterwards.
  std::vector<std::array<double, 3>> TakePoints();

 private:
  void Rehash(std::size_t capacity);

  std::vector<std::array<double, 3>> points_;
  std::vector<int> slots_;
};

// Merges points with identical coordinates, numbering the distinct ones in the order of their
// first appearance (PointMerger), into *unique; returns the new index of every input point.
std::vector<int> MergeIdenticalPoints(const std::vector<std::array<double, 3>>& points,
                                      std::vector<std::array<double, 3>>* unique);

}  // namespace internal

}  // namespace trigrasp
