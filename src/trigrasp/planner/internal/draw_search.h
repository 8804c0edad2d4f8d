#pragma once

// The deterministic parallel search for a restart's starting grasp. Internal to the planner.

#include <atomic>
#include <cstdint>
#include <deque>
#include <limits>
#include <mutex>
#include <vector>

#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/internal/grasp_evaluator.h"
#include "trigrasp/planner/internal/grasp_rules.h"
#include "trigrasp/planner/internal/tally.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/random.h"

namespace trigrasp::internal {

// Restart r's search for its starting grasp (Algorithm 1, lines 12-13): random grasps from stream
// r + 1 of the seed until one reaches Thr. Threads share it: the draws are handed out in blocks of
// kDrawBlock in the stream's order, any thread evaluates a block, and the search ends at the
// first draw in that order that reaches Thr. Its start, counts and curve, and the generator's
// state that the walk goes on with, are those of drawing one by one on one thread; the draws some
// thread evaluated past that first one are left out of all of them. The draws obey the rules; one
// that found no grasp under them counts as a draw and is not evaluated (its q is -infinity).
template <typename Location>
class DrawSearch {
 public:
  // Draws are handed to threads in blocks of this many. Fixed, so that no count depends on the
  // number of threads.
  static constexpr long kDrawBlock = 16;

  struct Block {
    long first = 0;                             // index of the block's first draw
    std::vector<std::vector<Location>> grasps;  // the block's draws, empty where one failed
    std::vector<double> q;  // Q of those evaluated, NaN when pruned, -infinity when failed
    Tally tally;
    int pass = -1;  // offset of the first draw that reached Thr, if any
  };

  DrawSearch(int r, double thr, const BasicGraspSurface<Location>& surface,
             const PlannerOptions& options, const GraspRules<Location>& rules)
      : thr_(thr),
        surface_(surface),
        options_(options),
        rules_(rules),
        rng_(StreamRng(options.seed, static_cast<std::uint64_t>(r) + 1)) {}

  // Hands out the next block of draws; false when the search needs no more.
  bool Claim(Block* block);

  // Evaluates a claimed block in order, up to its first draw that reaches Thr, or up to a draw
  // past one that another thread has found.
  void Evaluate(GraspEvaluator<Location>* evaluator, Block* block);

  // Hands back an evaluated block (the caller keeps its storage for the next one). True for
  // exactly one call: the one after which the search's result is known; the caller then goes on
  // with the walk from start() and rng().
  bool Finish(const Block& block);

  // After the Finish that returned true: the start (empty when no draw obeyed the rules), the
  // restart's counts so far and the generator to go on with.
  BasicRestartResult<Location>* result() { return &out_; }
  const std::vector<Location>& start() const { return start_; }
  Rng& rng() { return rng_; }

  // PlannerOptions::time_limit passed: the search hands out no more blocks and ends, once the
  // blocks handed out are back, at its best draw so far (as the safeguard does; timed_out() then
  // says why). True when this call ended it (nothing was pending): the caller then goes on as
  // after a Finish that returned true.
  bool Expire();
  bool timed_out() const { return timed_out_.load(); }

  // For choosing which search an idle thread helps: started, not over, and how far drawn.
  void Start() { started_.store(true); }
  bool open() const {
    return started_.load() && !timed_out_.load() &&
           generated_.load() < options_.max_draws_per_restart && pass_.load() == kNone;
  }
  long generated() const { return generated_.load(); }

 private:
  // What the search keeps of an evaluated block: its counts, and the few draws it may need.
  struct Summary {
    Tally tally;
    long evaluated = 0;     // draws evaluated up to and including the first that reached Thr
    std::vector<double> q;  // record_curve: their Q, NaN when pruned
    int pass = -1;
    std::vector<Location> pass_grasp;                          // the draw that reached Thr
    double best_q = -std::numeric_limits<double>::infinity();  // otherwise the best draw (the
                                                               // earliest on a tie)
    std::vector<Location> best_grasp, last_grasp;
  };
  struct Pending {
    long first;
    bool evaluated;
    Rng rng;  // the generator before the block's first draw
    Summary summary;
  };

  void Summarize(const Block& block, Summary* summary) const;
  // With the mutex held, once no block is pending and no draw reached Thr: the start is the best
  // draw (the earliest on a tie), or the last one when none was evaluated.
  void EndAtBestDraw();
  static constexpr long kNone = std::numeric_limits<long>::max();

  const double thr_;
  const BasicGraspSurface<Location>& surface_;
  const PlannerOptions& options_;
  const GraspRules<Location>& rules_;
  std::mutex mutex_;
  Rng rng_;
  std::atomic<long> generated_{0};
  std::atomic<long> pass_{kNone};  // the smallest index of a draw found to reach Thr
  std::atomic<bool> started_{false};
  std::atomic<bool> timed_out_{false};
  bool done_ = false;
  std::deque<Pending> pending_;  // claimed blocks not yet taken, in the stream's order
  BasicRestartResult<Location> out_;
  std::vector<Location> start_, best_draw_, last_draw_;
  double best_draw_q_ = -std::numeric_limits<double>::infinity();
};
}  // namespace trigrasp::internal
