#pragma once

// The one check of a quality evaluation's input, in the library's words, made once per public
// call (EvaluateQuality, FastQuality, QhullQuality) before the unchecked evaluators run.

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::internal {

// Throws InputError when
//   W has no columns                       "no wrenches (N = 0)"
//   an entry of W is NaN or infinite       "wrench I entry K is not finite" (the first one)
//   kLinf and group_size < 1               "group_size must be at least 1, got G"
//   kLinf and N % group_size != 0          "the L-infinity metric needs whole contacts: N wrenches
//                                           are not a multiple of group_size G"
// The finiteness test has no branch per entry (the planner evaluates thousands of grasps per
// episode); only a failed test looks for the entry to name. max_linf_points is checked where the
// Minkowski sum is enumerated (ReferenceQuality), the one place that needs it.
void ValidateQualityInput(const Wrenches& W, const QualityOptions& options);

// W scaled by the power of two 2^-e that brings its largest |entry| into [0.5, 1). Q is
// positively homogeneous (Q(s W) = s Q(W)) and a power of two scales every double exactly, so
// evaluating the scaled set and scaling back is exact and keeps the evaluators' squared norms
// and tolerances in range for any finite input, from subnormal entries to 1.7e308.
class UnitScaled {
 public:
  explicit UnitScaled(const Wrenches& W);
  ~UnitScaled();
  // The scaled copy is one of this thread's reusable buffers, taken and given back in the order
  // of construction and destruction (so an evaluation does not allocate once they have grown):
  // a UnitScaled lives on the stack, never copied or moved.
  UnitScaled(const UnitScaled&) = delete;
  UnitScaled& operator=(const UnitScaled&) = delete;

  // The scaled wrenches (W itself when e = 0, without a copy).
  const Wrenches& wrenches() const { return scaled_ == nullptr ? original_ : *scaled_; }
  int exponent() const { return e_; }
  // options with the cutoff in the scaled units.
  QualityOptions Scale(QualityOptions options) const;
  // A result of W as the result of the scaled wrenches (q and the facet offset times 2^-e), and
  // back (times 2^e).
  QualityResult Scale(QualityResult result) const;
  QualityResult Restore(QualityResult result) const;

 private:
  const Wrenches& original_;
  Wrenches* scaled_ = nullptr;  // a buffer of this thread's when e != 0
  int e_ = 0;
};

}  // namespace trigrasp::internal
