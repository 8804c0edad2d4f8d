#include "trigrasp/mesh/triangle_mesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "trigrasp/error.h"

namespace trigrasp {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;

// A face is degenerate when twice its area is below this fraction of its longest edge squared,
// i.e. its height over the longest edge is below 1e-12 of that edge: such a face has no reliable
// normal, and a contact on it has no friction cone.
constexpr double kDegenerateRelativeHeight = 1e-12;

// A closed mesh whose |volume| is below this fraction of its bounding box diagonal cubed encloses
// nothing (e.g. two coincident sheets); its centre of mass falls back to the area centroid.
constexpr double kZeroVolumeRelative = 1e-12;

std::string FormatDouble(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// Union-find over small index sets (the faces around one vertex).
int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Vertices whose incident faces form more than one edge-connected fan. CGAL's
// orient_polygon_soup splits them into one vertex per fan.
int CountNonManifoldVertices(const Eigen::MatrixX3i& F, int num_vertices) {
  std::vector<std::vector<int>> vertex_faces(num_vertices);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) vertex_faces[F(f, k)].push_back(f);
  int count = 0;
  for (int v = 0; v < num_vertices; ++v) {
    const std::vector<int>& faces = vertex_faces[v];
    if (faces.size() < 2) continue;
    std::vector<int> parent(faces.size());
    std::iota(parent.begin(), parent.end(), 0);
    // Two faces at v are in the same fan when they share an edge at v, i.e. another vertex.
    std::map<int, int> first_face_with_other_vertex;
    for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
      for (int k = 0; k < 3; ++k) {
        const int w = F(faces[i], k);
        if (w == v) continue;
        auto [it, inserted] = first_face_with_other_vertex.emplace(w, i);
        if (!inserted) parent[Find(parent, i)] = Find(parent, it->second);
      }
    }
    int fans = 0;
    for (int i = 0; i < static_cast<int>(faces.size()); ++i) fans += Find(parent, i) == i;
    count += fans > 1;
  }
  return count;
}

Eigen::Vector3d FaceCross(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

// Orientation of face f as stored in the Surface_mesh, written back into F with F(f, 0) kept in
// place (a flipped face (a, b, c) becomes (a, c, b)). Returns true when the face was flipped.
bool SyncFaceOrientation(const SurfaceMesh& sm, int f, Eigen::MatrixX3i& F) {
  const FaceIndex fi(static_cast<SurfaceMesh::size_type>(f));
  for (auto h : CGAL::halfedges_around_face(sm.halfedge(fi), sm)) {
    if (static_cast<int>(sm.source(h)) != F(f, 0)) continue;
    if (static_cast<int>(sm.target(h)) == F(f, 1)) return false;
    std::swap(F(f, 1), F(f, 2));
    return true;
  }
  return false;
}

}  // namespace

TriangleMesh::TriangleMesh(Eigen::MatrixX3d V, Eigen::MatrixX3i F, std::vector<int> patch_ids,
                           MeshDiagnostics diagnostics)
    : patch_ids_(std::move(patch_ids)), diagnostics_(diagnostics) {
  const int nv = static_cast<int>(V.rows());
  if (diagnostics_.input_vertices == 0 && diagnostics_.input_polygons == 0) {
    diagnostics_.input_vertices = nv;
    diagnostics_.input_polygons = static_cast<int>(F.rows());
  }
  if (F.rows() == 0) throw InputError("no faces");
  if (!patch_ids_.empty() && patch_ids_.size() != static_cast<size_t>(F.rows()))
    throw InputError(std::to_string(patch_ids_.size()) + " patch ids for " +
                     std::to_string(F.rows()) + " faces");
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(V(v, k)))
        throw InputError("vertex " + std::to_string(v) + " has a non-finite coordinate (" +
                         FormatDouble(V(v, k)) + ")");
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= nv)
        throw InputError("face " + std::to_string(f) + " has vertex index " +
                         std::to_string(F(f, k)) + " out of range (" + std::to_string(nv) +
                         " vertices)");

  // Drop degenerate faces, keeping patch ids aligned with the faces that remain.
  {
    std::vector<int> keep;
    keep.reserve(F.rows());
    for (int f = 0; f < F.rows(); ++f) {
      if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 2) == F(f, 0)) continue;
      double longest2 = 0.0;
      for (int e = 0; e < 3; ++e)
        longest2 = std::max(longest2, (V.row(F(f, (e + 1) % 3)) - V.row(F(f, e))).squaredNorm());
      if (!(FaceCross(V, F, f).norm() > kDegenerateRelativeHeight * longest2)) continue;
      keep.push_back(f);
    }
    const int dropped = static_cast<int>(F.rows()) - static_cast<int>(keep.size());
    if (keep.empty())
      throw InputError("no faces (all " + std::to_string(F.rows()) + " are degenerate)");
    if (dropped > 0) {
      Eigen::MatrixX3i kept(keep.size(), 3);
      std::vector<int> kept_patches;
      for (size_t i = 0; i < keep.size(); ++i) {
        kept.row(i) = F.row(keep[i]);
        if (!patch_ids_.empty()) kept_patches.push_back(patch_ids_[keep[i]]);
      }
      F = std::move(kept);
      if (!patch_ids_.empty()) patch_ids_ = std::move(kept_patches);
      diagnostics_.degenerate_faces_dropped += dropped;
    }
  }
  const int nf = static_cast<int>(F.rows());

  // Edge use: more than two faces on an edge is refused; two faces running the same way along
  // it means the orientation is inconsistent.
  bool consistent = true;
  {
    std::map<std::pair<int, int>, std::array<int, 3>> edges;  // {count, forward, first face}
    for (int f = 0; f < nf; ++f) {
      for (int e = 0; e < 3; ++e) {
        const int a = F(f, e), b = F(f, (e + 1) % 3);
        auto& use = edges[{std::min(a, b), std::max(a, b)}];
        ++use[0];
        use[1] += a < b ? 1 : 0;
      }
    }
    int non_manifold = 0;
    std::pair<int, int> example{-1, -1};
    for (const auto& [edge, use] : edges) {
      if (use[0] > 2) {
        if (non_manifold++ == 0) example = edge;
      } else if (use[0] == 2 && use[1] != 1) {
        consistent = false;
      }
    }
    if (non_manifold > 0)
      throw InputError(std::to_string(non_manifold) +
                       " non-manifold edge(s) (shared by more than two faces), e.g. the edge "
                       "between vertices " +
                       std::to_string(example.first) + " and " + std::to_string(example.second));
  }
  diagnostics_.non_manifold_vertices = CountNonManifoldVertices(F, nv);

  // Inconsistent orientation or non-manifold vertices: let CGAL orient the soup. It keeps the
  // polygon order (reversing some) and appends copies of vertices it has to split.
  if (!consistent || diagnostics_.non_manifold_vertices > 0) {
    std::vector<Point3> points(nv);
    for (int v = 0; v < nv; ++v) points[v] = Point3(V(v, 0), V(v, 1), V(v, 2));
    std::vector<std::vector<std::size_t>> polygons(nf);
    for (int f = 0; f < nf; ++f)
      polygons[f] = {static_cast<std::size_t>(F(f, 0)), static_cast<std::size_t>(F(f, 1)),
                     static_cast<std::size_t>(F(f, 2))};
    CGAL::Polygon_mesh_processing::orient_polygon_soup(points, polygons);
    if (static_cast<int>(polygons.size()) != nf)
      throw InputError("orienting the faces changed their number");  // not expected from CGAL
    Eigen::MatrixX3d V2(points.size(), 3);
    for (size_t v = 0; v < points.size(); ++v)
      V2.row(v) << points[v].x(), points[v].y(), points[v].z();
    Eigen::MatrixX3i F2(nf, 3);
    for (int f = 0; f < nf; ++f) {
      if (polygons[f].size() != 3) throw InputError("orienting the faces changed a triangle");
      for (int k = 0; k < 3; ++k) F2(f, k) = static_cast<int>(polygons[f][k]);
      if (FaceCross(V2, F2, f).dot(FaceCross(V, F, f)) < 0.0) diagnostics_.reoriented = true;
    }
    V = std::move(V2);
    F = std::move(F2);
  }

  SurfaceMesh sm;
  for (int v = 0; v < V.rows(); ++v) sm.add_vertex(Point3(V(v, 0), V(v, 1), V(v, 2)));
  for (int f = 0; f < nf; ++f) {
    const FaceIndex fi =
        sm.add_face(VertexIndex(F(f, 0)), VertexIndex(F(f, 1)), VertexIndex(F(f, 2)));
    if (fi == SurfaceMesh::null_face() || static_cast<int>(fi) != f)
      throw InputError("face " + std::to_string(f) + " cannot be added to a manifold mesh");
  }

  int border_halfedges = 0;
  for (auto h : sm.halfedges()) border_halfedges += sm.is_border(h);
  diagnostics_.boundary_edges = border_halfedges;

  auto component = sm.add_property_map<FaceIndex, std::size_t>("f:component", 0).first;
  diagnostics_.components =
      static_cast<int>(CGAL::Polygon_mesh_processing::connected_components(sm, component));

  auto signed_volume = [&]() {
    const Eigen::Vector3d ref = V.colwise().mean();
    double vol = 0.0;
    for (int f = 0; f < nf; ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)) - ref.transpose(),
                            b = V.row(F(f, 1)) - ref.transpose(),
                            c = V.row(F(f, 2)) - ref.transpose();
      vol += a.dot(b.cross(c)) / 6.0;
    }
    return vol;
  };

  // A closed mesh is oriented outward: one shell by the sign of its volume; several shells by
  // CGAL, which also orients nested shells so that they bound a volume.
  if (border_halfedges == 0) {
    bool flipped_any = false;
    if (diagnostics_.components > 1) {
      try {
        CGAL::Polygon_mesh_processing::orient_to_bound_a_volume(sm);
        for (int f = 0; f < nf; ++f) flipped_any |= SyncFaceOrientation(sm, f, F);
      } catch (const std::exception&) {
        // CGAL could not decide the nesting (e.g. intersecting shells): fall back to the sign of
        // the total volume below.
      }
    }
    if (signed_volume() < 0.0) {
      CGAL::Polygon_mesh_processing::reverse_face_orientations(sm);
      for (int f = 0; f < nf; ++f) SyncFaceOrientation(sm, f, F);
      flipped_any = true;
    }
    diagnostics_.reoriented |= flipped_any;
  }

  // Neighbours across local edge e (from F(f, e) to F(f, (e + 1) % 3)).
  Eigen::MatrixX3i adj(nf, 3);
  for (int f = 0; f < nf; ++f) {
    for (int e = 0; e < 3; ++e) {
      const auto [h, found] =
          CGAL::halfedge(VertexIndex(F(f, e)), VertexIndex(F(f, (e + 1) % 3)), sm);
      if (!found || static_cast<int>(sm.face(h)) != f)
        throw InputError("internal: face " + std::to_string(f) + " lost its edge " +
                         std::to_string(e));
      const auto opposite = sm.opposite(h);
      adj(f, e) = sm.is_border(opposite) ? kNoFace : static_cast<int>(sm.face(opposite));
    }
  }

  // Normals, areas, CDF.
  Eigen::MatrixX3d N(nf, 3);
  Eigen::VectorXd A(nf);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d cross = FaceCross(V, F, f);
    const double norm = cross.norm();
    A(f) = 0.5 * norm;
    N.row(f) = cross / norm;
  }
  area_ = A.sum();
  Eigen::VectorXd cdf(nf);
  double running = 0.0;
  for (int f = 0; f < nf; ++f) {
    running += A(f);
    cdf(f) = running / area_;
  }
  cdf(nf - 1) = 1.0;
  guide_.resize(nf);
  for (int k = 0, f = 0; k < nf; ++k) {
    const double u = static_cast<double>(k) / nf;
    while (f < nf - 1 && cdf(f) <= u) ++f;
    guide_[k] = f;
  }

  // Bounding box and radius over the vertices the faces use (unreferenced vertices are not part
  // of the object).
  std::vector<char> used(V.rows(), 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) used[F(f, k)] = 1;
  bbox_min_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  bbox_max_ = -bbox_min_;
  for (int v = 0; v < V.rows(); ++v) {
    if (!used[v]) continue;
    bbox_min_ = bbox_min_.cwiseMin(V.row(v).transpose());
    bbox_max_ = bbox_max_.cwiseMax(V.row(v).transpose());
  }
  const Eigen::Vector3d ref = 0.5 * (bbox_min_ + bbox_max_);

  // Area centroid, and for a closed mesh the volume centroid by the divergence theorem (signed
  // tetrahedra from a reference point inside the box, which keeps the sums well conditioned).
  Eigen::Vector3d area_centroid = Eigen::Vector3d::Zero();
  for (int f = 0; f < nf; ++f)
    area_centroid += A(f) * (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3.0;
  area_centroid /= area_;
  com_ = area_centroid;
  if (border_halfedges == 0) {
    double vol = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int f = 0; f < nf; ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - ref,
                            b = V.row(F(f, 1)).transpose() - ref,
                            c = V.row(F(f, 2)).transpose() - ref;
      const double tet = a.dot(b.cross(c)) / 6.0;
      vol += tet;
      moment += tet * (a + b + c) / 4.0;
    }
    volume_ = vol;
    const double diag = (bbox_max_ - bbox_min_).norm();
    if (std::abs(vol) > kZeroVolumeRelative * diag * diag * diag) com_ = ref + moment / vol;
  }
  max_radius_ = 0.0;
  for (int v = 0; v < V.rows(); ++v)
    if (used[v]) max_radius_ = std::max(max_radius_, (V.row(v).transpose() - com_).norm());

  V_ = std::move(V);
  F_ = std::move(F);
  N_ = std::move(N);
  A_ = std::move(A);
  cdf_ = std::move(cdf);
  adj_ = std::move(adj);
}

}  // namespace trigrasp
