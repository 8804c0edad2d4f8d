#pragma once

// The fast evaluator's second stage (fast_quality.h), when the origin is inside the hull: an
// expanding polytope grows from a full simplex of support points towards the hull's facet nearest
// the origin. Every polytope facet's offset is a lower bound on the distance of the polytope's
// boundary from the origin, and the support value in its normal an upper bound on Q; the search
// ends when they agree at the nearest facet. Internal: no input checks.

#include <array>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/internal/support.h"
#include "trigrasp/quality/internal/support_min_norm_point.h"

namespace trigrasp::internal {

struct PolytopeResult {
  enum class End {
    kNearestFacet,  // normal and offset: the hull's facet nearest the origin (offset = Q)
    kBelowCutoff,   // a support value proved Q < cutoff: bound is that upper bound
    kFailed,        // a degeneracy the search cannot resolve; failure says which
  };
  End end = End::kFailed;
  Wrench normal = Wrench::Zero();  // unit, outward, solved from the facet's six vertices
  double offset = 0.0;             // normal . w on the facet
  double bound = 0.0;
  // kNearestFacet: support.ColumnOf each of the facet's six vertices (-1 for kLinf).
  std::array<int, 6> columns = {-1, -1, -1, -1, -1, -1};
  int queries = 0;  // support queries made
  int facets = 0;   // polytope facets created
  const char* failure = "";
};

// The hull's facets near the nearest one, for a caller that models Q as the least of several
// facets' offsets (PolishGrasp): after the nearest facet, the search goes on through the
// polytope's facets of offset up to Q + width, nearest first, and keeps each one a support query
// certifies as lying on the hull (its support value equals its offset), up to max_count of them,
// sorted by offset (the nearest facet first); the polytope's pieces of one hull facet are kept
// once. Each hull facet within the width whose plane's nearest point lies on the facet is among
// them (when fewer than max_count are); a facet seen only past its boundary may be missed.
struct NearFacets {
  double width = 0.0;
  int max_count = 64;
  std::vector<Wrench> normals;  // unit, outward
  std::vector<double> offsets;
};

// support: L1Support or LinfSupport (support.h). simplex: 7 affinely independent support points
// with the origin in their hull (SupportMinNormPoint's kFullSimplex). scale > 0: the largest norm
// of a hull point, which the tolerances are relative to. cutoff: end with kBelowCutoff as soon as
// a support value proves Q < cutoff. near: when not null and the search ends at the nearest
// facet, the facets near it (above; it is cleared first). Uses per-thread buffers, so it allocates
// only while they grow; safe to call from many threads at once.
template <class Support>
PolytopeResult ExpandPolytope(const Support& support, const SupportSimplex& simplex, double scale,
                              double cutoff, NearFacets* near = nullptr);

extern template PolytopeResult ExpandPolytope(const L1Support&, const SupportSimplex&, double,
                                              double, NearFacets*);
extern template PolytopeResult ExpandPolytope(const LinfSupport&, const SupportSimplex&, double,
                                              double, NearFacets*);

}  // namespace trigrasp::internal
