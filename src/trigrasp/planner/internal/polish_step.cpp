// The polish's steps: the linear step of its max-min model in a trust region, the step with
// curvature on that step's active set, and the curvature's damped BFGS estimate.
#include "trigrasp/planner/internal/polish_step.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <utility>

#include "trigrasp/planner/internal/max_min_step.h"

namespace trigrasp::internal {

PolishStep SolveLinearStep(const TriangleMesh& mesh, const std::vector<SurfacePoint>& contacts,
                           const std::vector<Eigen::Vector3d>& normals, const PolishModel& model,
                           double radius, const std::vector<bool>& kept_in, StepFrame* frame) {
  const int n = static_cast<int>(contacts.size());
  const int k = static_cast<int>(model.gradients.size());
  // Per contact the two directions of its plane, e1 along its face's first edge and e2
  // across it; the coordinates' change M a, and for a contact kept in its face the rows that
  // keep them in the triangle: -d_alpha1 <= alpha1, -d_alpha2 <= alpha2,
  // d_alpha1 + d_alpha2 <= 1 - alpha1 - alpha2.
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(3 * n, 2 * n);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  const int rows = 3 * static_cast<int>(std::count(kept_in.begin(), kept_in.end(), true));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, 2 * n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(rows);
  int row = 0;
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  for (int i = 0; i < n; ++i) {
    const SurfacePoint& p = contacts[i];
    const Eigen::Vector3d v1 = V.row(F(p.face, 0)), v2 = V.row(F(p.face, 1)),
                          v3 = V.row(F(p.face, 2));
    const Eigen::Vector3d e1 = (v2 - v1).normalized();
    const Eigen::Vector3d e2 = normals[i].cross(e1).normalized();
    T.block<3, 1>(3 * i, 2 * i) = e1;
    T.block<3, 1>(3 * i, 2 * i + 1) = e2;
    Eigen::Matrix<double, 3, 2> E;
    E << v2 - v1, v3 - v1;
    const Eigen::Matrix<double, 3, 2> Ti = T.block<3, 2>(3 * i, 2 * i);
    const Eigen::Matrix2d Mi = (E.transpose() * E).ldlt().solve(E.transpose() * Ti);
    M.block<2, 2>(2 * i, 2 * i) = Mi;
    if (!kept_in[i]) continue;
    A.block<1, 2>(row, 2 * i) = -Mi.row(0);
    A.block<1, 2>(row + 1, 2 * i) = -Mi.row(1);
    A.block<1, 2>(row + 2, 2 * i) = Mi.row(0) + Mi.row(1);
    b(row) = std::max(0.0, p.alpha1);
    b(row + 1) = std::max(0.0, p.alpha2);
    b(row + 2) = std::max(0.0, 1.0 - p.alpha1 - p.alpha2);
    row += 3;
  }
  Eigen::MatrixXd G(2 * n, k);
  Eigen::VectorXd c(k);
  for (int f = 0; f < k; ++f) {
    G.col(f) = T.transpose() * model.gradients[f];
    c(f) = model.offsets[f];
  }
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(2 * n, -radius);
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(2 * n, radius);
  const MaxMinStep lp = SolveMaxMinStep(G, c, lower, upper, A, b);
  PolishStep s;
  s.d = T * lp.a;
  s.alpha = M * lp.a;
  s.predicted = lp.solved ? lp.value : 0.0;
  s.largest = lp.a.cwiseAbs().maxCoeff();
  s.on_boundary = s.largest >= 0.999 * radius;
  s.a = lp.a;
  s.lambda = lp.lambda;
  if (frame != nullptr) {
    *frame = StepFrame{std::move(T), std::move(M), std::move(A),
                       std::move(G), std::move(b), std::move(c)};
  }
  return s;
}

PolishStep SolveCurvedStep(const StepFrame& fr, const PolishStep& lp, const Eigen::MatrixXd& B,
                           double radius) {
  PolishStep s;
  const int m = static_cast<int>(fr.G.rows());
  const int k = static_cast<int>(fr.G.cols());
  const Eigen::VectorXd v = fr.c + fr.G.transpose() * lp.a;
  const double least = v.minCoeff();
  const double tie = std::max(1e-12, 1e-9 * lp.predicted);
  std::vector<int> active, tight;
  for (int f = 0; f < k; ++f) {
    if (v(f) <= least + tie || lp.lambda(f) > 1e-9) active.push_back(f);
  }
  const Eigen::VectorXd Aa = fr.A * lp.a;
  for (int q = 0; q < fr.A.rows(); ++q) {
    if (Aa(q) >= fr.b(q) - 1e-12) tight.push_back(q);
  }
  // Unknowns (a, t, multipliers of the functions, of the rows):
  //   B a - G_act l + A_tight' r = 0,  sum l = 1,  t - G_act' a = c_act,  A_tight a = b_tight.
  const int na = static_cast<int>(active.size()), nr = static_cast<int>(tight.size());
  const int size = m + 1 + na + nr;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(size, size);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size);
  K.topLeftCorner(m, m) = B;
  rhs(m) = 1.0;
  for (int j = 0; j < na; ++j) {
    const int f = active[j];
    K.block(0, m + 1 + j, m, 1) = -fr.G.col(f);
    K(m, m + 1 + j) = 1.0;
    K.block(m + 1 + j, 0, 1, m) = -fr.G.col(f).transpose();
    K(m + 1 + j, m) = 1.0;
    rhs(m + 1 + j) = fr.c(f);
  }
  for (int j = 0; j < nr; ++j) {
    const int q = tight[j];
    K.block(0, m + 1 + na + j, m, 1) = fr.A.row(q).transpose();
    K.block(m + 1 + na + j, 0, 1, m) = fr.A.row(q);
    rhs(m + 1 + na + j) = fr.b(q);
  }
  // Complete orthogonal decomposition: functions or rows held twice make K singular.
  const Eigen::VectorXd z = K.completeOrthogonalDecomposition().solve(rhs);
  if (!z.allFinite() || (K * z - rhs).norm() > 1e-8 * (1.0 + rhs.norm())) return s;
  if (na > 0 && z.segment(m + 1, na).minCoeff() < -1e-9) return s;
  Eigen::VectorXd a = z.head(m);
  const double largest = a.cwiseAbs().maxCoeff();
  double cut = largest > radius ? radius / largest : 1.0;
  const Eigen::VectorXd Ab = fr.A * a;
  for (int q = 0; q < fr.A.rows(); ++q) {
    if (Ab(q) > 1e-12 && Ab(q) * cut > fr.b(q)) cut = std::min(cut, fr.b(q) / Ab(q));
  }
  a *= cut;
  s.a = a;
  s.d = fr.T * a;
  s.alpha = fr.M * a;
  s.predicted = (fr.c + fr.G.transpose() * a).minCoeff() - 0.5 * a.dot(B * a);
  s.largest = a.cwiseAbs().maxCoeff();
  s.on_boundary = largest > radius;
  s.lambda = Eigen::VectorXd::Zero(k);
  for (int j = 0; j < na; ++j) s.lambda(active[j]) = std::max(0.0, z(m + 1 + j));
  return s;
}

void UpdateCurvature(const Eigen::VectorXd& s, const Eigen::VectorXd& change,
                     StepCurvature* curvature) {
  const int m = static_cast<int>(s.size());
  const double sy = s.dot(change);
  if (!curvature->valid) {
    // The first estimate: the identity scaled to the curvature along the first step.
    const double scale = sy > 0.0 ? change.squaredNorm() / sy : 0.0;
    if (!(scale > 0.0) || !std::isfinite(scale)) return;
    curvature->B = scale * Eigen::MatrixXd::Identity(m, m);
    curvature->valid = true;
  }
  Eigen::MatrixXd& B = curvature->B;
  const Eigen::VectorXd Bs = B * s;
  const double sBs = s.dot(Bs);
  if (!(sBs > 0.0)) return;
  const double theta = sy >= 0.2 * sBs ? 1.0 : 0.8 * sBs / (sBs - sy);
  const Eigen::VectorXd r = theta * change + (1.0 - theta) * Bs;
  const double sr = s.dot(r);
  if (!(sr > 0.0) || !std::isfinite(sr)) return;
  B += r * r.transpose() / sr - Bs * Bs.transpose() / sBs;
}

}  // namespace trigrasp::internal
