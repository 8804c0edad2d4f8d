#include "trigrasp/planner/internal/max_min_step.h"

#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "trigrasp/check.h"

namespace trigrasp::internal {
namespace {

// GLPK keeps one environment per thread (it is built with thread-local storage); this frees the
// thread's environment when the thread ends, as GLPK asks of multi-threaded programs.
struct GlpkEnvironment {
  ~GlpkEnvironment() { glp_free_env(); }
};

const char* SimplexReturnName(int code) {
  switch (code) {
    case GLP_EBOUND:
      return "inconsistent bounds";
    case GLP_EFAIL:
      return "the basis is singular";
    case GLP_EITLIM:
      return "iteration limit";
    case GLP_ENOPFS:
      return "no primal feasible solution";
    case GLP_ENODFS:
      return "no dual feasible solution";
    default:
      return "simplex failed";
  }
}

}  // namespace

MaxMinStep SolveMaxMinStep(const Eigen::MatrixXd& G, const Eigen::VectorXd& c,
                           const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int m = static_cast<int>(G.rows());
  const int k = static_cast<int>(G.cols());
  const int rows = static_cast<int>(A.rows());
  TRIGRASP_CHECK(k >= 1 && c.size() == k && lower.size() == m && upper.size() == m &&
                     A.cols() == m && b.size() == rows,
                 "SolveMaxMinStep: sizes disagree");
  thread_local GlpkEnvironment environment;
  (void)environment;
  MaxMinStep out;
  out.a = Eigen::VectorXd::Zero(m);
  out.lambda = Eigen::VectorXd::Zero(k);
  // Variables a_j = s_j b_j with b_j in [lower_j / s_j, upper_j / s_j] inside [-1, 1], and
  // t = r tau, r the largest coefficient of the rows in b: every coefficient is at most 1, so
  // GLPK's tolerances are relative to the step's own size.
  // A variable fixed at 0 (lower = upper = 0) keeps s_j = 0: it leaves the rows.
  Eigen::VectorXd s(m);
  for (int j = 0; j < m; ++j) s(j) = std::max(std::abs(lower(j)), std::abs(upper(j)));
  const Eigen::MatrixXd B = s.asDiagonal() * G;  // m by k: the rows' coefficients in b
  double r = B.cwiseAbs().maxCoeff();
  if (!(r > 0.0)) r = 1.0;
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  glp_add_cols(lp, m + 1);
  for (int j = 0; j < m; ++j) {
    if (s(j) == 0.0) {
      glp_set_col_bnds(lp, j + 1, GLP_FX, 0.0, 0.0);
    } else {
      glp_set_col_bnds(lp, j + 1, GLP_DB, lower(j) / s(j), upper(j) / s(j));
    }
  }
  glp_set_col_bnds(lp, m + 1, GLP_FR, 0.0, 0.0);
  glp_set_obj_coef(lp, m + 1, 1.0);
  glp_add_rows(lp, k);
  std::vector<int> index(m + 2);
  std::vector<double> value(m + 2);
  for (int f = 0; f < k; ++f) {
    int used = 0;
    for (int j = 0; j < m; ++j) {
      if (B(j, f) == 0.0) continue;
      ++used;
      index[used] = j + 1;
      value[used] = -B(j, f) / r;
    }
    ++used;
    index[used] = m + 1;
    value[used] = 1.0;
    glp_set_mat_row(lp, f + 1, used, index.data(), value.data());
    glp_set_row_bnds(lp, f + 1, GLP_UP, 0.0, c(f) / r);
  }
  if (rows > 0) glp_add_rows(lp, rows);
  const Eigen::MatrixXd As = A * s.asDiagonal();  // the rows in b
  for (int q = 0; q < rows; ++q) {
    const double largest = As.row(q).cwiseAbs().maxCoeff();
    const double unit = largest > 0.0 ? largest : 1.0;
    int used = 0;
    for (int j = 0; j < m; ++j) {
      if (As(q, j) == 0.0) continue;
      ++used;
      index[used] = j + 1;
      value[used] = As(q, j) / unit;
    }
    glp_set_mat_row(lp, k + q + 1, used, index.data(), value.data());
    glp_set_row_bnds(lp, k + q + 1, GLP_UP, 0.0, std::max(0.0, b(q)) / unit);
  }
  glp_smcp parameters;
  glp_init_smcp(&parameters);
  parameters.msg_lev = GLP_MSG_OFF;
  // The all-slack start is dual feasible but for the free t; on these programs the dual simplex
  // (falling back to the primal when it loses feasibility) is the faster method.
  parameters.meth = GLP_DUALP;
  const int code = glp_simplex(lp, &parameters);
  const int status = code == 0 ? glp_get_status(lp) : GLP_UNDEF;
  if (code == 0 && status == GLP_OPT) {
    for (int j = 0; j < m; ++j) {
      out.a(j) = std::clamp(s(j) * glp_get_col_prim(lp, j + 1), lower(j), upper(j));
    }
    out.lambda.resize(k);
    for (int f = 0; f < k; ++f) out.lambda(f) = std::max(0.0, glp_get_row_dual(lp, f + 1));
    const double sum = out.lambda.sum();
    if (sum > 0.0) out.lambda /= sum;
    out.solved = true;
  } else {
    out.message =
        code != 0 ? SimplexReturnName(code) : "no optimum (status " + std::to_string(status) + ")";
  }
  glp_delete_prob(lp);
  out.value = (c + G.transpose() * out.a).minCoeff();
  return out;
}

}  // namespace trigrasp::internal
