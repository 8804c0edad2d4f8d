#include "trigrasp/quality/internal/validate_input.h"

#include <cmath>
#include <string>

#include "trigrasp/error.h"

namespace trigrasp::internal {

void ValidateQualityInput(const Wrenches& W, const QualityOptions& options) {
  if (W.cols() == 0) throw InputError("no wrenches (N = 0)");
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

}  // namespace trigrasp::internal
