#pragma once

// A grasp's wrenches as per-finger blocks: n consecutive blocks of m columns, block i the cone
// edges of finger i. This is how the planner sees a grasp that differs from the current one in a
// single finger: one block is replaced, the others are reused, and the support function of the
// whole grasp is combined from the blocks' own supports, so an upper bound on a candidate's Q
// costs one block's dot products. A shared internal of the library (src/trigrasp/internal/):
// the quality module offers it to the planner and implements it
// (quality/internal/finger_wrenches.cpp).

#include <array>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::internal {

class FingerWrenches {
 public:
  // n fingers of m wrenches each, evaluated with the given metric and evaluator.
  FingerWrenches(int fingers, int m, Metric metric, Evaluator evaluator);

  int fingers() const { return fingers_; }
  int block_size() const { return m_; }
  const Wrenches& wrenches() const { return W_; }  // 6 by n m

  // Block i (6 by m), to read or to write in place.
  auto Block(int finger) { return W_.middleCols(static_cast<Eigen::Index>(finger) * m_, m_); }
  auto Block(int finger) const { return W_.middleCols(static_cast<Eigen::Index>(finger) * m_, m_); }
  void ReplaceBlock(int finger, const Wrenches& block) { Block(finger) = block; }
  // All blocks from another grasp of the same shape (no allocation once sized).
  void CopyFrom(const FingerWrenches& other) { W_ = other.W_; }

  // h(u) of the whole grasp under the metric.
  double Support(const Wrench& u) const;
  // h_i(u) = max over block i of u . w, for every finger but `except`, into supports[i].
  void FingerSupports(int except, const Wrench& u, double* supports) const;
  // h(u) of this grasp with finger i's block replaced by `block`, from the other fingers'
  // supports in u (FingerSupports(i, u, ...)): an upper bound on that grasp's Q for unit u.
  double SupportWith(int finger, const Wrenches& block, const Wrench& u,
                     const double* supports) const;

  // Q of the grasp (QualityOptions::cutoff semantics: may stop once Q < cutoff is proved). For
  // Metric::kL1 in the interior case, *facet_columns gets the columns of wrenches() at the six
  // vertices of the nearest facet, -1 where unknown.
  QualityResult Evaluate(double cutoff, std::array<int, 6>* facet_columns) const;

 private:
  int fingers_;
  int m_;
  Metric metric_;
  Wrenches W_;
  mutable QualityOptions quality_;
};

}  // namespace trigrasp::internal
