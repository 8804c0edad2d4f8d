// Repairing a polygon soup into clean triangles.
#include "trigrasp/mesh/repair_soup.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/internal/edge_table.h"
#include "trigrasp/mesh/internal/mesh_checks.h"

namespace trigrasp {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;
using Polygon = std::vector<std::size_t>;

// Polygons with more sides than this are fanned instead of ear-clipped (ear clipping is cubic in
// the worst case, and such polygons come from garbage rather than from real meshes).
constexpr std::size_t kMaxEarClipSides = 256;

std::uint64_t Mix(std::uint64_t x) {  // splitmix64's finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint64_t Bits(double x) {
  x += 0.0;  // -0 hashes as 0, which it equals
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

std::string NonFinite(int vertex, double x) {
  return "vertex " + std::to_string(vertex) + " has a non-finite coordinate (" + std::to_string(x) +
         ")";
}

// The reader's guarantees, for a soup from anywhere.
void ValidateSoup(const PolygonSoup& soup) {
  const long long nv = static_cast<long long>(soup.points.size());
  for (long long v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(soup.points[v][k]))
        throw InputError(NonFinite(static_cast<int>(v), soup.points[v][k]));
  if (soup.starts.empty() || soup.starts.front() != 0 ||
      soup.starts.back() != static_cast<int>(soup.indices.size()))
    throw InputError("the polygon starts do not cover the indices");
  for (int p = 0; p < soup.num_polygons(); ++p) {
    if (soup.polygon_size(p) < 3)
      throw InputError("face " + std::to_string(p) + " has " +
                       std::to_string(std::max(0, soup.polygon_size(p))) +
                       " vertices (at least 3 needed)");
    for (int i = 0; i < soup.polygon_size(p); ++i) {
      const int index = soup.polygon(p)[i];
      if (index < 0 || index >= nv)
        throw InputError("face " + std::to_string(p) + " has vertex index " +
                         std::to_string(index) + " out of range (" + std::to_string(nv) +
                         " vertices)");
    }
  }
  if (soup.num_polygons() == 0) throw InputError("no faces");
}

// Triangulates one planar (or nearly planar) simple polygon by ear clipping in the plane of its
// Newell normal; returns triangles of input indices in the polygon's orientation. Falls back to
// a fan when no ear is found (a self-intersecting polygon) or the polygon is huge.
std::vector<std::array<std::size_t, 3>> Triangulate(
    const Polygon& polygon, const std::vector<std::array<double, 3>>& points) {
  const size_t n = polygon.size();
  std::vector<std::array<std::size_t, 3>> out;
  auto fan = [&](const std::vector<std::size_t>& ring) {
    for (size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({ring[0], ring[i], ring[i + 1]});
  };
  if (n == 3) return {{polygon[0], polygon[1], polygon[2]}};
  double nx = 0, ny = 0, nz = 0;
  for (size_t i = 0; i < n; ++i) {
    const std::array<double, 3>& a = points[polygon[i]];
    const std::array<double, 3>& b = points[polygon[(i + 1) % n]];
    nx += (a[1] - b[1]) * (a[2] + b[2]);
    ny += (a[2] - b[2]) * (a[0] + b[0]);
    nz += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double ax = std::abs(nx), ay = std::abs(ny), az = std::abs(nz);
  if (n > kMaxEarClipSides || ax + ay + az == 0.0) {
    fan(polygon);
    return out;
  }
  // Project by dropping the dominant normal axis; the sign keeps the projection counter-clockwise.
  const int drop = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
  const double sign = (drop == 0 ? nx : drop == 1 ? ny : nz) > 0 ? 1.0 : -1.0;
  std::vector<std::array<double, 2>> p2(n);
  for (size_t i = 0; i < n; ++i) {
    const std::array<double, 3>& p = points[polygon[i]];
    if (drop == 0) p2[i] = {p[1], p[2]};
    if (drop == 1) p2[i] = {p[2], p[0]};
    if (drop == 2) p2[i] = {p[0], p[1]};
  }
  auto cross = [&](size_t a, size_t b, size_t c) {
    return sign * ((p2[b][0] - p2[a][0]) * (p2[c][1] - p2[a][1]) -
                   (p2[b][1] - p2[a][1]) * (p2[c][0] - p2[a][0]));
  };
  std::vector<size_t> ring(n);
  for (size_t i = 0; i < n; ++i) ring[i] = i;
  while (ring.size() > 3) {
    bool clipped = false;
    for (size_t i = 0; i < ring.size() && !clipped; ++i) {
      const size_t a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i],
                   c = ring[(i + 1) % ring.size()];
      if (cross(a, b, c) <= 0.0) continue;
      bool empty = true;
      for (size_t q : ring) {
        if (q == a || q == b || q == c) continue;
        if (cross(a, b, q) >= 0.0 && cross(b, c, q) >= 0.0 && cross(c, a, q) >= 0.0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({polygon[a], polygon[b], polygon[c]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) {
      std::vector<std::size_t> rest;
      for (size_t q : ring) rest.push_back(polygon[q]);
      fan(rest);
      return out;
    }
  }
  out.push_back({polygon[ring[0]], polygon[ring[1]], polygon[ring[2]]});
  return out;
}

// Which triangles repeat an earlier one's three vertices (in any order): the triangles are
// bucketed by their smallest vertex (a counting sort), and compared within a bucket.
std::vector<char> RepeatedTriangles(const std::vector<std::array<int, 3>>& triangles,
                                    std::size_t num_points) {
  std::vector<int> start(num_points + 1, 0);
  std::vector<std::array<int, 3>> keys(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    keys[t] = triangles[t];
    std::sort(keys[t].begin(), keys[t].end());
    ++start[keys[t][0] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> order(triangles.size());
  {
    std::vector<int> next(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < triangles.size(); ++t)
      order[next[keys[t][0]]++] = static_cast<int>(t);
  }
  std::vector<char> repeated(triangles.size(), 0);
  for (std::size_t v = 0; v < num_points; ++v) {
    const auto begin = order.begin() + start[v], end = order.begin() + start[v + 1];
    if (end - begin > 16) {
      // A large fan: sorted by key, then by index, the first of equal keys is the one kept.
      std::sort(begin, end,
                [&](int a, int b) { return keys[a] < keys[b] || (keys[a] == keys[b] && a < b); });
      for (auto i = begin + 1; i < end; ++i)
        if (keys[*i] == keys[*(i - 1)]) repeated[*i] = 1;
      continue;
    }
    // Within a bucket the triangles come in increasing order, so the first of equal keys is kept.
    for (auto i = begin; i < end; ++i)
      for (auto j = begin; j < i && !repeated[*i]; ++j)
        if (!repeated[*j] && keys[*j] == keys[*i]) repeated[*i] = 1;
  }
  return repeated;
}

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

CleanTriangles RepairTrianglesOf(CleanTriangles in) {
  Eigen::MatrixX3d& V = in.V;
  Eigen::MatrixX3i& F = in.F;
  MeshDiagnostics& diagnostics = in.diagnostics;
  const int nv = static_cast<int>(V.rows());
  if (diagnostics.input_vertices == 0 && diagnostics.input_polygons == 0) {
    diagnostics.input_vertices = nv;
    diagnostics.input_polygons = static_cast<int>(F.rows());
  }
  internal::ValidateTriangleArrays(V, F, in.patch_ids);

  // Drop degenerate faces, keeping patch ids and sources aligned with the faces that remain.
  {
    std::vector<int> keep;
    keep.reserve(F.rows());
    for (int f = 0; f < F.rows(); ++f)
      if (!internal::IsDegenerateFace(V, F, f)) keep.push_back(f);
    const int dropped = static_cast<int>(F.rows()) - static_cast<int>(keep.size());
    if (keep.empty())
      throw InputError("no faces (all " + std::to_string(F.rows()) + " are degenerate)");
    if (dropped > 0) {
      Eigen::MatrixX3i kept(keep.size(), 3);
      for (size_t i = 0; i < keep.size(); ++i) kept.row(i) = F.row(keep[i]);
      F = std::move(kept);
      for (std::vector<int>* ids : {&in.patch_ids, &in.source_polygon}) {
        if (ids->empty()) continue;
        std::vector<int> kept_ids(keep.size());
        for (size_t i = 0; i < keep.size(); ++i) kept_ids[i] = (*ids)[keep[i]];
        *ids = std::move(kept_ids);
      }
      diagnostics.degenerate_faces_dropped += dropped;
    }
  }
  const int nf = static_cast<int>(F.rows());

  internal::EdgeTable edges = internal::BuildEdgeTable(F, nv);
  internal::RefuseNonManifoldEdges(edges);
  diagnostics.non_manifold_vertices = internal::CountNonManifoldVertices(F, edges, nv);

  // Inconsistent orientation or non-manifold vertices: let CGAL orient the soup. It keeps the
  // polygon order (reversing some) and appends copies of vertices it has to split.
  if (!edges.consistent || diagnostics.non_manifold_vertices > 0) {
    std::vector<Point3> points(nv);
    for (int v = 0; v < nv; ++v) points[v] = Point3(V(v, 0), V(v, 1), V(v, 2));
    std::vector<std::vector<std::size_t>> polygons(nf);
    for (int f = 0; f < nf; ++f)
      polygons[f] = {static_cast<std::size_t>(F(f, 0)), static_cast<std::size_t>(F(f, 1)),
                     static_cast<std::size_t>(F(f, 2))};
    CGAL::Polygon_mesh_processing::orient_polygon_soup(points, polygons);
    TRIGRASP_CHECK(static_cast<int>(polygons.size()) == nf,
                   "orient_polygon_soup keeps the number of faces");
    Eigen::MatrixX3d V2(points.size(), 3);
    for (size_t v = 0; v < points.size(); ++v)
      V2.row(v) << points[v].x(), points[v].y(), points[v].z();
    Eigen::MatrixX3i F2(nf, 3);
    for (int f = 0; f < nf; ++f) {
      TRIGRASP_CHECK(polygons[f].size() == 3, "orient_polygon_soup keeps triangles");
      for (int k = 0; k < 3; ++k) F2(f, k) = static_cast<int>(polygons[f][k]);
      if (FaceCross(V2, F2, f).dot(FaceCross(V, F, f)) < 0.0) diagnostics.reoriented = true;
    }
    V = std::move(V2);
    F = std::move(F2);
    edges = internal::BuildEdgeTable(F, static_cast<int>(V.rows()));
  }

  // A closed mesh faces outward: one shell by the sign of its volume, several by CGAL. An open
  // one faces outward by OrientOpenComponents' rule, each component on its own.
  if (edges.boundary == 0) {
    if (internal::CountComponents(edges) > 1) {
      diagnostics.reoriented |= OrientShells(V, F);
    } else if (internal::SignedVolume(V, F) < 0.0) {
      for (int f = 0; f < nf; ++f) FlipFace(F, f);
      diagnostics.reoriented = true;
    }
  } else {
    diagnostics.reoriented |= OrientOpenComponents(V, F, edges, &diagnostics.orientation_ambiguous);
  }
  return in;
}

}  // namespace

namespace internal {

PointMerger::PointMerger(std::size_t expected) {
  std::size_t capacity = 16;
  while (capacity < 2 * expected) capacity <<= 1;
  points_.reserve(expected);
  slots_.assign(capacity, -1);
}

int PointMerger::Add(const std::array<double, 3>& p) {
  if (2 * (points_.size() + 1) > slots_.size()) Rehash(2 * slots_.size());
  const std::size_t mask = slots_.size() - 1;
  const std::uint64_t hash = Bits(p[0]) ^ Mix(Bits(p[1]) ^ Mix(Bits(p[2])));
  for (std::size_t h = Mix(hash) & mask;; h = (h + 1) & mask) {
    if (slots_[h] < 0) {
      slots_[h] = static_cast<int>(points_.size());
      points_.push_back(p);
      return slots_[h];
    }
    const auto& q = points_[slots_[h]];
    if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) return slots_[h];
  }
}

void PointMerger::Rehash(std::size_t capacity) {
  slots_.assign(capacity, -1);
  const std::size_t mask = capacity - 1;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const auto& p = points_[i];
    const std::uint64_t hash = Bits(p[0]) ^ Mix(Bits(p[1]) ^ Mix(Bits(p[2])));
    std::size_t h = Mix(hash) & mask;
    while (slots_[h] >= 0) h = (h + 1) & mask;
    slots_[h] = static_cast<int>(i);
  }
}

std::vector<std::array<double, 3>> PointMerger::TakePoints() {
  std::vector<std::array<double, 3>> out = std::move(points_);
  points_.clear();
  slots_.assign(16, -1);
  return out;
}

std::vector<int> MergeIdenticalPoints(const std::vector<std::array<double, 3>>& points,
                                      std::vector<std::array<double, 3>>* unique) {
  PointMerger merger(points.size());
  std::vector<int> remap(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) remap[i] = merger.Add(points[i]);
  *unique = merger.TakePoints();
  return remap;
}

}  // namespace internal

CleanTriangles RepairTriangles(Eigen::MatrixX3d V, Eigen::MatrixX3i F, std::vector<int> patch_ids,
                               MeshDiagnostics diagnostics) {
  return RepairTrianglesOf(
      CleanTriangles{std::move(V), std::move(F), std::move(patch_ids), {}, diagnostics});
}

CleanTriangles RepairPolygonSoup(const PolygonSoup& soup, const std::vector<int>& patch_ids) {
  ValidateSoup(soup);
  const int num_polygons = soup.num_polygons();
  if (!patch_ids.empty() && patch_ids.size() != static_cast<std::size_t>(num_polygons))
    throw InputError(std::to_string(patch_ids.size()) + " patch ids for " +
                     std::to_string(num_polygons) + " polygons");
  MeshDiagnostics diagnostics;
  diagnostics.input_vertices = static_cast<int>(soup.points.size());
  diagnostics.input_polygons = num_polygons;

  // 1. Merge points with identical coordinates (a mesh saved per patch repeats its seams).
  std::vector<std::array<double, 3>> unique_points;
  const std::vector<int> remap = internal::MergeIdenticalPoints(soup.points, &unique_points);
  diagnostics.duplicate_vertices_merged =
      static_cast<int>(soup.points.size() - unique_points.size());
  // 2. Remove repeated corners; a polygon left with fewer than 3 corners is degenerate.
  // 3. Triangulate.
  std::vector<std::array<int, 3>> triangles;
  triangles.reserve(soup.indices.size() / 3);
  std::vector<int> source;
  source.reserve(soup.indices.size() / 3);
  std::vector<std::size_t> corners;
  for (int p = 0; p < num_polygons; ++p) {
    corners.clear();
    for (int i = 0; i < soup.polygon_size(p); ++i) {
      const std::size_t v = static_cast<std::size_t>(remap[soup.polygon(p)[i]]);
      if (corners.empty() || corners.back() != v) corners.push_back(v);
    }
    while (corners.size() > 1 && corners.front() == corners.back()) corners.pop_back();
    std::size_t distinct = corners.size();
    if (corners.size() == 3) {
      distinct = (corners[0] == corners[1] || corners[1] == corners[2] || corners[0] == corners[2])
                     ? 2
                     : 3;
    } else if (corners.size() > 3) {
      std::vector<std::size_t> sorted = corners;
      std::sort(sorted.begin(), sorted.end());
      distinct =
          static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    }
    if (distinct < 3) {
      ++diagnostics.degenerate_faces_dropped;
      continue;
    }
    if (corners.size() == 3) {
      triangles.push_back({static_cast<int>(corners[0]), static_cast<int>(corners[1]),
                           static_cast<int>(corners[2])});
      source.push_back(p);
      continue;
    }
    ++diagnostics.polygons_triangulated;
    for (const auto& t : Triangulate(corners, unique_points)) {
      triangles.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
      source.push_back(p);
    }
  }
  // 4. Drop repeated triangles (the same three vertices), keeping the first.
  {
    const std::vector<char> repeated = RepeatedTriangles(triangles, unique_points.size());
    std::size_t kept = 0;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      if (repeated[t]) {
        ++diagnostics.duplicate_faces_dropped;
        continue;
      }
      triangles[kept] = triangles[t];
      source[kept] = source[t];
      ++kept;
    }
    triangles.resize(kept);
    source.resize(kept);
  }
  if (triangles.empty()) throw InputError("no faces (all polygons are degenerate)");
  // 5. Drop vertices no face uses, keeping the order of the others.
  std::vector<int> new_index(unique_points.size(), -1);
  for (const auto& t : triangles)
    for (const int v : t) new_index[v] = 0;
  int used = 0;
  for (int& index : new_index)
    if (index == 0) index = used++;
  CleanTriangles out;
  out.V.resize(used, 3);
  for (size_t v = 0; v < unique_points.size(); ++v)
    if (new_index[v] >= 0)
      out.V.row(new_index[v]) << unique_points[v][0], unique_points[v][1], unique_points[v][2];
  out.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) out.F(f, k) = new_index[triangles[f][k]];
  if (!patch_ids.empty()) {
    out.patch_ids.resize(source.size());
    for (size_t f = 0; f < source.size(); ++f) out.patch_ids[f] = patch_ids[source[f]];
  }
  out.source_polygon = std::move(source);
  out.diagnostics = diagnostics;
  return RepairTrianglesOf(std::move(out));
}

}  // namespace trigrasp
