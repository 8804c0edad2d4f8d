#include "trigrasp/mesh/internal/edge_table.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include "trigrasp/check.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp::internal {
namespace {

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

void Union(std::vector<int>& parent, int a, int b) {
  a = Find(parent, a);
  b = Find(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

}  // namespace

EdgeTable BuildEdgeTable(const Eigen::MatrixX3i& F, int num_vertices) {
  const int nf = static_cast<int>(F.rows());
  EdgeTable out;
  out.neighbours = Eigen::MatrixX3i::Constant(nf, 3, kNoFace);
  // Half-edge h = 3 f + e runs from F(f, e) to F(f, (e + 1) % 3); bucket it by its lower end.
  auto from = [&](int h) { return F(h / 3, h % 3); };
  auto to = [&](int h) { return F(h / 3, (h % 3 + 1) % 3); };
  std::vector<int> start(static_cast<std::size_t>(num_vertices) + 1, 0);
  for (int h = 0; h < 3 * nf; ++h) ++start[std::min(from(h), to(h)) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> order(3 * static_cast<std::size_t>(nf));
  {
    std::vector<int> next(start.begin(), start.end() - 1);
    for (int h = 0; h < 3 * nf; ++h) order[next[std::min(from(h), to(h))]++] = h;
  }
  auto upper = [&](int h) { return std::max(from(h), to(h)); };
  for (int v = 0; v < num_vertices; ++v) {
    const auto begin = order.begin() + start[v], end = order.begin() + start[v + 1];
    // By the upper end, and within an edge by h (the order in which the faces list it).
    std::sort(begin, end, [&](int a, int b) {
      const int ua = upper(a), ub = upper(b);
      return ua < ub || (ua == ub && a < b);
    });
    for (auto run = begin; run != end;) {
      auto stop = run;
      while (stop != end && upper(*stop) == upper(*run)) ++stop;
      const long count = stop - run;
      if (count == 1) {
        ++out.boundary;
      } else if (count == 2) {
        const int a = run[0], b = run[1];
        if ((from(a) < to(a)) == (from(b) < to(b))) out.consistent = false;
        out.neighbours(a / 3, a % 3) = b / 3;
        out.neighbours(b / 3, b % 3) = a / 3;
      } else {
        if (out.non_manifold++ == 0) out.example = {v, upper(*run)};
        out.non_manifold_edges.emplace_back(v, upper(*run));
      }
      run = stop;
    }
  }
  return out;
}

int CountNonManifoldVertices(const Eigen::MatrixX3i& F, const EdgeTable& edges, int num_vertices) {
  TRIGRASP_CHECK(edges.non_manifold == 0, "fans are counted on manifold edges only");
  const int nf = static_cast<int>(F.rows());
  // Corner 3 f + k is vertex F(f, k) in face f; the corners of one vertex in faces across an edge
  // belong to one fan.
  std::vector<int> parent(3 * static_cast<std::size_t>(nf));
  std::iota(parent.begin(), parent.end(), 0);
  auto corner = [&](int f, int v) {
    for (int k = 0; k < 3; ++k)
      if (F(f, k) == v) return 3 * f + k;
    TRIGRASP_CHECK(false, "a face across an edge holds both of its ends");
    return -1;
  };
  for (int f = 0; f < nf; ++f) {
    for (int e = 0; e < 3; ++e) {
      const int g = edges.neighbours(f, e);
      if (g == kNoFace || g < f) continue;
      const int a = F(f, e), b = F(f, (e + 1) % 3);
      Union(parent, 3 * f + e, corner(g, a));
      Union(parent, 3 * f + (e + 1) % 3, corner(g, b));
    }
  }
  std::vector<int> fans(static_cast<std::size_t>(num_vertices), 0);
  for (int c = 0; c < 3 * nf; ++c)
    if (Find(parent, c) == c) ++fans[F(c / 3, c % 3)];
  return static_cast<int>(std::count_if(fans.begin(), fans.end(), [](int n) { return n > 1; }));
}

int CountBoundaryLoops(const Eigen::MatrixX3i& F, const EdgeTable& edges, int num_vertices) {
  TRIGRASP_CHECK(edges.non_manifold == 0, "boundary loops are counted on manifold edges only");
  std::vector<int> parent(static_cast<std::size_t>(num_vertices));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> on_boundary(static_cast<std::size_t>(num_vertices), 0);
  for (int f = 0; f < F.rows(); ++f)
    for (int e = 0; e < 3; ++e) {
      if (edges.neighbours(f, e) != kNoFace) continue;
      const int a = F(f, e), b = F(f, (e + 1) % 3);
      on_boundary[a] = on_boundary[b] = 1;
      Union(parent, a, b);
    }
  int loops = 0;
  for (int v = 0; v < num_vertices; ++v) loops += on_boundary[v] && Find(parent, v) == v;
  return loops;
}

std::vector<int> ComponentLabels(const EdgeTable& edges, int* count) {
  const int nf = static_cast<int>(edges.neighbours.rows());
  std::vector<int> parent(static_cast<std::size_t>(nf));
  std::iota(parent.begin(), parent.end(), 0);
  for (int f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e)
      if (edges.neighbours(f, e) != kNoFace) Union(parent, f, edges.neighbours(f, e));
  std::vector<int> label(static_cast<std::size_t>(nf), -1);
  int components = 0;
  for (int f = 0; f < nf; ++f) {
    const int root = Find(parent, f);
    if (label[root] < 0) label[root] = components++;
    label[f] = label[root];
  }
  if (count != nullptr) *count = components;
  return label;
}

int CountComponents(const EdgeTable& edges) {
  int count = 0;
  ComponentLabels(edges, &count);
  return count;
}

}  // namespace trigrasp::internal
