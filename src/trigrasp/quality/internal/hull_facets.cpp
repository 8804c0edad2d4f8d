// The quality module's side of trigrasp/internal/hull_facets.h.
#include "trigrasp/internal/hull_facets.h"

#include <cmath>

#include "trigrasp/quality/internal/expanding_polytope.h"
#include "trigrasp/quality/internal/fast_evaluation.h"
#include "trigrasp/quality/internal/support.h"
#include "trigrasp/quality/internal/validate_input.h"

namespace trigrasp::internal {

double HullSupport(const Wrenches& W, const Wrench& u, Metric metric, int group_size) {
  return SupportValue(W, u, metric, group_size);
}

QualityResult QualityWithFacetsNear(const Wrenches& W, const QualityOptions& options, double width,
                                    int max_count, FacetsNearNearest* near) {
  const UnitScaled unit(W);
  NearFacets facets;
  facets.max_count = max_count;
  facets.width = std::ldexp(width, -unit.exponent());
  const QualityResult r = unit.Restore(FastQualityWithFacet(
      unit.wrenches(), unit.Scale(options), nullptr, width > 0.0 ? &facets : nullptr));
  near->normals = std::move(facets.normals);
  near->offsets.resize(facets.offsets.size());
  for (std::size_t f = 0; f < facets.offsets.size(); ++f) {
    near->offsets[f] = std::ldexp(facets.offsets[f], unit.exponent());
  }
  return r;
}

}  // namespace trigrasp::internal
