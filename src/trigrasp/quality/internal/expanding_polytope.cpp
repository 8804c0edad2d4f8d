// Over 500 lines as one unit: the polytope (facets, adjacency, ridge pairing, planes) and the two
// searches over it share the per-thread workspace and the Polytope class, which nothing else uses.
#include "trigrasp/quality/internal/expanding_polytope.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "trigrasp/quality/internal/fast_tolerances.h"

namespace trigrasp::internal {
namespace {

struct Facet {
  // User-provided and empty, so that growing the facets initialises nothing: every field is
  // written when a facet is made (Start, Cone).
  Facet() {}
  Wrench normal;           // unit, outward
  double offset;           // normal . x on the facet's plane
  double height;           // normal . apex - offset, set when seen
  int neighbour[6];        // across the ridge opposite vertex[i]
  std::int16_t vertex[6];  // ascending (the apex of a new facet is the newest)
  std::int8_t mirror[6];   // the slot of neighbour[i] that points back here
  bool alive;
  bool visible;
  int seen;  // BFS stamp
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
  std::vector<std::pair<double, int>> heap;  // (offset, facet), nearest on top
  // The visible facets and the horizon of the latest FindVisible: the first stack_size and
  // horizon_size entries (the vectors only grow, so that the search writes without a check).
  std::vector<int> stack;
  std::vector<Horizon> horizon;
  int stack_size = 0;
  int horizon_size = 0;
  std::vector<char> planar;  // per new facet of a cone: ConeNormal gave a normal
  std::vector<TableSlot> table;
  std::uint32_t table_stamp = 0;
};

Workspace& ThreadWorkspace() {
  thread_local Workspace workspace;
  return workspace;
}

// [a | b], padded to whole vector registers: a 6 by 6, b the right-hand side in column 6.
using Augmented = Eigen::Matrix<double, 6, 8, Eigen::RowMajor>;

// Solve a x = b ([a | b] in *m, overwritten) by Gaussian elimination with partial pivoting. The
// elimination updates whole rows, the entries left of the pivot too: those are never read again,
// and every entry that is read gets the same operations in the same order as in an entry-by-entry
// elimination, so x is the same to the bit. False when a pivot vanishes.
bool Solve(Augmented* m, double x[6]) {
  Augmented& a = *m;
  for (int c = 0; c < 6; ++c) {
    int p = c;
    for (int r = c + 1; r < 6; ++r) {
      if (std::abs(a(r, c)) > std::abs(a(p, c))) p = r;
    }
    if (!(std::abs(a(p, c)) > 0.0)) return false;
    if (p != c) a.row(p).swap(a.row(c));
    const double inv = 1.0 / a(c, c);
    for (int r = c + 1; r < 6; ++r) {
      const double f = a(r, c) * inv;
      a.row(r) -= f * a.row(c);
    }
  }
  for (int c = 5; c >= 0; --c) {
    double v = a(c, 6);
    for (int k = c + 1; k < 6; ++k) v -= a(c, k) * x[k];
    x[c] = v / a(c, c);
  }
  return true;
}

// The polytope: a simplicial 6-polytope inside the hull around the origin, its vertices and
// facets in the thread's workspace, its facets not yet ruled out in a heap by offset. Counts the
// facets it creates and says why it failed in *out.
class Polytope {
 public:
  // slack: facets up to this beyond the least upper bound on Q are kept in the heap (a search
  // that goes on past the nearest facet, NearFacets, needs them).
  Polytope(double scale, double slack, PolytopeResult* out)
      : scale_(scale), slack_(slack), ws_(ThreadWorkspace()), out_(*out) {}

  // The simplex's 7 vertices and facets, all in the heap.
  bool Start(const SupportSimplex& simplex);
  // The alive facet of least offset, removed from the heap; -1 when the heap is empty.
  int PopNearestAlive();
  // Add `point` (beyond facet `from_facet`): remove the facets it sees, cone it over the horizon.
  bool AddVertex(int from_facet, const Wrench& point);
  // Plane of a facet solved from its six vertices.
  bool MakeFacet(int facet_index);
  // Q <= bound (a support value): facets farther than the least bound never reach the top.
  void BoundQ(double bound) { upper_ = std::min(upper_, bound); }

  const Facet& facet(int index) const { return ws_.facets[index]; }
  const Wrench& vertex(int index) const { return ws_.vertices[index]; }

 private:
  enum class ConeEnd {
    kDone,         // the visible facets replaced by the cone
    kOpenHorizon,  // the horizon is not a closed ridge cycle: nothing changed
    kFailed,       // a degeneracy; out_.failure says which
  };
  void FindVisible(int from_facet, const Wrench& point, double threshold);
  ConeEnd Cone(int apex);
  // The plane of a new facet of the cone, in two steps that the cone runs over all its facets in
  // turn (each loop short, so that the facets' divisions, square roots and dot products overlap):
  // the unit normal from the two old normals at its horizon ridge, then its offset, when that
  // normal is planar on the facet's vertices and outward. False when it is not, and the facet's
  // plane is then solved from its vertices (MakeFacet).
  bool ConeNormal(int facet_index, int visible, int outside);
  bool ConeOffset(int facet_index);
  bool Fail(const char* why) {
    out_.failure = why;
    return false;
  }
  ConeEnd ConeFailed(const char* why) {
    Fail(why);
    return ConeEnd::kFailed;
  }

  const double scale_;
  const double slack_;
  Workspace& ws_;
  PolytopeResult& out_;
  Wrench interior_ = Wrench::Zero();
  double interior_norm_bound_ = 0.0;  // above |n . interior_| for every unit n
  double upper_ = std::numeric_limits<double>::infinity();  // least support value seen
  int stamp_ = 0;
  bool loosened_ = false;  // a visible set was taken at a looser threshold than the first
};

bool Polytope::Start(const SupportSimplex& simplex) {
  ws_.vertices.clear();
  ws_.facets.clear();
  ws_.heap.clear();
  interior_.setZero();
  for (int i = 0; i < 7; ++i) {
    ws_.vertices.push_back(simplex.col(i));
    interior_ += simplex.col(i);
  }
  interior_ /= 7.0;
  interior_norm_bound_ = interior_.norm() * (1.0 + 1e-12);
  for (int i = 0; i < 7; ++i) {
    Facet& f = ws_.facets.emplace_back();
    int w = 0;
    for (int j = 0; j < 7; ++j) {
      if (j == i) continue;
      f.vertex[w] = static_cast<std::int16_t>(j);
      f.neighbour[w] = j;  // the facet opposite vertex j shares every vertex but j
      f.mirror[w] = static_cast<std::int8_t>(i < j ? i : i - 1);  // where i is in facet j
      ++w;
    }
    f.normal.setZero();
    f.offset = 0.0;
    f.height = 0.0;
    f.seen = 0;
    f.alive = true;
    f.visible = false;
    if (!MakeFacet(i)) return Fail("ill-conditioned initial simplex");
    ++out_.facets;
    ws_.heap.emplace_back(ws_.facets[i].offset, i);
  }
  std::make_heap(ws_.heap.begin(), ws_.heap.end(), std::greater<>());
  return true;
}

int Polytope::PopNearestAlive() {
  while (!ws_.heap.empty()) {
    std::pop_heap(ws_.heap.begin(), ws_.heap.end(), std::greater<>());
    const int fi = ws_.heap.back().second;
    ws_.heap.pop_back();
    if (ws_.facets[fi].alive) return fi;
  }
  return -1;
}

// The normal n solves (v_i - v_0) . n = 0 and (centroid - interior) . n = 1, so it points away
// from the interior point.
bool Polytope::MakeFacet(int facet_index) {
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
  Augmented a;
  a.topLeftCorner<5, 6>() = edges;
  a.block<1, 6>(5, 0) = (centroid - interior_).transpose();
  a.rightCols<2>().setZero();
  a(5, 6) = 1.0;
  Wrench n;
  if (!Solve(&a, n.data())) return false;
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
bool Polytope::ConeNormal(int facet_index, int visible, int outside) {
  Facet& f = ws_.facets[facet_index];
  const Facet& fv = ws_.facets[visible];
  const Facet& fo = ws_.facets[outside];
  const Wrench n = fv.height * fo.normal - fo.height * fv.normal;
  const double length = n.norm();
  if (!(length > 0.0 && std::isfinite(length))) return false;
  f.normal = n / length;
  return true;
}

bool Polytope::ConeOffset(int facet_index) {
  Facet& f = ws_.facets[facet_index];
  const Wrench& n = f.normal;
  const Wrench* v = ws_.vertices.data();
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
  // offset > n . interior_, without the dot product when Cauchy-Schwarz already decides it
  // (|n| = 1 to within a few ulps, so the bound carries a margin far above that).
  if (!(hi - lo <= kConeTol * scale_ &&
        (offset > interior_norm_bound_ || offset > n.dot(interior_)))) {
    return false;
  }
  f.offset = offset;
  return true;
}

// The visible set is decided within rounding (a facet the point is above by more than
// `threshold`), so it can fail to be a topological ball: its horizon is then not a closed cycle of
// ridges, and no cone over it closes the boundary. Such a cone is undone and the set taken again
// at the next of these thresholds, in units of kEpaTol * scale: the strict test first (every
// search that never meets this takes exactly the path it always took), then the plain sign, then
// a looser one that lets near-coplanar facets stay. Measured on 51 grasps of the polish whose
// first path failed (30 under kLinf, 21 under kL1, on the paper's meshes): the two retries
// resolved 29 on that path, and restarts from other directions (fast_quality.cpp) all the rest;
// restarts alone left one unresolved. A fourth threshold, 100, resolved 2 more on the first path.
constexpr double kVisibilityThresholds[] = {1.0, 0.0, 10.0};

bool Polytope::AddVertex(int from_facet, const Wrench& point) {
  if (static_cast<int>(ws_.vertices.size()) >= kMaxVertices) {
    return Fail("too many polytope vertices");
  }
  // Once a visible set was loosened, a support point can be one of the polytope's vertices again;
  // adding it twice would let the polytope grow without end.
  if (loosened_ &&
      std::find(ws_.vertices.begin(), ws_.vertices.end(), point) != ws_.vertices.end()) {
    return Fail("support point is already a polytope vertex");
  }
  const int apex = static_cast<int>(ws_.vertices.size());
  ws_.vertices.push_back(point);
  for (const double threshold : kVisibilityThresholds) {
    FindVisible(from_facet, point, threshold * kEpaTol * scale_);
    switch (Cone(apex)) {
      case ConeEnd::kDone:
        if (threshold != kVisibilityThresholds[0]) loosened_ = true;
        return true;
      case ConeEnd::kOpenHorizon:
        break;  // undone: try the next threshold
      case ConeEnd::kFailed:
        return false;
    }
  }
  return Fail("horizon is not a closed ridge cycle");
}

// The facets `point` sees, by breadth-first search from `from_facet` over neighbours (the visible
// set is connected), into ws_.stack, and the horizon: each ridge between a visible and a kept
// facet. `from_facet` is visible whatever the threshold (the point is beyond it).
void Polytope::FindVisible(int from_facet, const Wrench& point, double threshold) {
  const int stamp = ++stamp_;
  Facet* facets = ws_.facets.data();
  // At most every facet is visible and each adds at most 6 horizon ridges; the search writes one
  // entry past each count.
  const std::size_t bound = ws_.facets.size();
  if (ws_.stack.size() <= bound) ws_.stack.resize(2 * bound + 1);
  if (ws_.horizon.size() <= 6 * bound) ws_.horizon.resize(12 * bound + 1);
  int* stack = ws_.stack.data();
  Horizon* horizon = ws_.horizon.data();
  Facet& from = facets[from_facet];
  from.seen = stamp;
  from.visible = true;
  from.height = from.normal.dot(point) - from.offset;
  stack[0] = from_facet;
  int stack_size = 1;
  int horizon_size = 0;
  // Whether a facet is visible is a coin toss for the branch predictor: each entry is written
  // whatever it is, and kept by advancing the count.
  for (int i = 0; i < stack_size; ++i) {
    const int fi = stack[i];
    for (int j = 0; j < 6; ++j) {
      const int gi = facets[fi].neighbour[j];
      Facet& g = facets[gi];
      // A facet met again keeps its height and flag (the same numbers: the same plane and
      // point), which is what recomputing them gives too, so they are computed every time.
      const bool fresh = g.seen != stamp;
      const double height = g.normal.dot(point) - g.offset;
      const bool visible = fresh ? height > threshold : g.visible;
      g.seen = stamp;
      g.height = fresh ? height : g.height;
      g.visible = visible;
      stack[stack_size] = gi;
      stack_size += fresh & visible;
      horizon[horizon_size] = {fi, j, gi};
      horizon_size += !visible;
    }
  }
  ws_.stack_size = stack_size;
  ws_.horizon_size = horizon_size;
}

// Replaces the visible facets (ws_.stack) by the cone of `apex` over the horizon. kOpenHorizon
// leaves the polytope as it was before the call.
Polytope::ConeEnd Polytope::Cone(int apex) {
  std::vector<Facet>& facets = ws_.facets;
  const int made = ws_.horizon_size;
  const Horizon* horizon = ws_.horizon.data();
  if (static_cast<int>(facets.size()) + made > kMaxFacets) {
    return ConeFailed("too many polytope facets");
  }
  // Each new ridge through the apex is shared by exactly two new facets: pair them through an
  // open-addressing table keyed by the ridge's other four vertices, filled as the facets are made,
  // with Fibonacci hashing (the top bits of key * 2^64 / phi, which depend on every bit of the
  // key).
  const std::size_t ridges = 5 * static_cast<std::size_t>(made);
  int bits = 4;
  while ((std::size_t{1} << bits) < 2 * ridges) ++bits;
  const std::size_t size = std::size_t{1} << bits;
  if (ws_.table.size() < size) ws_.table.resize(size);
  if (++ws_.table_stamp == 0) {  // wrapped around: clear the stamps once
    for (TableSlot& slot : ws_.table) slot.stamp = 0;
    ws_.table_stamp = 1;
  }
  const std::uint32_t stamp = ws_.table_stamp;
  TableSlot* table = ws_.table.data();
  std::size_t pairs = 0;
  const int first_new = static_cast<int>(facets.size());
  // The new facets, made in place; `linked` of them point their kept facets back at them so far.
  facets.resize(first_new + made);
  int linked = 0;
  // Undo: the kept facets point back at the visible ones they were adjacent to, and the new
  // facets go. Nothing else has changed yet (the visible facets die, and the new ones enter the
  // heap, only once the cone is closed).
  const auto undo = [&] {
    for (int ni = first_new; ni < first_new + linked; ++ni) {
      const Horizon& h = horizon[ni - first_new];
      Facet& g = facets[h.outside];
      const int back = facets[ni].mirror[5];
      g.neighbour[back] = h.visible;
      g.mirror[back] = static_cast<std::int8_t>(h.slot);
    }
    facets.resize(first_new);
    return ConeEnd::kOpenHorizon;
  };
  for (int i = 0; i < made; ++i) {
    const Horizon& h = horizon[i];
    const int ni = first_new + i;
    Facet& n = facets[ni];
    const Facet& f = facets[h.visible];
    // The visible facet's vertices but the one at h.slot (off the ridge), then the apex.
    for (int j = 0; j < 5; ++j) n.vertex[j] = f.vertex[j < h.slot ? j : j + 1];
    n.vertex[5] = static_cast<std::int16_t>(apex);
    n.seen = 0;
    n.alive = true;
    n.visible = false;
    // The kept facet across the ridge now points at the new facet, through the slot that pointed
    // at the visible one.
    const int back = f.mirror[h.slot];
    Facet& g = facets[h.outside];
    if (g.neighbour[back] != h.visible) return ConeFailed("inconsistent polytope adjacency");
    g.neighbour[back] = ni;
    g.mirror[back] = 5;
    n.neighbour[5] = h.outside;
    n.mirror[5] = static_cast<std::int8_t>(back);
    ++linked;
    // The ridge through the apex opposite vertex t is keyed by the other four of the five ridge
    // vertices, 12 bits each (ids < kMaxVertices <= 4096), ascending.
    const std::uint64_t r0 = n.vertex[0], r1 = n.vertex[1], r2 = n.vertex[2], r3 = n.vertex[3],
                        r4 = n.vertex[4];
    const std::uint64_t tail = (r2 << 24) | (r3 << 12) | r4;  // r2 r3 r4
    const std::uint64_t keys[5] = {
        (r1 << 36) | tail, (r0 << 36) | tail, (r0 << 36) | (r1 << 24) | (r3 << 12) | r4,
        (r0 << 36) | (r1 << 24) | (r2 << 12) | r4, (r0 << 36) | (r1 << 24) | (r2 << 12) | r3};
    for (int t = 0; t < 5; ++t) {
      const std::uint64_t key = keys[t];
      std::size_t slot = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> (64 - bits));
      while (table[slot].stamp == stamp && table[slot].key != key) slot = (slot + 1) & (size - 1);
      TableSlot& entry = table[slot];
      if (entry.stamp != stamp) {
        entry = TableSlot{key, ni, static_cast<std::int16_t>(t), false, stamp};
        continue;
      }
      if (entry.paired) return undo();  // a third facet on one ridge
      entry.paired = true;
      ++pairs;
      Facet& other = facets[entry.facet];
      other.neighbour[entry.slot] = ni;
      other.mirror[entry.slot] = static_cast<std::int8_t>(t);
      n.neighbour[t] = entry.facet;
      n.mirror[t] = static_cast<std::int8_t>(entry.slot);
    }
  }
  if (2 * pairs != ridges) return undo();  // a ridge with one facet
  for (int i = 0; i < ws_.stack_size; ++i) facets[ws_.stack[i]].alive = false;
  std::vector<char>& planar = ws_.planar;
  planar.resize(made);
  for (int i = 0; i < made; ++i) {
    planar[i] = ConeNormal(first_new + i, horizon[i].visible, horizon[i].outside);
  }
  for (int i = 0; i < made; ++i) {
    const int ni = first_new + i;
    if (!(planar[i] && ConeOffset(ni)) && !MakeFacet(ni)) {
      return ConeFailed("ill-conditioned facet");
    }
    ++out_.facets;
  }
  const double tol = kEpaTol * scale_;
  for (int ni = first_new; ni < first_new + made; ++ni) {
    // A facet farther than a known upper bound on Q is never the nearest alive one (the polytope,
    // inside the hull, always has a facet no farther than Q), so it is never popped: leave it out.
    if (facets[ni].offset > upper_ + slack_ + tol) continue;
    ws_.heap.emplace_back(facets[ni].offset, ni);
    std::push_heap(ws_.heap.begin(), ws_.heap.end(), std::greater<>());
  }
  return ConeEnd::kDone;
}

// After the nearest facet (result): the polytope's facets up to near->width farther, nearest first;
// each certified one is kept, the others are expanded as before. A polytope that cannot grow
// further ends the search with what was kept. Every direction is then covered out to the limit,
// so each hull facet within it whose plane's nearest point lies on the facet is kept.
template <class Support>
void FindNearFacets(const Support& support, const PolytopeResult& result, double tol,
                    Polytope* polytope, NearFacets* near, int* queries) {
  const auto keep = [&](const Wrench& normal, double offset) {
    for (const Wrench& n : near->normals) {
      if (n.dot(normal) >= 1.0 - 1e-9) return;  // another piece of a hull facet already kept
    }
    near->normals.push_back(normal);
    near->offsets.push_back(offset);
  };
  keep(result.normal, result.offset);
  const double limit = result.offset + near->width;
  Wrench s;
  for (int fi; static_cast<int>(near->normals.size()) < near->max_count &&
               (fi = polytope->PopNearestAlive()) >= 0;) {
    const Wrench normal = polytope->facet(fi).normal;
    const double offset = polytope->facet(fi).offset;
    if (offset > limit) break;
    ++*queries;
    const double h = support(normal, &s);
    if (h - offset <= tol) {
      keep(normal, offset);
    } else if (!polytope->AddVertex(fi, s)) {
      break;
    }
  }
  // A facet made by a later expansion may be nearer than one popped before it: nearest first.
  std::vector<int> order(near->normals.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin() + 1, order.end(),
                   [&](int a, int b) { return near->offsets[a] < near->offsets[b]; });
  std::vector<Wrench> normals;
  std::vector<double> offsets;
  for (const int i : order) {
    normals.push_back(near->normals[i]);
    offsets.push_back(near->offsets[i]);
  }
  near->normals.swap(normals);
  near->offsets.swap(offsets);
}

}  // namespace

// The nearest facet's offset is a lower bound on Q (the polytope is inside the hull and contains
// the origin), the support value in its normal an upper bound; they meet at a facet of the hull
// nearest the origin.
template <class Support>
PolytopeResult ExpandPolytope(const Support& support, const SupportSimplex& simplex, double scale,
                              double cutoff, NearFacets* near) {
  PolytopeResult result;
  if (near != nullptr) {
    near->normals.clear();
    near->offsets.clear();
  }
  Polytope polytope(scale, near != nullptr ? near->width : 0.0, &result);
  if (!polytope.Start(simplex)) return result;
  const double tol = kEpaTol * scale;
  Wrench s;
  for (int fi; (fi = polytope.PopNearestAlive()) >= 0;) {
    // Copies: adding a vertex may move the facets.
    const Wrench normal = polytope.facet(fi).normal;
    const double offset = polytope.facet(fi).offset;
    ++result.queries;
    const double h = support(normal, &s);
    polytope.BoundQ(h);  // Q <= h(u) for every unit u
    if (h - offset <= tol) {
      // The answer's plane is solved from the facet's vertices, not inherited from its parents,
      // unless the vertices do not fix it: on a degenerate facet (its vertices in a lower-
      // dimensional flat, as at symmetric grasps with contacts on cube corners) the solve can
      // return another plane through them, with another offset (1.0 against 0.6492). The
      // inherited plane is the one the support query certified, so it is kept then.
      if (!polytope.MakeFacet(fi)) {
        result.failure = "ill-conditioned facet";
        return result;
      }
      const Facet& answer = polytope.facet(fi);
      const bool resolved = std::abs(answer.offset - offset) <= tol;
      result.end = PolytopeResult::End::kNearestFacet;
      result.normal = resolved ? answer.normal : normal;
      result.offset = resolved ? answer.offset : offset;
      for (int i = 0; i < 6; ++i)
        result.columns[i] = support.ColumnOf(polytope.vertex(answer.vertex[i]));
      if (near != nullptr) FindNearFacets(support, result, tol, &polytope, near, &result.queries);
      return result;
    }
    if (h < cutoff - kCutoffMargin) {
      result.end = PolytopeResult::End::kBelowCutoff;
      result.bound = h;
      return result;
    }
    if (!polytope.AddVertex(fi, s)) return result;
  }
  result.failure = "empty facet queue";
  return result;
}

template PolytopeResult ExpandPolytope(const L1Support&, const SupportSimplex&, double, double,
                                       NearFacets*);
template PolytopeResult ExpandPolytope(const LinfSupport&, const SupportSimplex&, double, double,
                                       NearFacets*);

}  // namespace trigrasp::internal
