// Algorithm 2: one finger moves over the surface while one of its candidates beats the grasp.
#include <algorithm>
#include <cmath>
#include <limits>

#include "trigrasp/planner/internal/restart.h"

namespace trigrasp::internal {

// Of each batch of candidates (GraspSurface::Candidates at step S) the best is taken, the
// earliest on a tie, if it beats the current value by more than min_improvement; the finger moves
// there and the next batch is drawn around it. With pruning, candidates are evaluated in the
// order of their upper bounds, so that a good one found early lets the bounds and the evaluator's
// cutoff dismiss the rest; the choice is the same as in the paper's order. With record_curve
// they are evaluated in the paper's order, so that the curve follows it too.
template <typename Location>
double Restart<Location>::Improve(int finger, double step, double value) {
  if (step < options_.min_step) return value;
  for (int moves = 0; moves < options_.max_moves_per_improve; ++moves) {
    surface_.Candidates(grasp_[finger], step, rng_, &candidates_);
    const int count = static_cast<int>(candidates_.size());
    evaluator_.PrepareBatch(finger, candidates_);
    order_.resize(count);
    for (int j = 0; j < count; ++j) order_[j] = j;
    if (options_.prune && !options_.record_curve) {
      std::stable_sort(order_.begin(), order_.end(),
                       [&](int a, int b) { return evaluator_.bound(a) > evaluator_.bound(b); });
    }
    // The batch's best that beats the grasp, or -1; candidates the rules refused are skipped.
    auto choose = [&](double* best_q) {
      int best = -1;
      *best_q = value + options_.min_improvement;
      for (const int j : order_) {
        if (!refused_.empty() && refused_[j]) continue;
        if (OutOfBounds()) return -1;  // the batch is left unfinished: the finger stays
        double q;
        if (options_.prune &&
            evaluator_.bound(j) < *best_q - GraspEvaluator<Location>::kPruneMargin) {
          GraspEvaluator<Location>::CountPruned(&tally_);
          q = std::numeric_limits<double>::quiet_NaN();
        } else {
          q = evaluator_.EvaluateCandidate(finger, j, *best_q, &tally_);
        }
        if (options_.record_curve) out_->evaluated_q.push_back(q);
        if (!std::isnan(q) && (q > *best_q || (best >= 0 && q == *best_q && j < best))) {
          best = j;
          *best_q = q;
          evaluator_.KeepLastAsBest(j);
        }
      }
      return best;
    };
    // Under rules, the batch's best is checked only once chosen (a rule's check costs more than
    // a Q): when the rules refuse it, it is set aside and the best of the rest is chosen. The
    // move is the best candidate the rules admit, as if the refused ones had not been drawn.
    if (!rules_.free()) refused_.assign(count, 0);  // free rules: nothing is refused, nor asked
    double best_q;
    int best = choose(&best_q);
    while (best >= 0 && !rules_.free() && !rules_.Admits(grasp_, finger, candidates_[best])) {
      refused_[best] = 1;
      best = choose(&best_q);
    }
    if (best < 0 || stop_) return value;  // no candidate beats the grasp: the finger stays
    grasp_[finger] = candidates_[best];
    evaluator_.CommitBest(finger);
    value = best_q;
    out_->accepted_q.push_back(value);
    visited_[finger].insert(ElementOf(grasp_[finger]));
    out_->paths[finger].push_back(grasp_[finger]);
  }
  ++out_->move_limit_hits;  // the safeguard: max_moves_per_improve accepted moves in one call
  return value;
}

template double Restart<SurfacePoint>::Improve(int, double, double);
template double Restart<CloudPoint>::Improve(int, double, double);

}  // namespace trigrasp::internal
