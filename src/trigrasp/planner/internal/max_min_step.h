#pragma once

// The polish's trust-region step: the linear program of a max-min model, solved by GLPK's simplex
// method (glpk.h stays inside max_min_step.cpp). Internal: the caller passes consistent sizes.

#include <Eigen/Core>
#include <string>

namespace trigrasp::internal {

struct MaxMinStep {
  bool solved = false;  // GLPK reported an optimum; else message says what it reported
  Eigen::VectorXd a;    // the step (zero when not solved)
  // The model's least value at a, min_f (c(f) + G.col(f) . a), computed again from a in double
  // precision (not GLPK's objective), so a gain reported is a gain of the model.
  double value = 0.0;
  // The functions' multipliers at the optimum (k, >= 0, summing to 1: the weights of the functions
  // that hold the least value; GLPK's row duals); zero when not solved.
  Eigen::VectorXd lambda;
  std::string message;
};

// Maximises the least of k affine functions c(f) + G.col(f) . a (G: m by k, c: k) over the box
// lower <= a <= upper (m; finite, lower <= 0 <= upper) and the rows A a <= b (A: r by m, b >= 0:
// a = 0 is feasible):
//   max t  subject to  t - G.col(f) . a <= c(f) for every f,  A a <= b,  lower <= a <= upper,
// with the box and every row scaled to unit size first. Thread-safe: each call builds its own
// problem, and each thread's GLPK environment is freed when the thread ends.
MaxMinStep SolveMaxMinStep(const Eigen::MatrixXd& G, const Eigen::VectorXd& c,
                           const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

}  // namespace trigrasp::internal
