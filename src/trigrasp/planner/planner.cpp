#include "trigrasp/planner/planner.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <Eigen/LU>

#include "trigrasp/error.h"
#include "trigrasp/planner/worker_pool.h"

namespace trigrasp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A candidate is pruned only when an upper bound on its Q is below the value it must beat by
// more than this, so pruning can never reject a candidate the full evaluation would accept.
constexpr double kPruneMargin = 1e-12;
// Directions kept for the planner-side bound: the nearest facets of the latest accepted grasps.
constexpr int kMaxBoundDirections = 4;
// The K phase is evaluated in blocks of this many grasps, and a restart's draws are handed to
// threads in blocks of this many (see Threshold and DrawSearch). Fixed, so that no count depends
// on the number of threads.
constexpr int kThresholdBlock = 50;
constexpr long kDrawBlock = 16;

using Clock = std::chrono::steady_clock;

// Evaluations counted as the paper counts them, and how each was done.
struct Tally {
  long evaluations = 0;
  long full = 0;    // fully evaluated
  long pruned = 0;  // proved unable to win without a full evaluation

  void Add(const Tally& other) {
    evaluations += other.evaluations;
    full += other.full;
    pruned += other.pruned;
  }
  void AddTo(RestartResult* result) const {
    result->evaluations += evaluations;
    result->full_evaluations += full;
    result->pruned_evaluations += pruned;
  }
};

// Everything one thread needs to evaluate grasps that differ from a current one in one finger:
// the wrench blocks of the fixed fingers are computed once and reused (design.md, issue 6).
class GraspEvaluator {
 public:
  GraspEvaluator(const GraspSurface& surface, const GraspModel& model,
                 const PlannerOptions& options)
      : surface_(surface), model_(model), options_(options), m_(model.cone_edges) {
    quality_.metric = options.metric;
    quality_.evaluator = options.evaluator;
    quality_.group_size = m_;
    W_.resize(6, static_cast<Eigen::Index>(options.fingers) * m_);
  }

  // Sets the current grasp and returns its exact Q (never pruned).
  double SetGrasp(const std::vector<SurfacePoint>& grasp) {
    for (int i = 0; i < options_.fingers; ++i) {
      ContactWrenchesOf(surface_.ContactAt(grasp[i]), model_, &block_);
      W_.middleCols(static_cast<Eigen::Index>(i) * m_, m_) = block_;
    }
    const QualityResult r = Evaluate(W_, -kInf);
    RememberFacet(r);
    return r.q;
  }

  // Computes the wrenches of finger i at each candidate location and, with pruning, an upper
  // bound on each candidate's Q (bound(j)); the current grasp is left unchanged.
  void PrepareBatch(int finger, const std::vector<SurfacePoint>& candidates) {
    const std::size_t c = candidates.size();
    if (batch_blocks_.size() < c) batch_blocks_.resize(c);
    bounds_.assign(c, kInf);
    if (options_.prune) {
      // The fixed fingers' supports in the remembered normals are the same for every candidate.
      const std::size_t fingers = options_.fingers;
      direction_supports_.resize(directions_.size() * fingers);
      for (std::size_t k = 0; k < directions_.size(); ++k) {
        FingerSupports(finger, directions_[k], &direction_supports_[k * fingers]);
      }
    }
    for (std::size_t j = 0; j < c; ++j) {
      ContactWrenchesOf(surface_.ContactAt(candidates[j]), model_, &batch_blocks_[j]);
      if (options_.prune) bounds_[j] = CandidateBound(finger, batch_blocks_[j]);
    }
  }
  double bound(int j) const { return bounds_[j]; }

  // Q of the current grasp with finger i moved to candidate j of the batch, or NaN when proved
  // below `must_beat` (pruned). Counts the evaluation.
  double EvaluateCandidate(int finger, int j, double must_beat, Tally* stats) {
    W_candidate_ = W_;
    W_candidate_.middleCols(static_cast<Eigen::Index>(finger) * m_, m_) = batch_blocks_[j];
    last_ = Evaluate(W_candidate_, options_.prune ? must_beat : -kInf);
    return Count(last_.below_cutoff ? kNaN : last_.q, stats);
  }

  // Counts a candidate that bound() proved below the value it had to beat.
  void CountPruned(Tally* stats) const { Count(kNaN, stats); }

  // Remembers candidate j, the last one evaluated, as the best of its batch so far.
  void KeepLastAsBest(int j) {
    best_block_ = batch_blocks_[j];
    best_ = last_;
  }

  // Moves finger i of the current grasp to the kept best candidate.
  void CommitBest(int finger) {
    W_.middleCols(static_cast<Eigen::Index>(finger) * m_, m_) = best_block_;
    RememberFacet(best_);
  }

  // Q of a whole new grasp, or NaN when proved below `must_beat`. Counts the evaluation.
  double EvaluateGrasp(const std::vector<SurfacePoint>& grasp, double must_beat, Tally* stats) {
    W_candidate_.resize(6, W_.cols());
    for (int i = 0; i < options_.fingers; ++i) {
      ContactWrenchesOf(surface_.ContactAt(grasp[i]), model_, &block_);
      W_candidate_.middleCols(static_cast<Eigen::Index>(i) * m_, m_) = block_;
    }
    QualityResult r;
    const double q = EvaluateWithBound(W_candidate_, must_beat, &r);
    return Count(q, stats);
  }

 private:
  double Count(double q, Tally* stats) const {
    ++stats->evaluations;
    if (std::isnan(q)) {
      ++stats->pruned;
    } else {
      ++stats->full;
    }
    return q;
  }

  QualityResult Evaluate(const Wrenches& W, double cutoff) {
    quality_.cutoff = cutoff;
    return EvaluateQuality(W, quality_);
  }

  // Support function of the hull the metric uses: Q(W) <= h(u) for every unit u.
  double Support(const Wrenches& W, const Wrench& u) const {
    if (options_.metric == Metric::kL1) return (u.transpose() * W).maxCoeff();
    double h = 0.0;
    for (int i = 0; i < options_.fingers; ++i) {
      h += (u.transpose() * W.middleCols(static_cast<Eigen::Index>(i) * m_, m_)).maxCoeff();
    }
    return h;
  }

  // Per finger but `finger`, the support of the current grasp's wrenches in u, into fixed[].
  void FingerSupports(int finger, const Wrench& u, double* fixed) const {
    for (int i = 0; i < options_.fingers; ++i) {
      if (i == finger) continue;
      fixed[i] = (u.transpose() * W_.middleCols(static_cast<Eigen::Index>(i) * m_, m_)).maxCoeff();
    }
  }

  // The support of the current grasp with finger i's wrenches replaced by `block`, from the other
  // fingers' supports fixed[] in u.
  double SupportWith(int finger, const Wrenches& block, const Wrench& u,
                     const double* fixed) const {
    const double moved = (u.transpose() * block).maxCoeff();
    double h = options_.metric == Metric::kL1 ? moved : 0.0;
    for (int i = 0; i < options_.fingers; ++i) {
      const double f = i == finger ? moved : fixed[i];
      h = options_.metric == Metric::kL1 ? std::max(h, f) : h + f;
    }
    return h;
  }

  // An upper bound on the Q of the current grasp with finger i's wrenches replaced by `block`:
  // the support in the remembered facet normals, and in the normal of the hyperplane through the
  // same six wrench columns as the current nearest facet, moved with the finger. When that facet
  // stays the nearest one, the second bound is the candidate's Q itself.
  double CandidateBound(int finger, const Wrenches& block) const {
    double bound = kInf;
    const std::size_t fingers = options_.fingers;
    for (std::size_t k = 0; k < directions_.size(); ++k) {
      bound = std::min(
          bound, SupportWith(finger, block, directions_[k], &direction_supports_[k * fingers]));
    }
    if (!has_columns_) return bound;
    const int first = finger * m_;
    bool moved = false;
    Wrench vertex[6];
    for (int k = 0; k < 6; ++k) {
      const int c = facet_columns_[k];
      if (c >= first && c < first + m_) {
        vertex[k] = block.col(c - first);
        moved = true;
      } else {
        vertex[k] = W_.col(c);
      }
    }
    if (!moved) return bound;  // the plane did not move: its normal is in directions_
    // n . (v_k - v_0) = 0 for the five edges and n . u = 1 (u the current normal) pick the
    // hyperplane's normal on u's side. Any unit direction gives a valid bound, so a poorly
    // conditioned solve costs tightness only.
    Eigen::Matrix<double, 6, 6> A;
    for (int k = 1; k < 6; ++k) A.row(k - 1) = (vertex[k] - vertex[0]).transpose();
    A.row(5) = facet_normal_.transpose();
    const Wrench n = A.partialPivLu().solve(Wrench::Unit(5));
    const double length = n.norm();
    if (!(length > 0.0) || !std::isfinite(length)) return bound;
    const Wrench u = n / length;
    plane_supports_.resize(options_.fingers);
    FingerSupports(finger, u, plane_supports_.data());
    return std::min(bound, SupportWith(finger, block, u, plane_supports_.data()));
  }

  double EvaluateWithBound(const Wrenches& W, double must_beat, QualityResult* result) {
    if (!options_.prune) {
      *result = Evaluate(W, -kInf);
      return result->q;
    }
    if (std::isfinite(must_beat)) {
      for (const Wrench& u : directions_) {
        if (Support(W, u) < must_beat - kPruneMargin) return kNaN;
      }
    }
    *result = Evaluate(W, must_beat);
    return result->below_cutoff ? kNaN : result->q;
  }

  void RememberFacet(const QualityResult& r) {
    has_columns_ = false;
    if (!options_.prune || !r.has_facet) return;
    if (static_cast<int>(directions_.size()) == kMaxBoundDirections) {
      directions_.erase(directions_.begin());
    }
    directions_.push_back(r.facet_normal);
    facet_normal_ = r.facet_normal;
    facet_columns_ = r.facet_columns;
    has_columns_ = true;
    for (const int c : facet_columns_) has_columns_ = has_columns_ && c >= 0 && c < W_.cols();
  }

  const GraspSurface& surface_;
  const GraspModel& model_;
  const PlannerOptions& options_;
  const int m_;
  QualityOptions quality_;
  Wrenches W_, W_candidate_, block_, best_block_;
  std::vector<Wrenches> batch_blocks_;
  std::vector<double> bounds_;
  // Per remembered normal k and finger i: direction_supports_[k * fingers + i], for the batch.
  std::vector<double> direction_supports_;
  mutable std::vector<double> plane_supports_;  // scratch for the moved facet's normal
  QualityResult last_, best_;
  std::vector<Wrench> directions_;
  // The current grasp's nearest facet: its normal and the columns of W_ at its vertices.
  bool has_columns_ = false;
  Wrench facet_normal_ = Wrench::Zero();
  std::array<int, 6> facet_columns_ = {-1, -1, -1, -1, -1, -1};
};

// A uniform random grasp of `fingers` locations, into `grasp` (reusing its storage).
void RandomGrasp(const GraspSurface& surface, int fingers, Rng& rng,
                 std::vector<SurfacePoint>* grasp) {
  grasp->resize(fingers);
  for (auto& p : *grasp) p = surface.RandomLocation(rng);
}

std::vector<int> RandomPermutation(int n, Rng& rng) {
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[UniformInt(rng, i + 1)]);
  return perm;
}

// Runs body(i) for i in [0, count) on `threads` threads; the first exception is rethrown.
template <typename Body>
void ParallelFor(int count, int threads, Body body) {
  std::atomic<int> next{0};
  RunOnThreads(std::min(threads, count), [&] {
    for (int i = next++; i < count; i = next++) body(i);
  });
}

// The K phase (Algorithm 1, lines 3-7): the best Q of K random grasps, drawn from stream 0, the
// same stream as the random sampler, so both start from the same grasps. The grasps are evaluated
// in blocks of kThresholdBlock, each with the best Q of its own block so far as the cutoff, so the
// blocks can run on any threads and the counts do not depend on how many there are. Thr is that
// of evaluating the K grasps one by one.
struct ThresholdPhase {
  double thr = -kInf;
  Tally tally;
  std::vector<double> evaluated_q;  // record_curve
};

ThresholdPhase Threshold(const GraspSurface& surface, const GraspModel& model,
                         const PlannerOptions& options, int threads) {
  Rng rng = StreamRng(options.seed, 0);
  std::vector<std::vector<SurfacePoint>> grasps(options.K);
  for (auto& g : grasps) RandomGrasp(surface, options.fingers, rng, &g);

  struct Block {
    Tally tally;
    double best = -kInf;
    std::vector<double> q;
  };
  const int blocks = (options.K + kThresholdBlock - 1) / kThresholdBlock;
  std::vector<Block> results(blocks);
  ParallelFor(blocks, threads, [&](int b) {
    GraspEvaluator evaluator(surface, model, options);
    Block& block = results[b];
    const int end = std::min(options.K, (b + 1) * kThresholdBlock);
    for (int k = b * kThresholdBlock; k < end; ++k) {
      const double q = evaluator.EvaluateGrasp(grasps[k], block.best, &block.tally);
      if (options.record_curve) block.q.push_back(q);
      if (!std::isnan(q)) block.best = std::max(block.best, q);
    }
  });

  ThresholdPhase phase;
  for (const Block& block : results) {
    phase.tally.Add(block.tally);
    phase.evaluated_q.insert(phase.evaluated_q.end(), block.q.begin(), block.q.end());
    phase.thr = std::max(phase.thr, block.best);
  }
  return phase;
}

// Algorithm 2: improve finger i with the others fixed until no candidate beats the current value.
// Of each batch of candidates the best is taken (the earliest on a tie) if it beats the current
// value by more than min_improvement. With pruning, candidates are evaluated in the order of
// their upper bounds, so that a good one found early lets the bounds and the evaluator's cutoff
// dismiss the rest; the choice is the same as in the paper's order. With record_curve they are
// evaluated in the paper's order, so the curve follows it too.
double Improve(int finger, double step, double value, const GraspSurface& surface,
               const PlannerOptions& options, GraspEvaluator* evaluator,
               std::vector<SurfacePoint>* grasp, std::vector<std::set<int>>* visited,
               std::vector<SurfacePoint>* candidates, std::vector<int>* order, Rng& rng,
               Tally* tally, RestartResult* stats) {
  if (step < options.min_step) return value;
  for (int moves = 0; moves < options.max_moves_per_improve; ++moves) {
    surface.Candidates((*grasp)[finger], step, rng, candidates);
    const int count = static_cast<int>(candidates->size());
    evaluator->PrepareBatch(finger, *candidates);
    order->resize(count);
    for (int j = 0; j < count; ++j) (*order)[j] = j;
    if (options.prune && !options.record_curve) {
      std::stable_sort(order->begin(), order->end(),
                       [&](int a, int b) { return evaluator->bound(a) > evaluator->bound(b); });
    }
    int best = -1;
    double best_q = value + options.min_improvement;
    for (const int j : *order) {
      double q;
      if (options.prune && evaluator->bound(j) < best_q - kPruneMargin) {
        evaluator->CountPruned(tally);
        q = kNaN;
      } else {
        q = evaluator->EvaluateCandidate(finger, j, best_q, tally);
      }
      if (options.record_curve) stats->evaluated_q.push_back(q);
      if (!std::isnan(q) && (q > best_q || (best >= 0 && q == best_q && j < best))) {
        best = j;
        best_q = q;
        evaluator->KeepLastAsBest(j);
      }
    }
    if (best < 0) return value;
    (*grasp)[finger] = (*candidates)[best];
    evaluator->CommitBest(finger);
    value = best_q;
    stats->accepted_q.push_back(value);
    (*visited)[finger].insert((*grasp)[finger].face);
    stats->paths[finger].push_back((*grasp)[finger]);
  }
  return value;
}

// Restart r's search for its starting grasp (Algorithm 1, lines 12-13): random grasps from stream
// r + 1 of the seed until one reaches Thr. Threads share it: the draws are handed out in blocks of
// kDrawBlock in the stream's order, any thread evaluates a block, and the search ends at the
// first draw in that order that reaches Thr. Its start, counts and curve, and the generator's
// state that the walk goes on with, are those of drawing one by one on one thread; the draws some
// thread evaluated past that first one are left out of all of them.
class DrawSearch {
 public:
  struct Block {
    long first = 0;                                 // index of the block's first draw
    std::vector<std::vector<SurfacePoint>> grasps;  // the block's draws
    std::vector<double> q;                          // Q of those evaluated, NaN when pruned
    Tally tally;
    int pass = -1;  // offset of the first draw that reached Thr, if any
  };

  DrawSearch(int r, double thr, const GraspSurface& surface, const PlannerOptions& options)
      : thr_(thr),
        surface_(surface),
        options_(options),
        rng_(StreamRng(options.seed, static_cast<std::uint64_t>(r) + 1)) {}

  // Hands out the next block of draws; false when the search needs no more.
  bool Claim(Block* block) {
    std::lock_guard<std::mutex> lock(mutex_);
    const long generated = generated_.load();
    if (done_ || generated >= options_.max_draws_per_restart || pass_.load() < generated) {
      return false;
    }
    const long count = std::min<long>(kDrawBlock, options_.max_draws_per_restart - generated);
    pending_.push_back(Pending{generated, false, rng_, {}});
    block->first = generated;
    block->grasps.resize(count);
    for (auto& grasp : block->grasps) RandomGrasp(surface_, options_.fingers, rng_, &grasp);
    block->q.clear();
    block->tally = Tally{};
    block->pass = -1;
    generated_.store(generated + count);
    return true;
  }

  // Evaluates a claimed block in order, up to its first draw that reaches Thr, or up to a draw
  // past one that another thread has found.
  void Evaluate(GraspEvaluator* evaluator, Block* block) {
    for (std::size_t i = 0; i < block->grasps.size(); ++i) {
      const long index = block->first + static_cast<long>(i);
      if (pass_.load(std::memory_order_relaxed) < index) return;
      const double q = evaluator->EvaluateGrasp(block->grasps[i], thr_, &block->tally);
      block->q.push_back(q);
      if (!std::isnan(q) && q >= thr_) {
        block->pass = static_cast<int>(i);
        long known = pass_.load();
        while (index < known && !pass_.compare_exchange_weak(known, index)) {
        }
        return;
      }
    }
  }

  // Hands back an evaluated block (the caller keeps its storage for the next one). True for
  // exactly one call: the one after which the search's result is known; the caller then goes on
  // with the walk from start() and rng().
  bool Finish(const Block& block) {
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
        std::vector<SurfacePoint> replay;
        for (int i = 0; i <= b.pass; ++i) RandomGrasp(surface_, options_.fingers, rng_, &replay);
        done_ = true;
        pending_.clear();
        return true;
      }
      if (b.best_q > best_draw_q_) {
        best_draw_q_ = b.best_q;
        best_draw_ = b.best_grasp;
      }
      last_draw_ = b.last_grasp;
      pending_.pop_front();
    }
    if (pending_.empty() && generated_.load() >= options_.max_draws_per_restart) {
      // The safeguard: no draw reached Thr; the walk starts from the best draw.
      out_.threshold_reached = false;
      start_ = best_draw_.empty() ? last_draw_ : best_draw_;
      done_ = true;
      return true;
    }
    return false;
  }

  // After the Finish that returned true: the start, the restart's counts so far and the
  // generator to go on with.
  RestartResult* result() { return &out_; }
  const std::vector<SurfacePoint>& start() const { return start_; }
  Rng& rng() { return rng_; }

  // For choosing which search an idle thread helps: started, not over, and how far drawn.
  void Start() { started_.store(true); }
  bool open() const {
    return started_.load() && generated_.load() < options_.max_draws_per_restart &&
           pass_.load() == kNone;
  }
  long generated() const { return generated_.load(); }

 private:
  // What the search keeps of an evaluated block: its counts, and the few draws it may need.
  struct Summary {
    Tally tally;
    long evaluated = 0;     // draws evaluated up to and including the first that reached Thr
    std::vector<double> q;  // record_curve: their Q, NaN when pruned
    int pass = -1;
    std::vector<SurfacePoint> pass_grasp;  // the draw that reached Thr
    double best_q = -kInf;                 // otherwise the best draw (the earliest on a tie)
    std::vector<SurfacePoint> best_grasp, last_grasp;
  };
  struct Pending {
    long first;
    bool evaluated;
    Rng rng;  // the generator before the block's first draw
    Summary summary;
  };

  void Summarize(const Block& block, Summary* summary) const {
    summary->tally = block.tally;
    summary->pass = block.pass;
    summary->evaluated = static_cast<long>(block.q.size());
    if (options_.record_curve) summary->q = block.q;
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
    summary->last_grasp = block.grasps.back();
  }
  static constexpr long kNone = std::numeric_limits<long>::max();

  const double thr_;
  const GraspSurface& surface_;
  const PlannerOptions& options_;
  std::mutex mutex_;
  Rng rng_;
  std::atomic<long> generated_{0};
  std::atomic<long> pass_{kNone};  // the smallest index of a draw found to reach Thr
  std::atomic<bool> started_{false};
  bool done_ = false;
  std::deque<Pending> pending_;  // claimed blocks not yet taken, in the stream's order
  RestartResult out_;
  std::vector<SurfacePoint> start_, best_draw_, last_draw_;
  double best_draw_q_ = -kInf;
};

// The rest of a restart once its start is known (Algorithm 1, lines 14-23).
void Walk(const GraspSurface& surface, const GraspModel& model, const PlannerOptions& options,
          std::vector<SurfacePoint> grasp, Rng& rng, RestartResult* out) {
  GraspEvaluator evaluator(surface, model, options);
  const int n = options.fingers;
  double value = evaluator.SetGrasp(grasp);  // exact, also when the safeguard took a pruned draw
  out->start = grasp;
  out->start_q = value;
  out->accepted_q.push_back(value);

  std::vector<std::set<int>> visited(n);
  out->paths.assign(n, {});
  for (int i = 0; i < n; ++i) {
    visited[i].insert(grasp[i].face);
    out->paths[i].push_back(grasp[i]);
  }

  // Best starts at the starting grasp's Q in every restart (the pseudo-code's -infinity would
  // make the first step update S (v - b) / |v| infinite).
  double best = value;
  double step = options.initial_step;
  std::vector<SurfacePoint> candidates;
  std::vector<int> order;
  Tally tally;
  for (;;) {
    ++out->rounds;
    int improved = 0;
    bool some_finger_failed = false;
    for (const int finger : RandomPermutation(n, rng)) {
      const double v = Improve(finger, step, value, surface, options, &evaluator, &grasp, &visited,
                               &candidates, &order, rng, &tally, out);
      value = v;
      if (v > best + options.min_improvement) {
        step = std::min(options.max_step, step * (v - best) / std::abs(v));
        best = v;
        ++improved;
      } else {
        some_finger_failed = true;
      }
    }
    out->improved_fingers.push_back(improved);
    if (options.convergence == Convergence::kLiteral ? some_finger_failed : improved == 0) break;
    if (step < options.min_step) break;
  }
  tally.AddTo(out);
  out->final_step = step;
  out->contacts = grasp;
  out->q = value;
  out->triangles_visited.resize(n);
  for (int i = 0; i < n; ++i) out->triangles_visited[i] = static_cast<int>(visited[i].size());
}

// The R restarts (Algorithm 1, lines 11-23) on `threads` threads. A thread takes the next restart
// not yet started and searches its start; when every restart has been started it helps the search
// that has drawn the most so far (the one likely to need the most more, the draws being
// heavy-tailed). The thread whose block ends a search goes on with that restart's walk.
std::vector<RestartResult> RunRestarts(double thr, const GraspSurface& surface,
                                       const GraspModel& model, const PlannerOptions& options,
                                       int threads) {
  const int R = options.restarts;
  std::vector<std::unique_ptr<DrawSearch>> searches(R);
  for (int r = 0; r < R; ++r) searches[r] = std::make_unique<DrawSearch>(r, thr, surface, options);
  std::vector<RestartResult> results(R);
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  RunOnThreads(threads, [&] {
    try {
      GraspEvaluator draws(surface, model, options);  // never holds a grasp: no remembered normals
      DrawSearch::Block block;
      while (!failed.load()) {
        int r = next++;
        if (r < R) {
          searches[r]->Start();
        } else {
          r = -1;
          for (int k = 0; k < R; ++k) {
            if (searches[k]->open() &&
                (r < 0 || searches[k]->generated() > searches[r]->generated()))
              r = k;
          }
          if (r < 0) return;
        }
        DrawSearch& search = *searches[r];
        while (!failed.load() && search.Claim(&block)) {
          search.Evaluate(&draws, &block);
          if (search.Finish(block)) {
            results[r] = std::move(*search.result());
            Walk(surface, model, options, search.start(), search.rng(), &results[r]);
            break;
          }
        }
      }
    } catch (...) {
      failed.store(true);
      throw;
    }
  });
  return results;
}

int ThreadCount(int requested, int work) {
  int t = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min(t, work));
}

void AppendCurve(const std::vector<double>& evaluated_q, double* best, std::vector<double>* curve) {
  for (const double q : evaluated_q) {
    if (!std::isnan(q)) *best = std::max(*best, q);
    curve->push_back(*best);
  }
}

void CheckOptions(const GraspModel& model, const PlannerOptions& options) {
  std::string error;
  if (!model.IsValid(&error)) throw InputError(error);
  if (!options.IsValid(&error)) throw InputError(error);
}

}  // namespace

bool PlannerOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (fingers < 2)
    why << "fingers must be at least 2, got " << fingers;
  else if (K < 1)
    why << "K must be at least 1, got " << K;
  else if (restarts < 1)
    why << "restarts must be at least 1, got " << restarts;
  else if (!(initial_step > 0.0) || !std::isfinite(initial_step))
    why << "initial step must be positive, got " << initial_step;
  else if (!(max_step >= initial_step) || !std::isfinite(max_step))
    why << "max step must be at least the initial step, got " << max_step;
  else if (!(min_step >= 0.0))
    why << "min step must be non-negative, got " << min_step;
  else if (max_draws_per_restart < 1)
    why << "max draws per restart must be at least 1, got " << max_draws_per_restart;
  else if (max_moves_per_improve < 1)
    why << "max moves per improvement must be at least 1, got " << max_moves_per_improve;
  else if (threads < 0)
    why << "threads must be non-negative, got " << threads;
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

PlanResult PlanGrasp(const GraspSurface& surface, const GraspModel& model,
                     const PlannerOptions& options) {
  CheckOptions(model, options);
  if (surface.num_elements() < 1) throw InputError("the surface has no elements to grasp");
  const auto t0 = Clock::now();

  const int threads = ThreadCount(options.threads, options.restarts);
  const ThresholdPhase k_phase = Threshold(surface, model, options, threads);
  const double thr = k_phase.thr;

  PlanResult result;
  result.threshold = thr;
  result.restarts = RunRestarts(thr, surface, model, options, threads);

  const int n = options.fingers;
  std::vector<std::set<int>> visited_all(n);
  result.evaluations = k_phase.tally.evaluations;
  result.full_evaluations = k_phase.tally.full;
  result.pruned_evaluations = k_phase.tally.pruned;
  std::vector<std::string> notes;
  for (int r = 0; r < options.restarts; ++r) {
    const RestartResult& rr = result.restarts[r];
    if (result.best_restart < 0 || rr.q > result.q) {
      result.best_restart = r;
      result.q = rr.q;
    }
    result.evaluations += rr.evaluations;
    result.full_evaluations += rr.full_evaluations;
    result.pruned_evaluations += rr.pruned_evaluations;
    for (int i = 0; i < n; ++i) {
      for (const SurfacePoint& p : rr.paths[i]) visited_all[i].insert(p.face);
    }
    if (!rr.threshold_reached) notes.push_back("restart " + std::to_string(r));
  }
  const RestartResult& best = result.restarts[result.best_restart];
  result.contacts = best.contacts;
  result.force_closure = result.q > 0.0;
  result.triangles_visited = best.triangles_visited;
  result.triangles_visited_all.resize(n);
  for (int i = 0; i < n; ++i) {
    result.triangles_visited_all[i] = static_cast<int>(visited_all[i].size());
  }
  if (!notes.empty()) {
    std::string msg = "no random grasp reached Thr within " +
                      std::to_string(options.max_draws_per_restart) + " draws in";
    for (const auto& note : notes) msg += " " + note;
    result.message = msg + "; the best draw was used";
  }
  if (options.record_curve) {
    double running = -kInf;
    AppendCurve(k_phase.evaluated_q, &running, &result.curve);
    for (const RestartResult& rr : result.restarts)
      AppendCurve(rr.evaluated_q, &running, &result.curve);
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

PlanResult SampleGrasps(const GraspSurface& surface, const GraspModel& model,
                        const PlannerOptions& options, long evaluations) {
  CheckOptions(model, options);
  if (evaluations < 1) {
    throw InputError("evaluations must be at least 1, got " + std::to_string(evaluations));
  }
  if (surface.num_elements() < 1) throw InputError("the surface has no elements to grasp");
  const auto t0 = Clock::now();
  GraspEvaluator evaluator(surface, model, options);
  Rng rng = StreamRng(options.seed, 0);  // the planner's K phase draws the same first grasps
  Tally stats;
  PlanResult result;
  double best = -kInf;
  std::vector<SurfacePoint> grasp;
  for (long e = 0; e < evaluations; ++e) {
    RandomGrasp(surface, options.fingers, rng, &grasp);
    const double q = evaluator.EvaluateGrasp(grasp, best, &stats);
    if (!std::isnan(q) && (result.contacts.empty() || q > best)) {
      best = q;
      result.contacts = std::move(grasp);
    }
    if (options.record_curve) result.curve.push_back(best);
  }
  result.q = best;
  result.force_closure = best > 0.0;
  result.threshold = best;
  result.evaluations = stats.evaluations;
  result.full_evaluations = stats.full;
  result.pruned_evaluations = stats.pruned;
  result.triangles_visited.assign(options.fingers, 1);
  result.triangles_visited_all.assign(options.fingers, 1);
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

}  // namespace trigrasp
