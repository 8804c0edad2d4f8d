#pragma once

#include <cmath>

#include "trigrasp/planner/planner.h"

namespace trigrasp::internal {

// Evaluations counted as the paper counts them, and how each was done.
struct Tally {
  long evaluations = 0;
  long full = 0;    // fully evaluated
  long pruned = 0;  // proved unable to win without a full evaluation

  // Counts one evaluation whose value is q, NaN when it was pruned; returns q.
  double Count(double q) {
    ++evaluations;
    if (std::isnan(q)) {
      ++pruned;
    } else {
      ++full;
    }
    return q;
  }
  void Add(const Tally& other) {
    evaluations += other.evaluations;
    full += other.full;
    pruned += other.pruned;
  }
  template <typename Result>
  void AddTo(Result* result) const {
    result->evaluations += evaluations;
    result->full_evaluations += full;
    result->pruned_evaluations += pruned;
  }
};

}  // namespace trigrasp::internal
