// Repairing clean-candidate triangles: degenerate faces, seams merged within the tolerance,
// non-manifold edges split, orientation made consistent and outward, holes filled for the centre
// of mass (RepairTriangles in repair_soup.h; the polygon part is repair_soup.cpp).
#include "trigrasp/mesh/repair_soup.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/internal/edge_table.h"
#include "trigrasp/mesh/internal/mesh_checks.h"
#include "trigrasp/mesh/internal/repair_steps.h"

namespace trigrasp {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;

// Every flip reverses the corner list, (a, b, c) to (c, b, a), as CGAL's orient_polygon_soup
// does: a file whose faces were all written reversed so becomes the original exactly, and plans
// the same.
void FlipFace(Eigen::MatrixX3i& F, int f) { std::swap(F(f, 0), F(f, 2)); }

// Orientation of face f as stored in the Surface_mesh, written back into F (FlipFace when it was
// flipped). Returns true when the face was flipped.
bool SyncFaceOrientation(const SurfaceMesh& sm, int f, Eigen::MatrixX3i& F) {
  const FaceIndex fi(static_cast<SurfaceMesh::size_type>(f));
  for (auto h : CGAL::halfedges_around_face(sm.halfedge(fi), sm)) {
    if (static_cast<int>(sm.source(h)) != F(f, 0)) continue;
    if (static_cast<int>(sm.target(h)) == F(f, 1)) return false;
    FlipFace(F, f);
    return true;
  }
  return false;
}

// A component of an open mesh has no inside, so a rule says which side is out: the side from
// which the component, closed by the cone from its area centroid p to its boundary, encloses a
// positive volume (the sum of the signed tetrahedra (a - p, b - p, c - p) over its faces; a head
// scan open at the neck, a bowl, a tube). When that volume is below kFlatVolume times the cube
// of the component's bounding-box diagonal (a sheet, which encloses nothing), the side is the one
// its summed area vector points along on its largest axis; when that vector is zero as well, the
// file's winding stays. Both undecided cases are counted in *ambiguous.
//
// Each face's terms are computed from its corners in increasing index order, with the sign of
// the permutation, so that reversing a face negates them exactly: the decision for a component
// written reversed is exactly the opposite one, and the result the same mesh.
constexpr double kFlatVolume = 1e-6;

bool OrientOpenComponents(const Eigen::MatrixX3d& V_in, Eigen::MatrixX3i& F,
                          const internal::EdgeTable& edges, int* ambiguous) {
  // Scaled (a copy) only when products of three coordinates could leave double's range.
  const int K = internal::CoordinateExponent(V_in, F);
  Eigen::MatrixX3d scaled;
  if (K < -100 || K > 100) scaled = internal::ScaledByPowerOfTwo(V_in, K);
  const Eigen::MatrixX3d& V = scaled.size() > 0 ? scaled : V_in;
  int count = 0;
  const std::vector<int> label = internal::ComponentLabels(edges, &count);
  const int nf = static_cast<int>(F.rows());
  // The corners of face f in increasing index order, and whether that order reverses the face.
  const auto sorted = [&](int f, std::array<int, 3>* c) {
    *c = {F(f, 0), F(f, 1), F(f, 2)};
    bool odd = false;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2 - i; ++j)
        if ((*c)[j] > (*c)[j + 1]) {
          std::swap((*c)[j], (*c)[j + 1]);
          odd = !odd;
        }
    return odd ? -1.0 : 1.0;
  };
  std::vector<double> area(count, 0.0);
  std::vector<Eigen::Vector3d> moment(count, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> lo(count, Eigen::Vector3d::Constant(HUGE_VAL));
  std::vector<Eigen::Vector3d> hi(count, Eigen::Vector3d::Constant(-HUGE_VAL));
  std::array<int, 3> c;
  for (int f = 0; f < nf; ++f) {
    sorted(f, &c);
    const Eigen::Vector3d a = V.row(c[0]), b = V.row(c[1]), d = V.row(c[2]);
    const double w = (b - a).cross(d - a).norm();
    const int k = label[f];
    area[k] += w;
    moment[k] += w * (a + b + d);
    lo[k] = lo[k].cwiseMin(a).cwiseMin(b).cwiseMin(d);
    hi[k] = hi[k].cwiseMax(a).cwiseMax(b).cwiseMax(d);
  }
  std::vector<double> volume(count, 0.0);
  std::vector<Eigen::Vector3d> normal(count, Eigen::Vector3d::Zero());
  for (int f = 0; f < nf; ++f) {
    const double sign = sorted(f, &c);
    const int k = label[f];
    const Eigen::Vector3d p = moment[k] / (3.0 * area[k]);
    const Eigen::Vector3d a = V.row(c[0]).transpose() - p, b = V.row(c[1]).transpose() - p,
                          d = V.row(c[2]).transpose() - p;
    volume[k] += sign * a.dot(b.cross(d));
    normal[k] += sign * (b - a).cross(d - a);
  }
  std::vector<char> flip(count, 0);
  bool flipped_any = false;
  for (int k = 0; k < count; ++k) {
    const double diag = (hi[k] - lo[k]).norm();
    if (std::abs(volume[k]) > 6.0 * kFlatVolume * diag * diag * diag) {
      flip[k] = volume[k] < 0.0;
      continue;
    }
    ++*ambiguous;
    Eigen::Index axis = 0;
    normal[k].cwiseAbs().maxCoeff(&axis);
    flip[k] = normal[k](axis) < 0.0;
  }
  for (int f = 0; f < nf; ++f) {
    if (!flip[label[f]]) continue;
    FlipFace(F, f);
    flipped_any = true;
  }
  return flipped_any;
}

Eigen::Vector3d FaceCross(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

// Several closed shells: CGAL orients nested shells so that they bound a volume, then the sign
// of the total volume decides.
bool OrientShells(const Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) {
  const int nf = static_cast<int>(F.rows());
  SurfaceMesh sm;
  for (int v = 0; v < V.rows(); ++v) sm.add_vertex(Point3(V(v, 0), V(v, 1), V(v, 2)));
  for (int f = 0; f < nf; ++f) {
    const FaceIndex fi =
        sm.add_face(VertexIndex(F(f, 0)), VertexIndex(F(f, 1)), VertexIndex(F(f, 2)));
    if (fi == SurfaceMesh::null_face() || static_cast<int>(fi) != f)
      throw InputError("face " + std::to_string(f) + " cannot be added to a manifold mesh");
  }
  bool flipped_any = false;
  try {
    CGAL::Polygon_mesh_processing::orient_to_bound_a_volume(sm);
    for (int f = 0; f < nf; ++f) flipped_any |= SyncFaceOrientation(sm, f, F);
  } catch (const std::exception&) {
    // CGAL could not decide the nesting (e.g. intersecting shells): the sign of the total volume
    // decides below.
  }
  if (internal::SignedVolume(V, F) < 0.0) {
    CGAL::Polygon_mesh_processing::reverse_face_orientations(sm);
    for (int f = 0; f < nf; ++f) SyncFaceOrientation(sm, f, F);
    flipped_any = true;
  }
  return flipped_any;
}

// Keeps the faces `keep` (in order), with their patch ids and source polygons.
void KeepFaces(CleanTriangles& in, const std::vector<int>& keep) {
  Eigen::MatrixX3i kept(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t i = 0; i < keep.size(); ++i) kept.row(i) = in.F.row(keep[i]);
  in.F = std::move(kept);
  for (std::vector<int>* ids : {&in.patch_ids, &in.source_polygon}) {
    if (ids->empty()) continue;
    std::vector<int> kept_ids(keep.size());
    for (std::size_t i = 0; i < keep.size(); ++i) kept_ids[i] = (*ids)[keep[i]];
    *ids = std::move(kept_ids);
  }
}

// Drops the vertices no face uses, keeping the order of the others.
void DropUnusedVertices(CleanTriangles& in) {
  std::vector<int> new_index(static_cast<std::size_t>(in.V.rows()), -1);
  for (Eigen::Index f = 0; f < in.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) new_index[in.F(f, k)] = 0;
  int used = 0;
  for (int& index : new_index)
    if (index == 0) index = used++;
  if (used == in.V.rows()) return;
  Eigen::MatrixX3d V(used, 3);
  for (Eigen::Index v = 0; v < in.V.rows(); ++v)
    if (new_index[v] >= 0) V.row(new_index[v]) = in.V.row(v);
  for (Eigen::Index f = 0; f < in.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) in.F(f, k) = new_index[in.F(f, k)];
  in.V = std::move(V);
}

// The largest absolute coordinate of the vertices the faces use.
double LargestCoordinate(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  double largest = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) largest = std::max(largest, V.row(F(f, k)).cwiseAbs().maxCoeff());
  return largest;
}

// Step 2 of RepairTriangles: the vertices on boundary edges (one face; an edge of more faces is
// not a boundary) merged within `relative` times the largest absolute coordinate. Each, in
// increasing index order, takes every later one within the distance that no earlier one took,
// so a cluster is at most that distance across and the result does not depend on the order of
// the search. Returns whether a vertex was merged.
bool MergeBoundaryVertices(CleanTriangles& in, const internal::EdgeTable& edges, double relative) {
  const Eigen::MatrixX3d& V = in.V;
  Eigen::MatrixX3i& F = in.F;
  MeshDiagnostics& diagnostics = in.diagnostics;
  const int nv = static_cast<int>(V.rows()), nf = static_cast<int>(F.rows());
  const double distance = relative * LargestCoordinate(V, F);
  if (!(distance > 0.0) || !std::isfinite(distance)) return false;
  diagnostics.merge_distance = distance;
  const auto non_manifold = [&](int a, int b) {
    return std::binary_search(edges.non_manifold_edges.begin(), edges.non_manifold_edges.end(),
                              std::make_pair(std::min(a, b), std::max(a, b)));
  };
  std::vector<char> on_boundary(static_cast<std::size_t>(nv), 0);
  for (int f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e) {
      if (edges.neighbours(f, e) != kNoFace) continue;
      const int a = F(f, e), b = F(f, (e + 1) % 3);
      if (non_manifold(a, b)) continue;
      on_boundary[a] = on_boundary[b] = 1;
    }
  // The boundary vertices sorted by their cell of a grid of that spacing (then by index): the
  // vertices within the distance of one are in its cell and the 26 around it.
  using Cell = std::array<std::int64_t, 3>;
  constexpr double kCellLimit = 4.0e18;  // within int64; only absurd tolerances reach it
  const auto cell_of = [&](int v) {
    Cell c;
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<std::int64_t>(
          std::clamp(std::floor(V(v, k) / distance), -kCellLimit, kCellLimit));
    return c;
  };
  std::vector<std::pair<Cell, int>> grid;
  for (int v = 0; v < nv; ++v)
    if (on_boundary[v]) grid.emplace_back(cell_of(v), v);
  std::sort(grid.begin(), grid.end());
  std::vector<int> representative(static_cast<std::size_t>(nv));
  std::iota(representative.begin(), representative.end(), 0);
  int merged = 0;
  for (int v = 0; v < nv; ++v) {
    if (!on_boundary[v] || representative[v] != v) continue;
    const Cell c = cell_of(v);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const Cell n{c[0] + dx, c[1] + dy, c[2] + dz};
          auto it = std::lower_bound(grid.begin(), grid.end(), std::make_pair(n, v + 1));
          for (; it != grid.end() && it->first == n; ++it) {
            const int u = it->second;
            if (representative[u] != u || (V.row(u) - V.row(v)).norm() > distance) continue;
            representative[u] = v;
            ++merged;
          }
        }
  }
  if (merged == 0) return false;
  Eigen::MatrixX3i merged_faces = F;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) merged_faces(f, k) = representative[F(f, k)];
  // The faces this makes degenerate, then the repeated ones (the first kept).
  std::vector<int> keep;
  keep.reserve(nf);
  for (int f = 0; f < nf; ++f)
    if (!internal::IsDegenerateFace(V, merged_faces, f)) keep.push_back(f);
  std::vector<std::array<int, 3>> triangles(keep.size());
  for (std::size_t i = 0; i < keep.size(); ++i)
    triangles[i] = {merged_faces(keep[i], 0), merged_faces(keep[i], 1), merged_faces(keep[i], 2)};
  const std::vector<char> repeated =
      internal::RepeatedTriangles(triangles, static_cast<std::size_t>(nv));
  std::vector<int> kept;
  kept.reserve(keep.size());
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (!repeated[i]) kept.push_back(keep[i]);
  // A mesh smaller than the tolerance would vanish: it is left as it is.
  if (kept.empty()) return false;
  diagnostics.vertices_merged_within_tolerance += merged;
  diagnostics.degenerate_faces_dropped += nf - static_cast<int>(keep.size());
  diagnostics.duplicate_faces_dropped += static_cast<int>(keep.size() - kept.size());
  F = std::move(merged_faces);
  KeepFaces(in, kept);
  DropUnusedVertices(in);
  return true;
}

// Records the vertices CGAL's orient_polygon_soup splits (it copies the visitor: the list is
// held by pointer).
struct SplitVertices : CGAL::Polygon_mesh_processing::Default_orientation_visitor {
  std::vector<std::size_t>* split = nullptr;
  void non_manifold_vertex(std::size_t v, std::size_t) { split->push_back(v); }
};

// Step 5 of RepairTriangles: CGAL's triangulate_hole on every boundary loop at most
// `max_perimeter` long, into in.hole_faces (in the orientation of the faces).
void FillHoles(CleanTriangles& in, double max_perimeter) {
  const Eigen::MatrixX3d& V = in.V;
  const Eigen::MatrixX3i& F = in.F;
  SurfaceMesh sm;
  for (Eigen::Index v = 0; v < V.rows(); ++v) sm.add_vertex(Point3(V(v, 0), V(v, 1), V(v, 2)));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (sm.add_face(VertexIndex(F(f, 0)), VertexIndex(F(f, 1)), VertexIndex(F(f, 2))) ==
        SurfaceMesh::null_face())
      return;  // not a manifold surface CGAL can hold: nothing is filled
  const int first_new_face = static_cast<int>(sm.number_of_faces());
  std::vector<SurfaceMesh::Halfedge_index> small;
  std::vector<char> seen(sm.number_of_halfedges(), 0);
  for (const SurfaceMesh::Halfedge_index h : sm.halfedges()) {
    if (!sm.is_border(h) || seen[h]) continue;
    double perimeter = 0.0;
    for (const SurfaceMesh::Halfedge_index g : CGAL::halfedges_around_face(h, sm)) {
      seen[g] = 1;
      perimeter +=
          std::sqrt(CGAL::squared_distance(sm.point(sm.source(g)), sm.point(sm.target(g))));
    }
    if (perimeter <= max_perimeter) small.push_back(h);
  }
  int filled = 0;
  for (const SurfaceMesh::Halfedge_index h : small) {
    std::vector<FaceIndex> patch;
    std::size_t corners = 0;
    for (auto g : CGAL::halfedges_around_face(h, sm)) {
      static_cast<void>(g);
      ++corners;
    }
    // The search of the best triangulation is cubic in the corners when Delaunay's fails: long
    // loops are tried with Delaunay's only.
    constexpr std::size_t kCubicSearchCorners = 200;
    CGAL::Polygon_mesh_processing::triangulate_hole(
        sm, h, std::back_inserter(patch),
        CGAL::parameters::do_not_use_cubic_algorithm(corners > kCubicSearchCorners));
    filled += !patch.empty();
  }
  in.diagnostics.holes_filled = filled;
  const int faces = static_cast<int>(sm.number_of_faces());
  in.hole_faces.resize(faces - first_new_face, 3);
  for (int f = first_new_face; f < faces; ++f) {
    int k = 0;
    for (const VertexIndex v : CGAL::vertices_around_face(sm.halfedge(FaceIndex(f)), sm)) {
      TRIGRASP_CHECK(k < 3, "triangulate_hole adds triangles");
      in.hole_faces(f - first_new_face, k++) = static_cast<int>(v);
    }
  }
}

}  // namespace

namespace internal {

CleanTriangles RepairTrianglesOf(CleanTriangles in, const LoadOptions& options) {
  {
    std::string why;
    if (!options.IsValid(&why)) throw InputError(why);
  }
  Eigen::MatrixX3d& V = in.V;
  Eigen::MatrixX3i& F = in.F;
  MeshDiagnostics& diagnostics = in.diagnostics;
  if (diagnostics.input_vertices == 0 && diagnostics.input_polygons == 0) {
    diagnostics.input_vertices = static_cast<int>(V.rows());
    diagnostics.input_polygons = static_cast<int>(F.rows());
  }
  internal::ValidateTriangleArrays(V, F, in.patch_ids);

  // 1. Drop degenerate faces, keeping patch ids and sources aligned with the faces that remain.
  {
    std::vector<int> keep;
    keep.reserve(F.rows());
    for (int f = 0; f < F.rows(); ++f)
      if (!internal::IsDegenerateFace(V, F, f)) keep.push_back(f);
    const int dropped = static_cast<int>(F.rows()) - static_cast<int>(keep.size());
    if (keep.empty())
      throw InputError("no faces (all " + std::to_string(F.rows()) + " are degenerate)");
    if (dropped > 0) {
      KeepFaces(in, keep);
      diagnostics.degenerate_faces_dropped += dropped;
    }
  }
  internal::EdgeTable edges = internal::BuildEdgeTable(F, static_cast<int>(V.rows()));

  // 2. Seams: boundary vertices within the tolerance merged.
  if (!options.strict && options.merge_tolerance > 0.0 && edges.boundary > 0 &&
      MergeBoundaryVertices(in, edges, options.merge_tolerance))
    edges = internal::BuildEdgeTable(F, static_cast<int>(V.rows()));
  const int nv = static_cast<int>(V.rows());
  const int nf = static_cast<int>(F.rows());

  // 3. Non-manifold edges and vertices split, the orientation made consistent: CGAL orients the
  // soup, keeping the polygon order (reversing some) and appending copies of the vertices it
  // splits, which at a non-manifold edge gives each sheet its own copy of the edge.
  if (edges.non_manifold > 0) {
    if (options.strict) internal::RefuseNonManifoldEdges(edges);
    diagnostics.non_manifold_edges_split = edges.non_manifold;
  } else {
    diagnostics.non_manifold_vertices = internal::CountNonManifoldVertices(F, edges, nv);
  }
  if (!edges.consistent || diagnostics.non_manifold_vertices > 0 || edges.non_manifold > 0) {
    std::vector<Point3> points(nv);
    for (int v = 0; v < nv; ++v) points[v] = Point3(V(v, 0), V(v, 1), V(v, 2));
    std::vector<std::vector<std::size_t>> polygons(nf);
    for (int f = 0; f < nf; ++f)
      polygons[f] = {static_cast<std::size_t>(F(f, 0)), static_cast<std::size_t>(F(f, 1)),
                     static_cast<std::size_t>(F(f, 2))};
    std::vector<std::size_t> split;
    SplitVertices visitor;
    visitor.split = &split;
    CGAL::Polygon_mesh_processing::orient_polygon_soup(points, polygons,
                                                       CGAL::parameters::visitor(visitor));
    TRIGRASP_CHECK(static_cast<int>(polygons.size()) == nf,
                   "orient_polygon_soup keeps the number of faces");
    if (edges.non_manifold > 0) {
      // The ends of a non-manifold edge are split with it; the others are non-manifold vertices.
      std::vector<char> on_edge(static_cast<std::size_t>(nv), 0);
      for (const auto& [a, b] : edges.non_manifold_edges) on_edge[a] = on_edge[b] = 1;
      std::sort(split.begin(), split.end());
      split.erase(std::unique(split.begin(), split.end()), split.end());
      diagnostics.non_manifold_vertices = static_cast<int>(
          std::count_if(split.begin(), split.end(), [&](std::size_t v) { return !on_edge[v]; }));
    }
    Eigen::MatrixX3d V2(points.size(), 3);
    for (size_t v = 0; v < points.size(); ++v)
      V2.row(v) << points[v].x(), points[v].y(), points[v].z();
    Eigen::MatrixX3i F2(nf, 3);
    for (int f = 0; f < nf; ++f) {
      TRIGRASP_CHECK(polygons[f].size() == 3, "orient_polygon_soup keeps triangles");
      for (int k = 0; k < 3; ++k) F2(f, k) = static_cast<int>(polygons[f][k]);
      if (FaceCross(V2, F2, f).dot(FaceCross(V, F, f)) < 0.0) diagnostics.reoriented = true;
    }
    // Edges of two faces that no longer join them: cut open because the surface around them is
    // one-sided (CGAL cannot orient a Moebius band or a projective plane otherwise).
    for (int f = 0; f < nf; ++f)
      for (int e = 0; e < 3; ++e) {
        const int g = edges.neighbours(f, e);
        if (g == kNoFace || g < f) continue;
        int shared = 0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) shared += F2(f, i) == F2(g, j);
        diagnostics.one_sided_edges_cut += shared < 2;
      }
    V = std::move(V2);
    F = std::move(F2);
    edges = internal::BuildEdgeTable(F, static_cast<int>(V.rows()));
    if (edges.non_manifold > 0)
      throw InputError(std::to_string(edges.non_manifold) +
                       " non-manifold edge(s) could not be split, e.g. the edge between "
                       "vertices " +
                       std::to_string(edges.example.first) + " and " +
                       std::to_string(edges.example.second));
    if (!edges.consistent)
      throw InputError("the surface is one-sided (as a Klein bottle is) and cannot be oriented");
  }

  // 4. A closed mesh faces outward: one shell by the sign of its volume, several by CGAL. An
  // open one faces outward by OrientOpenComponents' rule, each component on its own.
  if (edges.boundary == 0) {
    if (internal::CountComponents(edges) > 1) {
      diagnostics.reoriented |= OrientShells(V, F);
    } else if (internal::SignedVolume(V, F) < 0.0) {
      for (int f = 0; f < nf; ++f) FlipFace(F, f);
      diagnostics.reoriented = true;
    }
  } else {
    diagnostics.reoriented |= OrientOpenComponents(V, F, edges, &diagnostics.orientation_ambiguous);
    // 5. Holes closed for the centre of mass, when asked.
    if (options.fill_holes) {
      Eigen::Vector3d lo = V.row(F(0, 0)), hi = lo;
      for (int f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
          lo = lo.cwiseMin(V.row(F(f, k)).transpose());
          hi = hi.cwiseMax(V.row(F(f, k)).transpose());
        }
      FillHoles(in, options.max_hole_perimeter * (hi - lo).norm());
    }
  }
  return in;
}

}  // namespace internal

CleanTriangles RepairTriangles(Eigen::MatrixX3d V, Eigen::MatrixX3i F, std::vector<int> patch_ids,
                               MeshDiagnostics diagnostics, const LoadOptions& options) {
  return internal::RepairTrianglesOf(
      CleanTriangles{std::move(V), std::move(F), std::move(patch_ids), {}, {}, diagnostics},
      options);
}

}  // namespace trigrasp
