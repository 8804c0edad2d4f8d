#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/grasp/metric.h"

namespace trigrasp {

// The most wrenches one evaluation takes: the fast evaluator's polytope packs vertex ids in 16
// bits and stops at 400000 facets, which 600 contacts of 8 edges on a sphere nearly reach.
inline constexpr long kMaxWrenches = 4096;

enum class Evaluator {
  kFast,   // exact support-function search (Wolfe outside, expanding polytope inside); default
  kQhull,  // reference: the full hull with reentrant qhull
};

const char* EvaluatorName(Evaluator evaluator);  // "fast", "qhull"
// Parse a name; throw InputError naming the bad value and the accepted ones.
Evaluator ParseEvaluator(const std::string& name);

struct QualityOptions {
  Metric metric = Metric::kL1;
  Evaluator evaluator = Evaluator::kFast;
  // kLinf only: the wrenches come in consecutive groups of this many columns, one group a contact.
  int group_size = 8;
  // kLinf with the qhull reference only (the fast evaluator enumerates only when it falls back):
  // refuse (InputError) when the Minkowski sum would have more points than this. qhull takes about
  // 2 minutes on the 8^4 = 4096 points of 4 contacts x 8 edges; the 6^4 = 1296 of 4 contacts x 6
  // edges take 2.8 s and 1.2 GB, the default, within a 2 GB bound.
  long max_linf_points = 1296;
  // kL1 with the qhull reference (or a fast evaluation that fell back): refuse (InputError) more
  // wrenches than this. A full 6-D hull of N points has O(N^3) facets; 512 points in general
  // position take about 0.6 GB and 2.4 s, 1024 take 3.6 GB.
  long max_hull_points = 512;
  // When finite, the evaluator may stop as soon as it has proved Q < cutoff; it then returns
  // below_cutoff = true and q is an upper bound (< cutoff), not the exact value. When Q >= cutoff
  // the result is exactly what it would be without a cutoff.
  double cutoff = -std::numeric_limits<double>::infinity();
};

// Whether the evaluator asked for gave the answer.
enum class QualityFallback {
  kNone,       // it did, on its first path
  kRestarted,  // the fast evaluator met a degeneracy on its first path and answered on another,
               // started from a coordinate direction (exactly; evaluator kFast, degeneracy says
               // what was met and where it restarted)
  kQhull,      // the fast evaluator met a degeneracy on every path and the qhull reference
               // answered (exactly; evaluator says kQhull, degeneracy says what was met)
};

struct QualityResult {
  // Ferrari-Canny Q (docs/design.md, "Definitions"): the radius of the largest origin-centred ball
  // inside the hull when the origin is interior; minus the distance from the origin to the hull
  // otherwise; 0 on the boundary or for a lower-dimensional hull containing the origin.
  double q = std::numeric_limits<double>::quiet_NaN();
  bool force_closure = false;              // q > 0
  bool below_cutoff = false;               // see QualityOptions::cutoff
  Evaluator evaluator = Evaluator::kFast;  // the one that answered
  QualityFallback fallback = QualityFallback::kNone;
  // The facet nearest the origin (interior case) or the separating plane through the nearest
  // point (exterior case): unit normal u and offset d, with u . w <= d on the hull. Valid when
  // has_facet; not set for below_cutoff results or lower-dimensional hulls.
  bool has_facet = false;
  Wrench facet_normal = Wrench::Zero();
  double facet_offset = 0.0;
  // Empty, or what was met: e.g. "lower-dimensional hull (rank 5)", "qhull retried with QJ",
  // "fast evaluator restarted from -e2 (horizon is not a closed ridge cycle)",
  // "fast evaluator fell back to qhull (horizon is not a closed ridge cycle)".
  std::string degeneracy;
  // Facets built (qhull) or polytope facets created (fast; on every path after a restart).
  int facets = 0;
  // Support queries (fast; on every path after a restart) / qhull attempts; their sum after a
  // fallback.
  int iterations = 0;

  // One line: Q and how it ended, the evaluator and its counts, then the degeneracy if any, e.g.
  //   "q 0.408248 (force closure), fast, 18 support queries, 95 facets"
  //   "q <= -0.0123 (below the cutoff), fast, 3 support queries, 0 facets"
  //   "q 0 (not in force closure), qhull, 0 qhull attempts, 0 facets; lower-dimensional hull
  //    (rank 5)"
  // after a restart "..., fast (restarted), 40 support queries, ...", and after a fallback
  // "..., qhull (fallback), 15 support queries and qhull attempts, ...".
  std::string BriefReport() const;
};

// Q of the wrenches W (6 by N) by options.evaluator. Throws InputError when
//   N = 0:                            "no wrenches (N = 0)"
//   an entry is NaN or infinite:      "wrench I entry K is not finite"
//   kLinf, group_size < 1:            "group_size must be at least 1, got G"
//   kLinf, N % group_size != 0:       "the L-infinity metric needs whole contacts: N wrenches are
//                                      not a multiple of group_size G"
//   more than kMaxWrenches wrenches: "at most 4096 wrenches (e.g. 512 contacts of 8 cone edges),
//                                      got N"
//   kLinf, kQhull, more than max_linf_points Minkowski points:
//                                     "the L-infinity metric would enumerate M^n Minkowski points,
//                                      more than max_linf_points = L"
//   kL1, kQhull, more than max_hull_points wrenches:
//                                     "the qhull reference takes at most max_hull_points = P
//                                      wrenches, got N"
//   kFast, a degeneracy on every path (fast_quality.h) and one of the two refusals above:
//                                     "the fast evaluator met a degeneracy on every path (WHAT)
//                                      and its qhull fallback refuses: " and the refusal
// and std::runtime_error with qhull's message if every qhull attempt fails (qhull_quality.h).
// Q is exact and scale-equivariant over the whole finite range: Q(s W) = s Q(W) to rounding for
// any s that keeps W finite, exactly for a power of two (the input is scaled by one first).
QualityResult EvaluateQuality(const Wrenches& W, const QualityOptions& options = {});

}  // namespace trigrasp
