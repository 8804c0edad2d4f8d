#include "trigrasp/quality/fast_quality.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "trigrasp/error.h"
#include "trigrasp/quality/internal/support.h"

namespace trigrasp {
namespace {

using internal::L1Support;
using internal::LinfSupport;

// Tolerances, relative to `scale` (the largest norm a hull point can have). The wrench sets are
// degenerate by construction (each contact's cone edges lie on a 2-flat), so every test that
// decides a combinatorial question carries one of these.
constexpr double kZeroTol = 1e-12;     // |x| below this: the origin is in the hull
constexpr double kGapTol = 1e-13;      // Wolfe: x.x - x.s below this * scale^2: x is optimal
constexpr double kBaryTol = 1e-12;     // Wolfe: a barycentric weight this small counts as zero
constexpr double kFlatTol = 1e-10;     // hull width below this: lower-dimensional
constexpr double kEpaTol = 1e-10;      // support above a facet by more: a new vertex; else done
constexpr double kResidualTol = 1e-9;  // a facet normal must be this orthogonal to its edges
constexpr double kConeTol = 1e-13;     // spread of a combined normal over its facet's vertices
// An upper bound must be below cutoff - kCutoffMargin to prove Q < cutoff.
constexpr double kCutoffMargin = 1e-12;
constexpr int kMaxWolfeIterations = 1000;
constexpr int kMaxVertices = 4000;  // vertex ids are packed in 16 bits in ridge keys
constexpr int kMaxFacets = 400000;

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Corral = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 7>;

struct Facet {
  // User-provided, so that facets.emplace_back() runs only the member initializers below instead
  // of first zeroing the whole object (value-initialization of an aggregate-like class).
  Facet() {}
  Wrench normal = Wrench::Zero();         // unit, outward
  double offset = 0.0;                    // normal . x on the facet's plane
  int vertex[6] = {0, 0, 0, 0, 0, 0};     // ascending (the apex of a new facet is the newest)
  int neighbour[6] = {0, 0, 0, 0, 0, 0};  // across the ridge opposite vertex[i]
  int seen = 0;                           // BFS stamp
  double height = 0.0;                    // normal . apex - offset, set when seen
  bool alive = true;
  bool visible = false;
};

// A slot of the ridge-pairing table: a ridge of a new facet, by its key (the ridge's vertices
// other than the apex), the facet and the facet's slot opposite the ridge. A slot is in use only
// when its stamp is the table's current one, so the table is never cleared.
struct TableSlot {
  std::uint64_t key = 0;
  std::int32_t facet = -1;
  std::int16_t slot = 0;
  bool paired = false;  // the ridge's second facet has been seen
  std::uint32_t stamp = 0;
};

struct Horizon {
  int visible;  // the removed facet
  int slot;     // its slot opposite the vertex not on the ridge
  int outside;  // the kept facet across the ridge
};

// Per-thread buffers, reused by every call so the hot loop does not allocate.
struct Workspace {
  std::vector<Wrench> vertices;
  std::vector<Facet> facets;
  std::vector<std::pair<double, int>> heap;
  std::vector<int> stack;
  std::vector<Horizon> horizon;
  std::vector<TableSlot> table;
  std::uint32_t table_stamp = 0;
};

Workspace& ThreadWorkspace() {
  thread_local Workspace workspace;
  return workspace;
}

// 0 x is 0 unless x is infinite or NaN; unlike allFinite() this has no branch per entry.
bool AllFinite(const Wrenches& W) { return (W.array() * 0.0).sum() == 0.0; }

template <class Support>
class Solver {
 public:
  Solver(const Support& support, double scale, double cutoff)
      : support_(support), scale_(scale), cutoff_(cutoff), ws_(ThreadWorkspace()) {}

  QualityResult Run(const Wrench& start_direction);
  bool failed() const { return failed_; }

 private:
  enum class Status { kDone, kInside, kFailed };

  // Support query with its count and the cutoff test: true when h proves Q < cutoff.
  bool Query(const Wrench& u, Wrench* point, double* value) {
    ++iterations_;
    *value = support_(u, point);
    return *value < cutoff_ - kCutoffMargin;
  }
  QualityResult BelowCutoff(double bound) {
    QualityResult result;
    result.q = bound;
    result.force_closure = false;
    result.below_cutoff = true;
    result.iterations = iterations_;
    result.facets = facets_created_;
    return result;
  }
  QualityResult Fail(const std::string& why) {
    QualityResult result;
    result.q = std::numeric_limits<double>::quiet_NaN();
    result.degeneracy = why;
    failed_ = true;
    result.iterations = iterations_;
    result.facets = facets_created_;
    return result;
  }

  Status Wolfe(const Wrench& start_direction, QualityResult* result);
  bool AffineMinNorm(const Corral& points,
                     Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1>* alpha);
  Status Complete(QualityResult* result);
  Status Expand(QualityResult* result);
  bool MakeFacet(int facet_index);
  bool MakeConeFacet(int facet_index, int visible, int outside);
  bool AddVertex(int from_facet, const Wrench& point, std::string* why);

  const Support support_;
  const double scale_;
  const double cutoff_;
  Workspace& ws_;
  Corral corral_;
  Wrench interior_ = Wrench::Zero();
  int iterations_ = 0;
  int facets_created_ = 0;
  double upper_ = std::numeric_limits<double>::infinity();  // least support value in Expand
  int stamp_ = 0;
  std::string failure_;
  bool failed_ = false;
};

// Least squares min |A beta - b| for a 6 by c matrix A (c <= 6, columns in a[0..c-1]) by
// modified Gram-Schmidt with column pivoting, applied to b alongside, which is backward stable for
// least squares. Columns whose remaining norm is below 6 eps of the first pivot are dependent and
// get weight zero, as in a rank-revealing QR. Unrolled for the sizes of Wolfe's corral: Eigen's
// general QR costs more in bookkeeping than in arithmetic here.
void PivotedLeastSquares(Wrench a[6], int c, Wrench b, double beta[6]) {
  int perm[6];
  double r[6][6];
  double rhs[6];
  double norm2[6];
  for (int j = 0; j < c; ++j) {
    perm[j] = j;
    norm2[j] = a[j].squaredNorm();
  }
  int rank = 0;
  double first = 0.0;
  for (int k = 0; k < c; ++k) {
    int p = k;
    for (int j = k + 1; j < c; ++j) {
      if (norm2[j] > norm2[p]) p = j;
    }
    std::swap(a[k], a[p]);
    std::swap(perm[k], perm[p]);
    std::swap(norm2[k], norm2[p]);
    for (int i = 0; i < k; ++i) std::swap(r[i][k], r[i][p]);
    const double length = a[k].norm();  // recomputed: the running norms only choose the pivot
    if (k == 0) first = length;
    if (!(length > 6.0 * std::numeric_limits<double>::epsilon() * first)) break;
    a[k] /= length;
    r[k][k] = length;
    for (int j = k + 1; j < c; ++j) {
      r[k][j] = a[k].dot(a[j]);
      a[j] -= r[k][j] * a[k];
      norm2[j] = a[j].squaredNorm();
    }
    rhs[k] = a[k].dot(b);
    b -= rhs[k] * a[k];
    rank = k + 1;
  }
  double x[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int k = rank - 1; k >= 0; --k) {
    double v = rhs[k];
    for (int j = k + 1; j < rank; ++j) v -= r[k][j] * x[j];
    x[k] = v / r[k][k];
  }
  for (int k = 0; k < c; ++k) beta[perm[k]] = k < rank ? x[k] : 0.0;
}

// Minimum-norm point of the affine hull of the corral's points: weights alpha, summing to 1.
// Least squares on the edge vectors with a rank-revealing factorisation, which stays accurate when
// the corral is close to affinely dependent (cone edges of one contact are coplanar).
template <class Support>
bool Solver<Support>::AffineMinNorm(const Corral& points,
                                    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1>* alpha) {
  const int k = static_cast<int>(points.cols());
  alpha->resize(k);
  if (k == 1) {
    (*alpha)(0) = 1.0;
    return true;
  }
  Wrench edges[6];
  for (int i = 1; i < k; ++i) edges[i - 1] = points.col(i) - points.col(0);
  double beta[6];
  PivotedLeastSquares(edges, k - 1, -points.col(0), beta);
  double sum = 0.0;
  for (int i = 0; i < k - 1; ++i) {
    if (!std::isfinite(beta[i])) return false;
    (*alpha)(i + 1) = beta[i];
    sum += beta[i];
  }
  (*alpha)(0) = 1.0 - sum;
  return true;
}

// Wolfe's algorithm with support queries: a finite active-set method, exact up to rounding.
template <class Support>
typename Solver<Support>::Status Solver<Support>::Wolfe(const Wrench& start_direction,
                                                        QualityResult* result) {
  Wrench s;
  double h;
  if (Query(start_direction, &s, &h)) {
    *result = BelowCutoff(h);
    return Status::kDone;
  }
  corral_.resize(6, 1);
  corral_.col(0) = s;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1> lambda(1), alpha;
  lambda(0) = 1.0;
  Wrench x = s;
  const double zero = kZeroTol * scale_;
  for (int major = 0; major < kMaxWolfeIterations; ++major) {
    const double norm = x.norm();
    if (norm <= zero || corral_.cols() == 7) return Status::kInside;
    const Wrench u = -x / norm;
    if (Query(u, &s, &h)) {
      *result = BelowCutoff(h);
      return Status::kDone;
    }
    // h = -x.s / |x|: optimal when x.s >= x.x up to rounding.
    if (x.squaredNorm() + h * norm <= kGapTol * scale_ * scale_) {
      result->q = -norm;
      result->force_closure = false;
      result->has_facet = true;
      result->facet_normal = u;
      result->facet_offset = -norm;
      return Status::kDone;
    }
    const int k = static_cast<int>(corral_.cols());
    corral_.conservativeResize(6, k + 1);
    corral_.col(k) = s;
    lambda.conservativeResize(k + 1);
    lambda(k) = 0.0;
    for (int minor = 0; minor <= 7; ++minor) {
      if (!AffineMinNorm(corral_, &alpha)) {
        failure_ = "singular corral";
        return Status::kFailed;
      }
      if (alpha.minCoeff() > kBaryTol) {
        lambda = alpha;
        break;
      }
      // Step from lambda towards alpha until a weight reaches zero; drop the zero weights.
      double theta = 1.0;
      for (int i = 0; i < alpha.size(); ++i) {
        if (alpha(i) <= kBaryTol && lambda(i) - alpha(i) > 0.0) {
          theta = std::min(theta, lambda(i) / (lambda(i) - alpha(i)));
        }
      }
      lambda = lambda + theta * (alpha - lambda);
      int write = 0;
      Eigen::Index drop = 0;
      lambda.minCoeff(&drop);
      for (int i = 0; i < lambda.size(); ++i) {
        if (i == drop || lambda(i) <= kBaryTol) continue;
        corral_.col(write) = corral_.col(i);
        lambda(write) = lambda(i);
        ++write;
      }
      corral_.conservativeResize(6, write);
      lambda.conservativeResize(write);
      lambda /= lambda.sum();
    }
    x = corral_ * lambda;
  }
  failure_ = "minimum-norm point did not terminate";
  return Status::kFailed;
}

// The origin is in the hull of the corral: add support points orthogonal to its affine span
// until it is a full-dimensional simplex, or find the hull flat in some direction.
template <class Support>
typename Solver<Support>::Status Solver<Support>::Complete(QualityResult* result) {
  while (corral_.cols() < 7) {
    const int k = static_cast<int>(corral_.cols());
    Wrench v;
    if (k == 1) {
      v = Wrench::UnitX();
    } else {
      Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> edges(6, k - 1);
      for (int i = 1; i < k; ++i) edges.col(i - 1) = corral_.col(i) - corral_.col(0);
      Eigen::HouseholderQR<Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>> qr(edges);
      const Matrix6 q = qr.householderQ();
      v = q.col(k - 1);
    }
    Wrench plus, minus;
    double h_plus, h_minus;
    if (Query(v, &plus, &h_plus)) {
      *result = BelowCutoff(h_plus);
      return Status::kDone;
    }
    if (Query(-v, &minus, &h_minus)) {
      *result = BelowCutoff(h_minus);
      return Status::kDone;
    }
    const double base = v.dot(corral_.col(0));
    const double up = h_plus - base;
    const double down = h_minus + base;
    if (std::max(up, down) <= kFlatTol * scale_) {
      result->q = 0.0;
      result->force_closure = false;
      result->degeneracy = "lower-dimensional hull (rank < 6)";
      return Status::kDone;
    }
    corral_.conservativeResize(6, k + 1);
    corral_.col(k) = up >= down ? plus : minus;
  }
  return Status::kInside;
}

// Solve a x = e_5 by Gaussian elimination with partial pivoting, unrolled for 6 by 6 (the hot
// loop creates hundreds of facets per call). False when a pivot vanishes.
bool SolveForLastUnit(double a[6][6], double x[6]) {
  double b[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  for (int c = 0; c < 6; ++c) {
    int p = c;
    for (int r = c + 1; r < 6; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
    }
    if (!(std::abs(a[p][c]) > 0.0)) return false;
    if (p != c) {
      for (int k = 0; k < 6; ++k) std::swap(a[p][k], a[c][k]);
      std::swap(b[p], b[c]);
    }
    const double inv = 1.0 / a[c][c];
    for (int r = c + 1; r < 6; ++r) {
      const double f = a[r][c] * inv;
      for (int k = c + 1; k < 6; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int c = 5; c >= 0; --c) {
    double v = b[c];
    for (int k = c + 1; k < 6; ++k) v -= a[c][k] * x[k];
    x[c] = v / a[c][c];
  }
  return true;
}

// Plane of facet `facet_index` from its six vertices, oriented away from the interior point: the
// normal n solves (v_i - v_0) . n = 0 and (centroid - interior) . n = 1.
template <class Support>
bool Solver<Support>::MakeFacet(int facet_index) {
  Facet& f = ws_.facets[facet_index];
  const std::vector<Wrench>& v = ws_.vertices;
  const Wrench& v0 = v[f.vertex[0]];
  Wrench centroid = v0;
  Eigen::Matrix<double, 5, 6> edges;
  for (int i = 1; i < 6; ++i) {
    const Wrench& vi = v[f.vertex[i]];
    edges.row(i - 1) = (vi - v0).transpose();
    centroid += vi;
  }
  centroid /= 6.0;
  const Wrench out = centroid - interior_;
  double a[6][6];
  for (int r = 0; r < 5; ++r) {
    for (int k = 0; k < 6; ++k) a[r][k] = edges(r, k);
  }
  for (int k = 0; k < 6; ++k) a[5][k] = out(k);
  Wrench n;
  if (!SolveForLastUnit(a, n.data())) return false;
  const double length = n.norm();
  if (!(length > 0.0) || !std::isfinite(length)) return false;
  n /= length;
  const double residual = (edges * n).cwiseAbs().maxCoeff();
  if (!(residual <= kResidualTol * scale_)) return false;
  f.normal = n;
  f.offset = n.dot(centroid);
  return true;
}

// Plane of a new facet `facet_index`, the cone of the apex (its vertex[5]) over the horizon ridge
// between the removed facet `visible` and the kept facet `outside`. The ridge's directions are
// orthogonal to both old normals, so the new normal is the combination of the two that is also
// orthogonal to apex - ridge: with heights a = n_v . apex - d_v > 0 and b = n_o . apex - d_o,
// n = a n_o - b n_v. Six dot products instead of a 6 by 6 solve; when the result is not planar
// on the facet's vertices to within kConeTol (rounding inherited from the parents) or is not
// oriented outward, the facet is solved from its vertices instead.
template <class Support>
bool Solver<Support>::MakeConeFacet(int facet_index, int visible, int outside) {
  Facet& f = ws_.facets[facet_index];
  const Facet& fv = ws_.facets[visible];
  const Facet& fo = ws_.facets[outside];
  Wrench n = fv.height * fo.normal - fo.height * fv.normal;
  const double length = n.norm();
  if (length > 0.0 && std::isfinite(length)) {
    n /= length;
    const std::vector<Wrench>& v = ws_.vertices;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    double sum = 0.0;
    for (int i = 0; i < 6; ++i) {
      const double d = n.dot(v[f.vertex[i]]);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
      sum += d;
    }
    const double offset = sum / 6.0;
    if (hi - lo <= kConeTol * scale_ && offset > n.dot(interior_)) {
      f.normal = n;
      f.offset = offset;
      return true;
    }
  }
  return MakeFacet(facet_index);
}

// Add `point` (beyond facet `from_facet`): remove the facets it sees, cone it over the horizon.
template <class Support>
bool Solver<Support>::AddVertex(int from_facet, const Wrench& point, std::string* why) {
  if (static_cast<int>(ws_.vertices.size()) >= kMaxVertices) {
    *why = "too many polytope vertices";
    return false;
  }
  const int apex = static_cast<int>(ws_.vertices.size());
  ws_.vertices.push_back(point);
  const double tol = kEpaTol * scale_;
  ++stamp_;
  std::vector<Facet>& facets = ws_.facets;
  ws_.stack.clear();
  ws_.horizon.clear();
  facets[from_facet].seen = stamp_;
  facets[from_facet].visible = true;
  facets[from_facet].height = facets[from_facet].normal.dot(point) - facets[from_facet].offset;
  ws_.stack.push_back(from_facet);
  for (std::size_t i = 0; i < ws_.stack.size(); ++i) {
    const int fi = ws_.stack[i];
    for (int j = 0; j < 6; ++j) {
      const int gi = facets[fi].neighbour[j];
      Facet& g = facets[gi];
      if (g.seen != stamp_) {
        g.seen = stamp_;
        g.height = g.normal.dot(point) - g.offset;
        g.visible = g.height > tol;
        if (g.visible) ws_.stack.push_back(gi);
      }
      if (!g.visible) ws_.horizon.push_back({fi, j, gi});
    }
  }
  if (static_cast<int>(facets.size() + ws_.horizon.size()) > kMaxFacets) {
    *why = "too many polytope facets";
    return false;
  }
  // Each new ridge through the apex is shared by exactly two new facets: pair them through an
  // open-addressing table keyed by the ridge's other four vertices, filled as the facets are made,
  // with Fibonacci hashing (the top bits of key * 2^64 / phi, which depend on every bit of the
  // key).
  const std::size_t ridges = 5 * ws_.horizon.size();
  int bits = 4;
  while ((std::size_t{1} << bits) < 2 * ridges) ++bits;
  const std::size_t size = std::size_t{1} << bits;
  if (ws_.table.size() < size) ws_.table.resize(size);
  if (++ws_.table_stamp == 0) {  // wrapped around: clear the stamps once
    for (TableSlot& slot : ws_.table) slot.stamp = 0;
    ws_.table_stamp = 1;
  }
  const std::uint32_t stamp = ws_.table_stamp;
  std::size_t pairs = 0;
  const int first_new = static_cast<int>(facets.size());
  for (const Horizon& h : ws_.horizon) {
    const int ni = static_cast<int>(facets.size());
    facets.emplace_back();
    Facet& n = facets.back();
    const Facet& f = facets[h.visible];
    int w = 0;
    for (int j = 0; j < 6; ++j) {
      if (j != h.slot) n.vertex[w++] = f.vertex[j];
    }
    n.vertex[5] = apex;
    n.neighbour[5] = h.outside;
    n.seen = 0;
    n.alive = true;
    n.visible = false;
    Facet& g = facets[h.outside];
    int back = -1;
    for (int j = 0; j < 6; ++j) {
      if (g.neighbour[j] == h.visible) back = j;
    }
    if (back < 0) {
      *why = "inconsistent polytope adjacency";
      return false;
    }
    g.neighbour[back] = ni;
    for (int t = 0; t < 5; ++t) {
      int ids[4];
      int c = 0;
      for (int j = 0; j < 5; ++j) {
        if (j != t) ids[c++] = n.vertex[j];
      }
      const std::uint64_t key =
          (static_cast<std::uint64_t>(ids[0]) << 48) | (static_cast<std::uint64_t>(ids[1]) << 32) |
          (static_cast<std::uint64_t>(ids[2]) << 16) | static_cast<std::uint64_t>(ids[3]);
      std::size_t slot = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> (64 - bits));
      while (ws_.table[slot].stamp == stamp && ws_.table[slot].key != key)
        slot = (slot + 1) & (size - 1);
      TableSlot& entry = ws_.table[slot];
      if (entry.stamp != stamp) {
        entry = TableSlot{key, ni, static_cast<std::int16_t>(t), false, stamp};
        continue;
      }
      if (entry.paired) {
        *why = "horizon is not a closed ridge cycle";
        return false;
      }
      entry.paired = true;
      ++pairs;
      facets[entry.facet].neighbour[entry.slot] = ni;
      facets[ni].neighbour[t] = entry.facet;
    }
  }
  if (2 * pairs != ridges) {
    *why = "horizon is not a closed ridge cycle";
    return false;
  }
  for (const int fi : ws_.stack) facets[fi].alive = false;
  for (std::size_t i = 0; i < ws_.horizon.size(); ++i) {
    const int ni = first_new + static_cast<int>(i);
    if (!MakeConeFacet(ni, ws_.horizon[i].visible, ws_.horizon[i].outside)) {
      *why = "ill-conditioned facet";
      return false;
    }
    ++facets_created_;
    // A facet farther than a known upper bound on Q is never the nearest alive one (the polytope,
    // inside the hull, always has a facet no farther than Q), so it is never popped: leave it out.
    if (facets[ni].offset > upper_ + tol) continue;
    ws_.heap.emplace_back(facets[ni].offset, ni);
    std::push_heap(ws_.heap.begin(), ws_.heap.end(), std::greater<>());
  }
  return true;
}

// Expanding polytope from the full simplex in corral_: the nearest facet's offset is a lower
// bound on Q (the polytope is inside the hull and contains the origin), the support value in its
// normal an upper bound; they meet at a facet of the hull nearest the origin.
template <class Support>
typename Solver<Support>::Status Solver<Support>::Expand(QualityResult* result) {
  ws_.vertices.clear();
  ws_.facets.clear();
  ws_.heap.clear();
  interior_.setZero();
  for (int i = 0; i < 7; ++i) {
    ws_.vertices.push_back(corral_.col(i));
    interior_ += corral_.col(i);
  }
  interior_ /= 7.0;
  for (int i = 0; i < 7; ++i) {
    Facet f;
    int w = 0;
    for (int j = 0; j < 7; ++j) {
      if (j == i) continue;
      f.vertex[w] = j;
      f.neighbour[w] = j;  // the facet opposite vertex j shares every vertex but j
      ++w;
    }
    f.seen = 0;
    f.alive = true;
    f.visible = false;
    ws_.facets.push_back(f);
    if (!MakeFacet(i)) {
      failure_ = "ill-conditioned initial simplex";
      return Status::kFailed;
    }
    ++facets_created_;
    ws_.heap.emplace_back(ws_.facets[i].offset, i);
  }
  std::make_heap(ws_.heap.begin(), ws_.heap.end(), std::greater<>());
  const double tol = kEpaTol * scale_;
  Wrench s;
  double h;
  while (!ws_.heap.empty()) {
    std::pop_heap(ws_.heap.begin(), ws_.heap.end(), std::greater<>());
    const int fi = ws_.heap.back().second;
    ws_.heap.pop_back();
    if (!ws_.facets[fi].alive) continue;
    const Wrench normal = ws_.facets[fi].normal;
    const double offset = ws_.facets[fi].offset;
    ++iterations_;
    h = support_(normal, &s);
    upper_ = std::min(upper_, h);  // Q <= h(u) for every unit u
    if (h - offset <= tol) {
      // The answer's plane is solved from the facet's vertices, not inherited from its parents.
      if (!MakeFacet(fi)) {
        failure_ = "ill-conditioned facet";
        return Status::kFailed;
      }
      const Facet& answer = ws_.facets[fi];
      const double q = std::abs(answer.offset) <= kZeroTol * scale_ ? 0.0 : answer.offset;
      result->q = q;
      result->force_closure = q > 0.0;
      result->has_facet = true;
      result->facet_normal = answer.normal;
      result->facet_offset = answer.offset;
      for (int i = 0; i < 6; ++i) {
        result->facet_columns[i] = support_.ColumnOf(ws_.vertices[answer.vertex[i]]);
      }
      return Status::kDone;
    }
    if (h < cutoff_ - kCutoffMargin) {
      *result = BelowCutoff(h);
      return Status::kDone;
    }
    if (!AddVertex(fi, s, &failure_)) return Status::kFailed;
  }
  failure_ = "empty facet queue";
  return Status::kFailed;
}

template <class Support>
QualityResult Solver<Support>::Run(const Wrench& start_direction) {
  QualityResult result;
  Status status = Wolfe(start_direction, &result);
  if (status == Status::kInside) status = Complete(&result);
  if (status == Status::kInside) status = Expand(&result);
  if (status == Status::kFailed) return Fail(failure_);
  result.evaluator = Evaluator::kFast;
  result.iterations = iterations_;
  result.facets = facets_created_;
  return result;
}

void CheckInput(const Wrenches& W, const QualityOptions& options) {
  if (W.cols() == 0) throw InputError("quality: no wrenches (6 by 0)");
  if (!AllFinite(W)) throw InputError("quality: wrenches have a non-finite entry");
  if (options.metric == Metric::kLinf) {
    if (options.group_size < 1) {
      throw InputError("quality: group_size " + std::to_string(options.group_size) +
                       " is not positive");
    }
    if (W.cols() % options.group_size != 0) {
      throw InputError("quality: " + std::to_string(W.cols()) +
                       " wrenches are not a multiple of group_size " +
                       std::to_string(options.group_size));
    }
  }
}

}  // namespace

QualityResult FastQuality(const Wrenches& W, const QualityOptions& options) {
  CheckInput(W, options);
  // Start Wolfe's search in the direction away from the centroid: a good first point, and when
  // the centroid is far outside, already a separating direction.
  Wrench centroid;
  double scale = 0.0;
  if (options.metric == Metric::kLinf) {
    centroid.setZero();
    for (Eigen::Index g = 0; g < W.cols(); g += options.group_size) {
      centroid += W.middleCols(g, options.group_size).rowwise().mean();
      scale += std::sqrt(W.middleCols(g, options.group_size).colwise().squaredNorm().maxCoeff());
    }
  } else {
    centroid = W.rowwise().mean();
    // The largest norm, with one square root (sqrt is monotone and correctly rounded, so this
    // is the same number as the largest of the norms).
    scale = std::sqrt(W.colwise().squaredNorm().maxCoeff());
  }
  if (scale == 0.0) {
    // Every wrench is zero: a single point at the origin, a lower-dimensional hull containing it.
    QualityResult result;
    result.q = 0.0;
    result.evaluator = Evaluator::kFast;
    result.degeneracy = "lower-dimensional hull (rank 0)";
    return result;
  }
  const double length = centroid.norm();
  const Wrench start = length > kZeroTol * scale ? Wrench(-centroid / length) : Wrench::UnitX();
  const double cutoff = options.cutoff;
  QualityResult result;
  bool failed = false;
  if (options.metric == Metric::kLinf) {
    Solver<LinfSupport> solver(LinfSupport{W, options.group_size}, scale, cutoff);
    result = solver.Run(start);
    failed = solver.failed();
  } else {
    Solver<L1Support> solver(L1Support{W}, scale, cutoff);
    result = solver.Run(start);
    failed = solver.failed();
  }
  if (!failed) return result;
  // The reference answers exactly; the cutoff is not used there, so the result is the same with
  // and without one.
  QualityOptions reference = options;
  reference.evaluator = Evaluator::kQhull;
  QualityResult exact = EvaluateQuality(W, reference);
  exact.degeneracy = "fast evaluator fell back to qhull (" + result.degeneracy + ")" +
                     (exact.degeneracy.empty() ? "" : "; " + exact.degeneracy);
  exact.iterations += result.iterations;
  return exact;
}

}  // namespace trigrasp
