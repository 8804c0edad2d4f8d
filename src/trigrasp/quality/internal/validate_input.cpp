#include "trigrasp/quality/internal/validate_input.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "trigrasp/check.h"
#include "trigrasp/error.h"

namespace trigrasp::internal {

void ValidateQualityInput(const Wrenches& W, const QualityOptions& options) {
  if (W.cols() == 0) throw InputError("no wrenches (N = 0)");
  if (W.cols() > kMaxWrenches)
    throw InputError("at most " + std::to_string(kMaxWrenches) +
                     " wrenches (e.g. 512 contacts of 8 cone edges), got " +
                     std::to_string(W.cols()));
  // 0 x is 0 unless x is infinite or NaN, so the sum is 0 exactly when every entry is finite;
  // unlike allFinite() this has no branch per entry.
  if (!((W.array() * 0.0).sum() == 0.0)) {
    for (Eigen::Index i = 0; i < W.cols(); ++i) {
      for (int k = 0; k < 6; ++k) {
        if (!std::isfinite(W(k, i))) {
          throw InputError("wrench " + std::to_string(i) + " entry " + std::to_string(k) +
                           " is not finite");
        }
      }
    }
  }
  if (options.metric != Metric::kLinf) return;
  if (options.group_size < 1) {
    throw InputError("group_size must be at least 1, got " + std::to_string(options.group_size));
  }
  if (W.cols() % options.group_size != 0) {
    throw InputError("the L-infinity metric needs whole contacts: " + std::to_string(W.cols()) +
                     " wrenches are not a multiple of group_size " +
                     std::to_string(options.group_size));
  }
}

namespace {

// This thread's buffers for scaled copies, one per UnitScaled alive on it (nested evaluations
// take the next one); each keeps its allocation for the next evaluation of as many wrenches.
struct ScaledBuffers {
  std::vector<std::unique_ptr<Wrenches>> buffers;
  std::size_t in_use = 0;
};

ScaledBuffers& ThreadScaledBuffers() {
  thread_local ScaledBuffers buffers;
  return buffers;
}

}  // namespace

UnitScaled::UnitScaled(const Wrenches& W) : original_(W) {
  const double largest = W.size() == 0 ? 0.0 : W.cwiseAbs().maxCoeff();
  if (!(largest > 0.0) || !std::isfinite(largest)) return;  // all zero: nothing to scale
  std::frexp(largest, &e_);                                 // largest = f 2^e with f in [0.5, 1)
  if (e_ == 0) return;
  ScaledBuffers& pool = ThreadScaledBuffers();
  if (pool.in_use == pool.buffers.size()) pool.buffers.push_back(std::make_unique<Wrenches>());
  scaled_ = pool.buffers[pool.in_use++].get();
  // 2^-e is a finite double except for subnormal entries (e < -1021), scaled in two halves.
  if (e_ < -1000) {
    *scaled_ = (W * std::ldexp(1.0, -e_ / 2)) * std::ldexp(1.0, -e_ + e_ / 2);
  } else {
    *scaled_ = W * std::ldexp(1.0, -e_);
  }
}

UnitScaled::~UnitScaled() {
  if (scaled_ == nullptr) return;
  ScaledBuffers& pool = ThreadScaledBuffers();
  TRIGRASP_CHECK(pool.in_use > 0 && pool.buffers[pool.in_use - 1].get() == scaled_,
                 "UnitScaled objects end in the reverse order of their construction");
  --pool.in_use;
}

QualityOptions UnitScaled::Scale(QualityOptions options) const {
  options.cutoff = std::ldexp(options.cutoff, -e_);
  return options;
}

QualityResult UnitScaled::Scale(QualityResult result) const {
  result.q = std::ldexp(result.q, -e_);
  result.facet_offset = std::ldexp(result.facet_offset, -e_);
  return result;
}

QualityResult UnitScaled::Restore(QualityResult result) const {
  result.q = std::ldexp(result.q, e_);
  result.facet_offset = std::ldexp(result.facet_offset, e_);
  return result;
}

}  // namespace trigrasp::internal
