#include "trigrasp/mesh/internal/mesh_checks.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/mesh/internal/edge_table.h"

namespace trigrasp::internal {
namespace {

// A face is degenerate when twice its area is below this fraction of its longest edge squared,
// i.e. its height over the longest edge is below 1e-12 of that edge.
constexpr double kDegenerateRelativeHeight = 1e-12;

}  // namespace

void ValidateTriangleArrays(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                            const std::vector<int>& patch_ids) {
  const int nv = static_cast<int>(V.rows());
  if (F.rows() == 0) throw InputError("no faces");
  if (!patch_ids.empty() && patch_ids.size() != static_cast<size_t>(F.rows()))
    throw InputError(std::to_string(patch_ids.size()) + " patch ids for " +
                     std::to_string(F.rows()) + " faces");
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(V(v, k)))
        throw InputError("vertex " + std::to_string(v) + " has a non-finite coordinate (" +
                         FormatFull(V(v, k)) + ")");
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= nv)
        throw InputError("face " + std::to_string(f) + " has vertex index " +
                         std::to_string(F(f, k)) + " out of range (" + std::to_string(nv) +
                         " vertices)");
}

FaceEdges EdgesOfFace(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  FaceEdges e{b - a, c - a, c - b, 0};
  if (!(e.ab.allFinite() && e.ac.allFinite() && e.bc.allFinite())) {
    // Coordinates of opposite signs beyond 8.9e307: the halves' differences are finite.
    e = FaceEdges{0.5 * b - 0.5 * a, 0.5 * c - 0.5 * a, 0.5 * c - 0.5 * b, 1};
  }
  const double largest = std::max(
      {e.ab.cwiseAbs().maxCoeff(), e.ac.cwiseAbs().maxCoeff(), e.bc.cwiseAbs().maxCoeff()});
  int K = 0;
  if (largest > 0.0) std::frexp(largest, &K);
  if (K >= -200 && K <= 200) return e;
  // In two halves: 2^-K alone overflows for subnormal edges.
  const double first = std::ldexp(1.0, -K / 2), second = std::ldexp(1.0, K / 2 - K);
  e.ab = e.ab * first * second;
  e.ac = e.ac * first * second;
  e.bc = e.bc * first * second;
  e.scale += K;
  return e;
}

bool IsDegenerateFace(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f) {
  if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 2) == F(f, 0)) return true;
  const FaceEdges e = EdgesOfFace(V, F, f);
  const double longest2 = std::max({e.ab.squaredNorm(), e.bc.squaredNorm(), e.ac.squaredNorm()});
  return !(e.ab.cross(e.ac).norm() > kDegenerateRelativeHeight * longest2);
}

int CoordinateExponent(const Eigen::MatrixX3d& V) {
  const double largest = V.size() == 0 ? 0.0 : V.cwiseAbs().maxCoeff();
  int K = 0;
  if (largest > 0.0 && std::isfinite(largest)) std::frexp(largest, &K);
  return K;
}

int CoordinateExponent(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  double largest = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) largest = std::max(largest, V.row(F(f, k)).cwiseAbs().maxCoeff());
  int K = 0;
  if (largest > 0.0 && std::isfinite(largest)) std::frexp(largest, &K);
  return K;
}

Eigen::MatrixX3d ScaledByPowerOfTwo(const Eigen::MatrixX3d& V, int K) {
  // 2^-K is finite for every K of a finite double but the subnormal range: two halves there.
  return (V * std::ldexp(1.0, -K / 2)) * std::ldexp(1.0, K / 2 - K);
}

void RefuseNonManifoldEdges(const EdgeTable& edges) {
  if (edges.non_manifold == 0) return;
  throw InputError(std::to_string(edges.non_manifold) +
                   " non-manifold edge(s) (shared by more than two faces), e.g. the edge "
                   "between vertices " +
                   std::to_string(edges.example.first) + " and " +
                   std::to_string(edges.example.second));
}

double SignedVolume(const Eigen::MatrixX3d& V_in, const Eigen::MatrixX3i& F) {
  // Scaled (a copy) only when products of three coordinates could leave double's range.
  const int K = CoordinateExponent(V_in, F);
  Eigen::MatrixX3d scaled;
  if (K < -100 || K > 100) scaled = ScaledByPowerOfTwo(V_in, K);
  const Eigen::MatrixX3d& V = scaled.size() > 0 ? scaled : V_in;
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ref += V.row(F(f, k)).transpose();
  if (F.rows() > 0) ref /= 3.0 * static_cast<double>(F.rows());
  double vol = 0.0;
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)) - ref.transpose(),
                          b = V.row(F(f, 1)) - ref.transpose(),
                          c = V.row(F(f, 2)) - ref.transpose();
    vol += a.dot(b.cross(c)) / 6.0;
  }
  return vol;
}

}  // namespace trigrasp::internal
