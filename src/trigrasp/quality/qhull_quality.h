#pragma once

#include <Eigen/Core>

#include "trigrasp/quality/quality.h"

namespace trigrasp {

// The affine rank of the columns of W (6 by N): the number of singular values of the centred
// columns above relative_tolerance times the largest one (0 when all columns coincide).
int AffineRank(const Wrenches& W, double relative_tolerance = 1e-9);

// The reference evaluator, L1 metric on the columns of W as given (EvaluateQuality enumerates
// the Minkowski sum for kLinf before calling it). The full hull is built with reentrant qhull,
// one qhull state per call, so it may be called from many threads at once.
//   - rank < 6: no hull is built; Q = 0 when MinNormPoint finds the origin in conv(W), else
//     minus its distance; no facet is returned; degeneracy says "lower-dimensional hull (rank r)".
//   - otherwise every facet normal u_f of the hull gets the exact support h_f = max_i u_f . w_i of
//     the input (not qhull's offset, which refers to joggled points after 'QJ'). When every
//     h_f > 0 the origin is interior and Q = min_f h_f, with that facet returned (u . w <= Q on the
//     hull). When some h_f < 0 the origin is outside: Q = -MinNormPoint distance and the facet is
//     the separating plane through the nearest point x*, u = -x*/|x*|, offset max_i u . w_i
//     (u . w <= offset; it equals Q to within 1e-12 max_i |w_i|).
//   - |Q| at most 1e-12 max_i |w_i| is the boundary: Q = 0 (the facet is still returned).
// options are ignored: the columns are L1 points whatever options.metric says, and the cutoff is
// not used (the result is always exact). Throws InputError, in the words of EvaluateQuality
// (quality.h), for N = 0 or a non-finite entry; std::runtime_error with qhull's message if every
// qhull attempt fails.
QualityResult QhullQuality(const Wrenches& W, const QualityOptions& options = {});

}  // namespace trigrasp
