#include "trigrasp/planner/internal/grasp_evaluator.h"

#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace trigrasp::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

template <typename Location>
GraspEvaluator<Location>::GraspEvaluator(const BasicGraspSurface<Location>& surface,
                                         const GraspModel& model, const PlannerOptions& options)
    : surface_(surface),
      model_(model),
      options_(options),
      current_(options.fingers, model.wrenches_per_contact(), options.metric, options.evaluator),
      candidate_(options.fingers, model.wrenches_per_contact(), options.metric, options.evaluator) {
}

template <typename Location>
void GraspEvaluator<Location>::FillGrasp(const std::vector<Location>& grasp, FingerWrenches* out) {
  for (int i = 0; i < options_.fingers; ++i) {
    internal::ContactWrenchesOfValidModel(surface_.ContactAt(grasp[i]), model_, &block_);
    out->ReplaceBlock(i, block_);
  }
}

template <typename Location>
double GraspEvaluator<Location>::SetGrasp(const std::vector<Location>& grasp) {
  FillGrasp(grasp, &current_);
  Evaluation e;
  e.result = current_.Evaluate(-kInf, &e.facet_columns);
  RememberFacet(e);
  return e.result.q;
}

template <typename Location>
void GraspEvaluator<Location>::PrepareBatch(int finger, const std::vector<Location>& candidates) {
  const std::size_t c = candidates.size();
  if (batch_blocks_.size() < c) batch_blocks_.resize(c);
  bounds_.assign(c, kInf);
  const std::size_t fingers = options_.fingers;
  if (options_.prune) {
    // The fixed fingers' supports in the remembered directions are the same for every candidate.
    direction_supports_.resize(directions_.size() * fingers);
    for (std::size_t k = 0; k < directions_.size(); ++k) {
      current_.FingerSupports(finger, directions_[k], &direction_supports_[k * fingers]);
    }
  }
  for (std::size_t j = 0; j < c; ++j) {
    internal::ContactWrenchesOfValidModel(surface_.ContactAt(candidates[j]), model_,
                                          &batch_blocks_[j]);
    if (options_.prune) bounds_[j] = CandidateBound(finger, batch_blocks_[j]);
  }
}

template <typename Location>
double GraspEvaluator<Location>::EvaluateCandidate(int finger, int j, double must_beat,
                                                   Tally* tally) {
  candidate_.CopyFrom(current_);
  candidate_.ReplaceBlock(finger, batch_blocks_[j]);
  last_.result = candidate_.Evaluate(options_.prune ? must_beat : -kInf, &last_.facet_columns);
  return tally->Count(last_.result.below_cutoff ? kNaN : last_.result.q);
}

template <typename Location>
void GraspEvaluator<Location>::KeepLastAsBest(int j) {
  best_block_ = batch_blocks_[j];
  best_ = last_;
}

template <typename Location>
void GraspEvaluator<Location>::CommitBest(int finger) {
  current_.ReplaceBlock(finger, best_block_);
  RememberFacet(best_);
}

template <typename Location>
double GraspEvaluator<Location>::EvaluateGrasp(const std::vector<Location>& grasp, double must_beat,
                                               Tally* tally) {
  FillGrasp(grasp, &candidate_);
  return tally->Count(EvaluateWithBound(must_beat));
}

// An upper bound on the Q of the current grasp with `finger`'s wrenches replaced by `block`: the
// support in the remembered facet normals, and in the normal of the hyperplane through the same
// six wrench columns as the current nearest facet, moved with the finger. When that facet stays
// the nearest one, the second bound is the candidate's Q itself.
template <typename Location>
double GraspEvaluator<Location>::CandidateBound(int finger, const Wrenches& block) const {
  double bound = kInf;
  const std::size_t fingers = options_.fingers;
  for (std::size_t k = 0; k < directions_.size(); ++k) {
    bound = std::min(bound, current_.SupportWith(finger, block, directions_[k],
                                                 &direction_supports_[k * fingers]));
  }
  if (!has_columns_) return bound;
  const int m = current_.block_size();
  const int first = finger * m;
  bool moved = false;
  Wrench vertex[6];
  for (int k = 0; k < 6; ++k) {
    const int c = facet_columns_[k];
    if (c >= first && c < first + m) {
      vertex[k] = block.col(c - first);
      moved = true;
    } else {
      vertex[k] = current_.wrenches().col(c);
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
  current_.FingerSupports(finger, u, plane_supports_.data());
  return std::min(bound, current_.SupportWith(finger, block, u, plane_supports_.data()));
}

// Q of candidate_, or NaN when the remembered directions or the evaluator's cutoff prove it
// below must_beat.
template <typename Location>
double GraspEvaluator<Location>::EvaluateWithBound(double must_beat) {
  if (!options_.prune) return candidate_.Evaluate(-kInf, nullptr).q;
  if (std::isfinite(must_beat)) {
    for (const Wrench& u : directions_) {
      if (candidate_.Support(u) < must_beat - kPruneMargin) return kNaN;
    }
  }
  const QualityResult r = candidate_.Evaluate(must_beat, nullptr);
  return r.below_cutoff ? kNaN : r.q;
}

template <typename Location>
void GraspEvaluator<Location>::RememberFacet(const Evaluation& e) {
  has_columns_ = false;
  if (!options_.prune || !e.result.has_facet) return;
  if (static_cast<int>(directions_.size()) == kMaxBoundDirections) {
    directions_.erase(directions_.begin());
  }
  directions_.push_back(e.result.facet_normal);
  facet_normal_ = e.result.facet_normal;
  facet_columns_ = e.facet_columns;
  has_columns_ = true;
  const int columns = static_cast<int>(current_.wrenches().cols());
  for (const int c : facet_columns_) has_columns_ = has_columns_ && c >= 0 && c < columns;
}

template class GraspEvaluator<SurfacePoint>;
template class GraspEvaluator<CloudPoint>;

}  // namespace trigrasp::internal
