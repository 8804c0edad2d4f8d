#include "trigrasp/mesh/triangle_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/mesh/internal/edge_table.h"
#include "trigrasp/mesh/internal/mesh_checks.h"
#include "trigrasp/mesh/repair_soup.h"

namespace trigrasp {
namespace {

// A closed mesh whose |volume| is below this fraction of its bounding box diagonal cubed encloses
// nothing (e.g. two coincident sheets); its centre of mass falls back to the area centroid.
constexpr double kZeroVolumeRelative = 1e-12;

Eigen::Vector3d FaceCross(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

}  // namespace

TriangleMesh::TriangleMesh(Eigen::MatrixX3d V, Eigen::MatrixX3i F, std::vector<int> patch_ids,
                           MeshDiagnostics diagnostics)
    : TriangleMesh(RepairTriangles(std::move(V), std::move(F), std::move(patch_ids), diagnostics)) {
}

TriangleMesh::TriangleMesh(CleanTriangles clean)
    : patch_ids_(std::move(clean.patch_ids)),
      source_polygons_(std::move(clean.source_polygon)),
      diagnostics_(clean.diagnostics) {
  Eigen::MatrixX3d V = std::move(clean.V);
  Eigen::MatrixX3i F = std::move(clean.F);
  internal::ValidateTriangleArrays(V, F, patch_ids_);
  const int nf = static_cast<int>(F.rows());
  if (!source_polygons_.empty() && source_polygons_.size() != static_cast<size_t>(nf))
    throw InputError(std::to_string(source_polygons_.size()) + " source polygons for " +
                     std::to_string(nf) + " faces");
  for (int f = 0; f < nf; ++f)
    if (internal::IsDegenerateFace(V, F, f))
      throw InputError("face " + std::to_string(f) + " is degenerate (RepairTriangles drops it)");
  const internal::EdgeTable edges = internal::BuildEdgeTable(F, static_cast<int>(V.rows()));
  internal::RefuseNonManifoldEdges(edges);
  if (!edges.consistent)
    throw InputError("the faces are not consistently oriented (RepairTriangles orients them)");
  diagnostics_.boundary_edges = edges.boundary;
  diagnostics_.components = internal::CountComponents(edges);
  const int border_halfedges = edges.boundary;
  if (border_halfedges == 0 && internal::SignedVolume(V, F) < 0.0)
    throw InputError("the closed mesh faces inward (RepairTriangles turns it outward)");
  Eigen::MatrixX3i adj = edges.neighbours;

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
