#pragma once

#include <Eigen/Core>

namespace trigrasp {

// A deterministic orthonormal tangent frame (t1, t2) of unit vector n, with t1 x t2 = n. t1 is the
// normalised cross product of n with the coordinate axis least aligned with it, so the frame
// depends continuously on n away from the switching boundaries and is the same on every run.
void TangentFrame(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2);

// 3 by m edges of the polyhedral friction cone around the inward unit normal n_in:
//   d_j = n_in + mu (cos(theta_j) t1 + sin(theta_j) t2),  theta_j = 2 pi j / m,  j = 0..m-1,
// with (t1, t2) = TangentFrame(n_in). The normal component is 1 (not normalised), as the paper's
// Sec. III says. Throws InputError unless 0 <= mu <= kMaxMu, 3 <= m <= kMaxConeEdges and n_in
// has unit length within 1e-6.
// The valid ranges: mu = 100 is a cone of half-angle 89.4 degrees, beyond any material's friction;
// 256 edges approximate the circular cone to 1e-4 of its radius, beyond which only the cost grows.
inline constexpr double kMaxMu = 100.0;
inline constexpr int kMaxConeEdges = 256;

Eigen::Matrix3Xd FrictionCone(const Eigen::Vector3d& n_in, double mu, int m);

// The same edges written into `edges` (3 by m, e.g. the force rows of a wrench matrix), so that
// callers building wrenches for many contacts need no temporary. Throws InputError as above, and
// when edges does not have m columns.
void FrictionCone(const Eigen::Vector3d& n_in, double mu, int m,
                  Eigen::Ref<Eigen::Matrix3Xd, 0, Eigen::OuterStride<>> edges);

namespace internal {

// FrictionCone without the checks, for callers that validated mu, m and n_in once at their own
// public boundary (GraspModel::IsValid and the contact's normal).
void WriteFrictionCone(const Eigen::Vector3d& n_in, double mu, int m,
                       Eigen::Ref<Eigen::Matrix3Xd, 0, Eigen::OuterStride<>> edges);

}  // namespace internal

}  // namespace trigrasp
