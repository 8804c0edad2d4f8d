#pragma once

// Wolfe's minimum-norm point on explicit points. The fast evaluator has its own Wolfe, driven by
// support queries (internal/support_min_norm_point.h); this one is kept as a separate, independent
// implementation on purpose: it is the tests' oracle for that one (min_norm_point_test.cpp checks
// the two against each other, and this one against brute force), and the qhull reference uses it
// for the distance to a hull that does not contain the origin. Sharing code between the two would
// let one bug pass both.

#include <Eigen/Core>
#include <vector>

namespace trigrasp {

// Tolerances of MinNormPoint, all relative to the scale s = max_i |p_i| of the input, so that a
// point set and its scaled copy give the same answer up to the same factor.
struct MinNormPointOptions {
  // Optimality (Wolfe's stopping rule, scaled): stop when |x|^2 - min_i x . p_i <= gap * s |x|.
  // The returned distance is then within gap * s of the true one (lower_bound proves it).
  double gap_tolerance = 1e-12;
  // The origin counts as in the hull when the distance is at most inside_tolerance * s.
  double inside_tolerance = 1e-12;
  // A convex weight at or below weight_tolerance is dropped from the active set.
  double weight_tolerance = 1e-14;
  // Major + minor steps before giving up (converged = false); 0 means 50 (N + 7).
  int max_iterations = 0;
};

struct MinNormPointResult {
  Eigen::Matrix<double, 6, 1> point = Eigen::Matrix<double, 6, 1>::Zero();  // x*, nearest to 0
  double distance = 0.0;                                                    // |x*|
  double lower_bound = 0.0;     // max(0, min_i x* . p_i / |x*|) <= dist(0, conv P) <= distance
  std::vector<int> active;      // columns of P whose convex combination is x*
  std::vector<double> weights;  // their convex weights (> 0, summing to 1)
  bool origin_inside = false;   // distance <= inside_tolerance * s
  bool converged = true;        // false when max_iterations ran out
  int iterations = 0;
};

// The exact minimum-norm point of conv(P), P 6 by N (N >= 1, finite), by Wolfe's algorithm
// (1976): an active set of at most 7 (d + 1) affinely independent columns; each major step adds the
// column most opposed to the current point, each minor step moves to the minimiser of the
// active set's affine hull (least squares on differences from the best-weighted column, by
// column-pivoting QR, so affinely dependent sets are handled) or, when that minimiser leaves the
// simplex, to the simplex boundary, dropping the columns whose weight reaches zero. Throws
// InputError for N = 0 or non-finite entries.
MinNormPointResult MinNormPoint(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& P,
                                const MinNormPointOptions& options = {});

}  // namespace trigrasp
