#include "trigrasp/internal/finger_wrenches.h"

#include "trigrasp/quality/internal/fast_evaluation.h"
#include "trigrasp/quality/internal/reference_quality.h"
#include "trigrasp/quality/internal/support.h"

namespace trigrasp::internal {

FingerWrenches::FingerWrenches(int fingers, int m, Metric metric, Evaluator evaluator)
    : fingers_(fingers), m_(m), metric_(metric), W_(6, static_cast<Eigen::Index>(fingers) * m) {
  quality_.metric = metric;
  quality_.evaluator = evaluator;
  quality_.group_size = m;
}

double FingerWrenches::Support(const Wrench& u) const { return SupportValue(W_, u, metric_, m_); }

void FingerWrenches::FingerSupports(int except, const Wrench& u, double* supports) const {
  for (int i = 0; i < fingers_; ++i) {
    if (i != except) supports[i] = MaxDot(Block(i), u);
  }
}

double FingerWrenches::SupportWith(int finger, const Wrenches& block, const Wrench& u,
                                   const double* supports) const {
  const double moved = MaxDot(block, u);
  double h = metric_ == Metric::kL1 ? moved : 0.0;
  for (int i = 0; i < fingers_; ++i)
    h = CombineSupports(metric_, h, i == finger ? moved : supports[i]);
  return h;
}

QualityResult FingerWrenches::Evaluate(double cutoff, std::array<int, 6>* facet_columns) const {
  // The blocks are the wrenches of contacts and a model that the planner validated once at its
  // boundary, so the evaluators are called without checking them again.
  quality_.cutoff = cutoff;
  if (quality_.evaluator == Evaluator::kFast) {
    return FastQualityWithFacet(W_, quality_, facet_columns);
  }
  if (facet_columns != nullptr) facet_columns->fill(-1);
  return ReferenceQuality(W_, quality_);
}

}  // namespace trigrasp::internal
