#pragma once

// The planner's evaluator: Q of grasps that differ from a current one in one finger, with exact
// pruning. Internal to the planner.

#include <array>
#include <limits>
#include <vector>

#include "trigrasp/internal/finger_wrenches.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/internal/tally.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::internal {

// Everything one thread needs to evaluate candidates of one finger against a current grasp: the
// wrench blocks of the fixed fingers are computed once and reused, and each candidate gets an
// upper bound on its Q from support values, so that one that cannot beat the value it must beat
// is dismissed without a hull (docs/design.md, "Pruning: an exact upper bound"). Pruning never
// changes a result: a candidate is dismissed only when its bound is below the value to beat by
// kPruneMargin.
template <typename Location>
class GraspEvaluator {
 public:
  GraspEvaluator(const BasicGraspSurface<Location>& surface, const GraspModel& model,
                 const PlannerOptions& options);

  // Sets the current grasp and returns its exact Q (never pruned).
  double SetGrasp(const std::vector<Location>& grasp);

  // Computes the wrenches of `finger` at each candidate location and, with pruning, an upper
  // bound on each candidate's Q (bound(j)); the current grasp is left unchanged.
  void PrepareBatch(int finger, const std::vector<Location>& candidates);
  double bound(int j) const { return bounds_[j]; }

  // Q of the current grasp with `finger` moved to candidate j of the batch, or NaN when proved
  // below `must_beat` (pruned). Counts the evaluation.
  double EvaluateCandidate(int finger, int j, double must_beat, Tally* tally);
  // Counts a candidate that bound() proved below the value it had to beat.
  static void CountPruned(Tally* tally) { tally->Count(kNaN); }
  // Remembers candidate j, the last one evaluated, as the best of its batch so far.
  void KeepLastAsBest(int j);
  // Moves `finger` of the current grasp to the kept best candidate.
  void CommitBest(int finger);

  // Q of a whole new grasp, or NaN when proved below `must_beat`. Counts the evaluation. The
  // current grasp is left unchanged.
  double EvaluateGrasp(const std::vector<Location>& grasp, double must_beat, Tally* tally);

  // A bound proves a candidate unable to win only when it is this far below the value to beat,
  // so pruning can never reject a candidate that the full evaluation would accept.
  static constexpr double kPruneMargin = 1e-12;

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Directions kept for the bounds: the nearest facets of the latest accepted grasps.
  static constexpr int kMaxBoundDirections = 4;

  // A result of the evaluator with the nearest facet's vertex columns, when known.
  struct Evaluation {
    QualityResult result;
    std::array<int, 6> facet_columns = {-1, -1, -1, -1, -1, -1};
  };

  void FillGrasp(const std::vector<Location>& grasp, FingerWrenches* out);
  double CandidateBound(int finger, const Wrenches& block) const;
  double EvaluateWithBound(double must_beat);
  void RememberFacet(const Evaluation& e);

  const BasicGraspSurface<Location>& surface_;
  const GraspModel& model_;
  const PlannerOptions& options_;
  FingerWrenches current_, candidate_;
  Wrenches block_, best_block_;
  std::vector<Wrenches> batch_blocks_;
  std::vector<double> bounds_;
  // Per remembered direction k and finger i: direction_supports_[k * fingers + i], for the batch.
  std::vector<double> direction_supports_;
  mutable std::vector<double> plane_supports_;  // scratch for the moved facet's normal
  Evaluation last_, best_;
  std::vector<Wrench> directions_;
  // The current grasp's nearest facet: its normal and the columns of its six vertices.
  bool has_columns_ = false;
  Wrench facet_normal_ = Wrench::Zero();
  std::array<int, 6> facet_columns_ = {-1, -1, -1, -1, -1, -1};
};

}  // namespace trigrasp::internal
