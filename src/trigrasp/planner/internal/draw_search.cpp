#include "trigrasp/planner/internal/draw_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "trigrasp/planner/internal/random_grasp.h"

namespace trigrasp::internal {

template <typename Location>
bool DrawSearch<Location>::Claim(Block* block) {
  std::lock_guard<std::mutex> lock(mutex_);
  const long generated = generated_.load();
  if (done_ || timed_out_.load() || generated >= options_.max_draws_per_restart ||
      pass_.load() < generated) {
    return false;
  }
  const long count = std::min<long>(kDrawBlock, options_.max_draws_per_restart - generated);
  pending_.push_back(Pending{generated, false, rng_, {}});
  block->first = generated;
  block->grasps.resize(count);
  for (auto& grasp : block->grasps) rules_.Draw(surface_, options_.fingers, rng_, &grasp);
  block->q.clear();
  block->tally = Tally{};
  block->pass = -1;
  generated_.store(generated + count);
  return true;
}

template <typename Location>
void DrawSearch<Location>::Evaluate(GraspEvaluator<Location>* evaluator, Block* block) {
  for (std::size_t i = 0; i < block->grasps.size(); ++i) {
    const long index = block->first + static_cast<long>(i);
    if (pass_.load(std::memory_order_relaxed) < index) return;
    if (block->grasps[i].empty()) {  // no grasp under the rules: a draw, not an evaluation
      block->q.push_back(-std::numeric_limits<double>::infinity());
      continue;
    }
    const double q = evaluator->EvaluateGrasp(block->grasps[i], thr_, &block->tally);
    block->q.push_back(q);
    if (!std::isnan(q) && q >= thr_ &&
        (rules_.draws_admitted() || rules_.AdmitsGrasp(block->grasps[i]))) {
      block->pass = static_cast<int>(i);
      long known = pass_.load();
      while (index < known && !pass_.compare_exchange_weak(known, index)) {
      }
      return;
    }
  }
}

template <typename Location>
bool DrawSearch<Location>::Finish(const Block& block) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_) return false;
  for (Pending& p : pending_) {
    if (p.first == block.first) {
      p.evaluated = true;
      Summarize(block, &p.summary);
    }
  }
  // Take the evaluated blocks in the stream's order, up to the first draw that reached Thr.
  while (!pending_.empty() && pending_.front().evaluated) {
    const Pending& p = pending_.front();
    const Summary& b = p.summary;
    b.tally.AddTo(&out_);
    out_.draws += b.evaluated;
    out_.evaluated_q.insert(out_.evaluated_q.end(), b.q.begin(), b.q.end());
    if (b.pass >= 0) {
      start_ = b.pass_grasp;
      // The generator as it was right after this draw.
      rng_ = p.rng;
      std::vector<Location> replay;
      for (int i = 0; i <= b.pass; ++i) rules_.Draw(surface_, options_.fingers, rng_, &replay);
      done_ = true;
      pending_.clear();
      return true;
    }
    if (b.best_q > best_draw_q_) {
      best_draw_q_ = b.best_q;
      best_draw_ = b.best_grasp;
    }
    if (!b.last_grasp.empty()) last_draw_ = b.last_grasp;
    pending_.pop_front();
  }
  if (pending_.empty() &&
      (timed_out_.load() || generated_.load() >= options_.max_draws_per_restart)) {
    // The safeguard, or the time limit: no draw reached Thr; the walk starts from the best draw.
    EndAtBestDraw();
    return true;
  }
  return false;
}

template <typename Location>
bool DrawSearch<Location>::Expire() {
  std::lock_guard<std::mutex> lock(mutex_);
  timed_out_.store(true);
  if (done_ || !pending_.empty()) return false;  // the last pending block's Finish ends it
  EndAtBestDraw();
  return true;
}

template <typename Location>
void DrawSearch<Location>::EndAtBestDraw() {
  out_.threshold_reached = false;
  start_ = best_draw_.empty() ? last_draw_ : best_draw_;
  if (!start_.empty() && !rules_.draws_admitted() && !rules_.AdmitsGrasp(start_)) {
    start_.clear();  // the rules refuse it: the restart has no start
  }
  done_ = true;
}

template <typename Location>
void DrawSearch<Location>::Summarize(const Block& block, Summary* summary) const {
  summary->tally = block.tally;
  summary->pass = block.pass;
  summary->evaluated = static_cast<long>(block.q.size());
  if (options_.record_curve) {
    summary->q.clear();
    for (const double q : block.q) {
      if (q != -std::numeric_limits<double>::infinity()) summary->q.push_back(q);
    }
  }
  if (block.pass >= 0) {
    summary->pass_grasp = block.grasps[block.pass];
    return;
  }
  int best = -1;
  for (std::size_t i = 0; i < block.q.size(); ++i) {
    if (!std::isnan(block.q[i]) && block.q[i] > summary->best_q) {
      summary->best_q = block.q[i];
      best = static_cast<int>(i);
    }
  }
  if (best >= 0) summary->best_grasp = block.grasps[best];
  for (const auto& grasp : block.grasps) {
    if (!grasp.empty()) summary->last_grasp = grasp;
  }
}
template class DrawSearch<SurfacePoint>;
template class DrawSearch<CloudPoint>;

}  // namespace trigrasp::internal
