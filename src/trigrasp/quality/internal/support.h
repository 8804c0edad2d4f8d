#pragma once

// The support function of the hull each metric uses, h(u) = max over the hull of u . w. It is
// the one primitive behind the fast evaluator's queries and the planner's upper bounds: for any
// unit u, Q(W) <= h(u) (docs/design.md, "Pruning: an exact upper bound"). Internal to the library
// (not part of the public API): no input checks, W non-empty and, for kLinf, whole groups of
// group_size columns.

#include <Eigen/Core>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::internal {

// max_i u . block_i over the columns of `block` (at least one), and the column attaining it (the
// first on a tie) in *arg when arg is not null.
inline double MaxDot(const Eigen::Ref<const Wrenches>& block, const Wrench& u,
                     Eigen::Index* arg = nullptr) {
  Eigen::Index best = 0;
  double best_value = block.col(0).dot(u);
  for (Eigen::Index i = 1; i < block.cols(); ++i) {
    const double value = block.col(i).dot(u);
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  if (arg != nullptr) *arg = best;
  return best_value;
}

// conv(W) (Metric::kL1): h(u) = max_i u . w_i, attained at a column of W.
struct L1Support {
  const Wrenches& W;
  double operator()(const Wrench& u, Wrench* point) const {
    Eigen::Index best;
    const double value = MaxDot(W, u, &best);
    *point = W.col(best);
    return value;
  }
  double Value(const Wrench& u) const { return MaxDot(W, u); }
  // The column of W that `point` was copied from, or -1.
  int ColumnOf(const Wrench& point) const {
    for (Eigen::Index i = 0; i < W.cols(); ++i) {
      if (W.col(i) == point) return static_cast<int>(i);
    }
    return -1;
  }
};

// The Minkowski sum of the groups (Metric::kLinf): h(u) = sum over groups of the group's
// support, attained at the sum of the groups' maximisers.
struct LinfSupport {
  const Wrenches& W;
  int group_size;
  double operator()(const Wrench& u, Wrench* point) const {
    point->setZero();
    double total = 0.0;
    for (Eigen::Index g = 0; g < W.cols(); g += group_size) {
      Eigen::Index best;
      total += MaxDot(W.middleCols(g, group_size), u, &best);
      *point += W.col(g + best);
    }
    return total;
  }
  double Value(const Wrench& u) const {
    double total = 0.0;
    for (Eigen::Index g = 0; g < W.cols(); g += group_size) {
      total += MaxDot(W.middleCols(g, group_size), u);
    }
    return total;
  }
  int ColumnOf(const Wrench&) const { return -1; }  // a vertex is a sum of columns
};

// h(u) of the metric's hull.
inline double SupportValue(const Wrenches& W, const Wrench& u, Metric metric, int group_size) {
  return metric == Metric::kLinf ? LinfSupport{W, group_size}.Value(u) : L1Support{W}.Value(u);
}

// The support of a grasp from its contacts' own supports h_c(u): their maximum (kL1, the hull of
// the union) or their sum (kLinf, the Minkowski sum).
inline double CombineSupports(Metric metric, double a, double b) {
  return metric == Metric::kLinf ? a + b : (a > b ? a : b);
}

}  // namespace trigrasp::internal
