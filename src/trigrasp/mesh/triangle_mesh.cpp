#include "trigrasp/mesh/triangle_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/mesh/internal/edge_table.h"
#include "trigrasp/mesh/internal/mesh_checks.h"
#include "trigrasp/mesh/repair_soup.h"

namespace trigrasp {
namespace {

// A closed mesh whose |volume| is below this fraction of its bounding box diagonal cubed encloses
// nothing (e.g. two coincident sheets); its centre of mass falls back to the area centroid.
constexpr double kZeroVolumeRelative = 1e-12;

// Coordinates within 2^+-100 keep every area and volume in double's range, and are used as they
// are; beyond, the mesh is derived at a power-of-two scale.
constexpr int kScaleFreeExponent = 100;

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
  diagnostics_.holes = internal::CountBoundaryLoops(F, edges, static_cast<int>(V.rows()));
  const int border_halfedges = edges.boundary;
  if (border_halfedges == 0 && internal::SignedVolume(V, F) < 0.0)
    throw InputError("the closed mesh faces inward (RepairTriangles turns it outward)");
  Eigen::MatrixX3i adj = edges.neighbours;

  // The faces that enclose the volume: F itself when it is closed, F with the hole faces when
  // together they are closed, consistently oriented and enclose a positive volume; none else.
  const Eigen::MatrixX3i& H = clean.hole_faces;
  for (Eigen::Index h = 0; h < H.rows(); ++h)
    for (int k = 0; k < 3; ++k)
      if (H(h, k) < 0 || H(h, k) >= V.rows())
        throw InputError("hole face " + std::to_string(h) + " has vertex index " +
                         std::to_string(H(h, k)) + " out of range (" + std::to_string(V.rows()) +
                         " vertices)");
  Eigen::MatrixX3i closed_faces;
  bool filled = false;
  if (border_halfedges > 0 && H.rows() > 0) {
    Eigen::MatrixX3i all(F.rows() + H.rows(), 3);
    all << F, H;
    const internal::EdgeTable closure = internal::BuildEdgeTable(all, static_cast<int>(V.rows()));
    if (closure.boundary == 0 && closure.non_manifold == 0 && closure.consistent &&
        internal::SignedVolume(V, all) > 0.0) {
      closed_faces = std::move(all);
      filled = true;
    }
  }
  const bool encloses = border_halfedges == 0 || filled;
  const Eigen::MatrixX3i& FV = filled ? closed_faces : F;

  // Every quantity is derived from Vs = V 2^-k, with k = 0 unless the coordinates are so large or
  // small that areas or volumes would leave double's range. A power of two scales every
  // operation exactly, so the results are those of V itself, bit for bit, scaled back at the end.
  const int K = internal::CoordinateExponent(V, F);
  const int k = K < -kScaleFreeExponent || K > kScaleFreeExponent ? K : 0;
  Eigen::MatrixX3d scaled;
  if (k != 0) scaled = internal::ScaledByPowerOfTwo(V, k);
  const Eigen::MatrixX3d& Vs = k != 0 ? scaled : V;

  // Normals, areas, CDF. Each face's cross product is taken at its own scale (EdgesOfFace): a
  // face small next to the mesh's largest coordinate keeps its normal.
  Eigen::MatrixX3d N(nf, 3);
  Eigen::VectorXd A(nf);  // in units of 2^(2k)
  for (int f = 0; f < nf; ++f) {
    const internal::FaceEdges e = internal::EdgesOfFace(V, F, f);
    const Eigen::Vector3d cross = e.ab.cross(e.ac);
    const double norm = cross.norm();
    A(f) = e.scale == k ? 0.5 * norm : std::ldexp(0.5 * norm, 2 * (e.scale - k));
    N.row(f) = cross / norm;
  }
  const double area = A.sum();
  Eigen::VectorXd cdf(nf);
  double running = 0.0;
  for (int f = 0; f < nf; ++f) {
    running += A(f);
    cdf(f) = std::min(running / area, 1.0);  // area sums the same terms in another order
  }
  cdf(nf - 1) = 1.0;
  guide_.resize(nf);
  for (int i = 0, f = 0; i < nf; ++i) {
    const double u = static_cast<double>(i) / nf;
    while (f < nf - 1 && cdf(f) <= u) ++f;
    guide_[i] = f;
  }

  // Bounding box and radius over the vertices the faces use (unreferenced vertices are not part
  // of the object).
  std::vector<char> used(V.rows(), 0);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) used[F(f, c)] = 1;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int v = 0; v < Vs.rows(); ++v) {
    if (!used[v]) continue;
    lo = lo.cwiseMin(Vs.row(v).transpose());
    hi = hi.cwiseMax(Vs.row(v).transpose());
  }
  const Eigen::Vector3d ref = 0.5 * (lo + hi);

  // Area centroid, and for a closed mesh the volume centroid by the divergence theorem (signed
  // tetrahedra from a reference point inside the box, which keeps the sums well conditioned).
  Eigen::Vector3d area_centroid = Eigen::Vector3d::Zero();
  for (int f = 0; f < nf; ++f)
    area_centroid += A(f) * (Vs.row(F(f, 0)) + Vs.row(F(f, 1)) + Vs.row(F(f, 2))).transpose() / 3.0;
  area_centroid /= area;
  Eigen::Vector3d com = area_centroid;
  com_basis_ = CenterOfMassBasis::kArea;
  if (encloses) {
    double vol = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (Eigen::Index f = 0; f < FV.rows(); ++f) {
      const Eigen::Vector3d a = Vs.row(FV(f, 0)).transpose() - ref,
                            b = Vs.row(FV(f, 1)).transpose() - ref,
                            c = Vs.row(FV(f, 2)).transpose() - ref;
      const double tet = a.dot(b.cross(c)) / 6.0;
      vol += tet;
      moment += tet * (a + b + c) / 4.0;
    }
    volume_ = std::ldexp(vol, 3 * k);
    const double diag = (hi - lo).norm();
    if (std::abs(vol) > kZeroVolumeRelative * diag * diag * diag) {
      com = ref + moment / vol;
      com_basis_ = filled ? CenterOfMassBasis::kVolumeFilledHoles : CenterOfMassBasis::kVolume;
    }
  }
  double radius = 0.0;
  for (int v = 0; v < Vs.rows(); ++v)
    if (used[v]) radius = std::max(radius, (Vs.row(v).transpose() - com).norm());

  // Back to the file's units. Lengths fit whenever the extent does; an area or a volume beyond
  // double's range is infinite (and zero below it): face_areas() says so, area_cdf() is exact.
  const auto unscale = [k](const Eigen::Vector3d& x) {
    return Eigen::Vector3d(std::ldexp(x.x(), k), std::ldexp(x.y(), k), std::ldexp(x.z(), k));
  };
  bbox_min_ = unscale(lo);
  bbox_max_ = unscale(hi);
  com_ = unscale(com);
  max_radius_ = std::ldexp(radius, k);
  if (!std::isfinite(max_radius_) || !(bbox_max_ - bbox_min_).allFinite())
    throw InputError(
        "the mesh is larger than double's range: its extent overflows (coordinates "
        "up to " +
        FormatFull(V.cwiseAbs().maxCoeff()) + ")");
  area_ = std::ldexp(area, 2 * k);
  if (k != 0)
    for (int f = 0; f < nf; ++f) A(f) = std::ldexp(A(f), 2 * k);

  V_ = std::move(V);
  F_ = std::move(F);
  N_ = std::move(N);
  A_ = std::move(A);
  cdf_ = std::move(cdf);
  adj_ = std::move(adj);
}

}  // namespace trigrasp
