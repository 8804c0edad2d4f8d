#pragma once

// The fast evaluator's tolerances and limits, in one block because its two stages (the
// minimum-norm point on support queries, the expanding polytope) and its driver share them.
// Tolerances are relative to `scale`, the largest norm a hull point can have. The wrench sets are
// degenerate by construction (each contact's cone edges lie on a 2-flat), so every test that
// decides a combinatorial question carries one of these.

namespace trigrasp::internal {

constexpr double kZeroTol = 1e-12;  // |x| below this: the origin is in the hull
constexpr double kGapTol = 1e-13;   // Wolfe: x.x - x.s below this * scale^2: x is optimal,
// provided the distance itself is settled too: |x| + h (|x| minus its lower bound -h) below
// this * scale. The squared test alone lets a distance far below the scale stop early (a point
// at distance 0.5 beside a wrench of norm 9e6 once stopped at 1).
constexpr double kGapDistanceTol = 1e-9;
constexpr double kBaryTol = 1e-12;     // Wolfe: a barycentric weight this small counts as zero
constexpr double kFlatTol = 1e-10;     // hull width below this: lower-dimensional
constexpr double kEpaTol = 1e-10;      // support above a facet by more: a new vertex; else done
constexpr double kResidualTol = 1e-9;  // a facet normal must be this orthogonal to its edges
constexpr double kConeTol = 1e-13;     // spread of a combined normal over its facet's vertices
// An upper bound must be below cutoff - kCutoffMargin to prove Q < cutoff.
constexpr double kCutoffMargin = 1e-12;
constexpr int kMaxWolfeIterations = 1000;
constexpr int kMaxVertices = 4000;  // vertex ids are packed in 12 bits in ridge keys
constexpr int kMaxFacets = 400000;

}  // namespace trigrasp::internal
