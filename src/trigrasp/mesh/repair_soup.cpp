// Repairing a polygon soup into clean triangles.
#include "trigrasp/mesh/repair_soup.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/internal/edge_table.h"
#include "trigrasp/mesh/internal/mesh_checks.h"
#include "trigrasp/mesh/internal/repair_steps.h"

namespace trigrasp {
namespace {

using Polygon = std::vector<std::size_t>;

// Polygons with more sides than this are fanned instead of ear-clipped (ear clipping is cubic in
// the worst case, and such polygons come from garbage rather than from real meshes).
constexpr std::size_t kMaxEarClipSides = 256;

std::uint64_t Mix(std::uint64_t x) {  // splitmix64's finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint64_t Bits(double x) {
  x += 0.0;  // -0 hashes as 0, which it equals
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

std::string NonFinite(int vertex, double x) {
  return "vertex " + std::to_string(vertex) + " has a non-finite coordinate (" + std::to_string(x) +
         ")";
}

// The reader's guarantees, for a soup from anywhere. A polygon of fewer than 3 corners is refused
// when strict and otherwise skipped by the repair (its indices must still be in range).
void ValidateSoup(const PolygonSoup& soup, bool strict) {
  const long long nv = static_cast<long long>(soup.points.size());
  for (long long v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(soup.points[v][k]))
        throw InputError(NonFinite(static_cast<int>(v), soup.points[v][k]));
  if (soup.starts.empty() || soup.starts.front() != 0 ||
      soup.starts.back() != static_cast<int>(soup.indices.size()))
    throw InputError("the polygon starts do not cover the indices");
  for (int p = 0; p < soup.num_polygons(); ++p) {
    if (soup.polygon_size(p) < 0) throw InputError("the polygon starts decrease");
    if (strict && soup.polygon_size(p) < 3)
      throw InputError("face " + std::to_string(p) + " has " +
                       std::to_string(soup.polygon_size(p)) + " vertices (at least 3 needed)");
    for (int i = 0; i < soup.polygon_size(p); ++i) {
      const int index = soup.polygon(p)[i];
      if (index < 0 || index >= nv)
        throw InputError("face " + std::to_string(p) + " has vertex index " +
                         std::to_string(index) + " out of range (" + std::to_string(nv) +
                         " vertices)");
    }
  }
  if (soup.num_polygons() == 0) throw InputError("no faces");
}

// Triangulates one planar (or nearly planar) simple polygon by ear clipping in the plane of its
// Newell normal; returns triangles of input indices in the polygon's orientation. Falls back to
// a fan when no ear is found (a self-intersecting polygon) or the polygon is huge.
std::vector<std::array<std::size_t, 3>> Triangulate(
    const Polygon& polygon, const std::vector<std::array<double, 3>>& points) {
  const size_t n = polygon.size();
  std::vector<std::array<std::size_t, 3>> out;
  auto fan = [&](const std::vector<std::size_t>& ring) {
    for (size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({ring[0], ring[i], ring[i + 1]});
  };
  if (n == 3) return {{polygon[0], polygon[1], polygon[2]}};
  double nx = 0, ny = 0, nz = 0;
  for (size_t i = 0; i < n; ++i) {
    const std::array<double, 3>& a = points[polygon[i]];
    const std::array<double, 3>& b = points[polygon[(i + 1) % n]];
    nx += (a[1] - b[1]) * (a[2] + b[2]);
    ny += (a[2] - b[2]) * (a[0] + b[0]);
    nz += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double ax = std::abs(nx), ay = std::abs(ny), az = std::abs(nz);
  if (n > kMaxEarClipSides || ax + ay + az == 0.0) {
    fan(polygon);
    return out;
  }
  // Project by dropping the dominant normal axis; the sign keeps the projection counter-clockwise.
  const int drop = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
  const double sign = (drop == 0 ? nx : drop == 1 ? ny : nz) > 0 ? 1.0 : -1.0;
  std::vector<std::array<double, 2>> p2(n);
  for (size_t i = 0; i < n; ++i) {
    const std::array<double, 3>& p = points[polygon[i]];
    if (drop == 0) p2[i] = {p[1], p[2]};
    if (drop == 1) p2[i] = {p[2], p[0]};
    if (drop == 2) p2[i] = {p[0], p[1]};
  }
  auto cross = [&](size_t a, size_t b, size_t c) {
    return sign * ((p2[b][0] - p2[a][0]) * (p2[c][1] - p2[a][1]) -
                   (p2[b][1] - p2[a][1]) * (p2[c][0] - p2[a][0]));
  };
  std::vector<size_t> ring(n);
  for (size_t i = 0; i < n; ++i) ring[i] = i;
  while (ring.size() > 3) {
    bool clipped = false;
    for (size_t i = 0; i < ring.size() && !clipped; ++i) {
      const size_t a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i],
                   c = ring[(i + 1) % ring.size()];
      if (cross(a, b, c) <= 0.0) continue;
      bool empty = true;
      for (size_t q : ring) {
        if (q == a || q == b || q == c) continue;
        if (cross(a, b, q) >= 0.0 && cross(b, c, q) >= 0.0 && cross(c, a, q) >= 0.0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({polygon[a], polygon[b], polygon[c]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) {
      std::vector<std::size_t> rest;
      for (size_t q : ring) rest.push_back(polygon[q]);
      fan(rest);
      return out;
    }
  }
  out.push_back({polygon[ring[0]], polygon[ring[1]], polygon[ring[2]]});
  return out;
}

// Of the repeated triangles (RepeatedTriangles), those that make up the wall between two solids
// glued there: a patch of repeated triangles, joined across edges that only they are on (two of
// them), whose every other edge is on exactly two faces listed once (one of each solid). Keeping
// one copy would leave those rim edges on three faces; dropping every copy leaves them on two.
// A surface written twice over has no such rim and is not a wall. Returns, per triangle, whether
// it is the first (kept) copy of a wall's triangle.
std::vector<char> InnerWalls(const std::vector<std::array<int, 3>>& triangles,
                             const std::vector<char>& repeated) {
  const auto key = [&](std::size_t t) {
    std::array<int, 3> k = triangles[t];
    std::sort(k.begin(), k.end());
    return k;
  };
  std::map<std::array<int, 3>, int> first;  // the repeated keys, and their first triangle
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (repeated[t]) first[key(t)] = -1;
  if (first.empty()) return {};
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (repeated[t]) continue;
    const auto it = first.find(key(t));
    if (it != first.end()) it->second = static_cast<int>(t);
  }
  // The edges of those: the distinct triangles on each, listed once and repeated.
  struct Faces {
    int once = 0;
    std::vector<int> repeated;  // first copies
  };
  std::map<std::pair<int, int>, Faces> faces_on;
  const auto edge = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  for (const auto& [k, t] : first)
    for (int e = 0; e < 3; ++e) faces_on[edge(k[e], k[(e + 1) % 3])] = Faces{};
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (repeated[t]) continue;  // the first copy stands for all of them
    const bool once = first.count(key(t)) == 0;
    for (int e = 0; e < 3; ++e) {
      const auto it = faces_on.find(edge(triangles[t][e], triangles[t][(e + 1) % 3]));
      if (it == faces_on.end()) continue;
      if (once)
        ++it->second.once;
      else
        it->second.repeated.push_back(static_cast<int>(t));
    }
  }
  // Patches: union-find over the first copies, across inner edges.
  std::map<int, int> parent;
  for (const auto& [k, t] : first) parent[t] = t;
  const auto find = [&](int t) {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  };
  std::map<int, bool> wall;  // per patch root: a wall so far; and whether it has a rim
  std::map<int, bool> rim;
  for (const auto& [e, f] : faces_on)
    if (f.once == 0 && f.repeated.size() == 2) {
      const int a = find(f.repeated[0]), b = find(f.repeated[1]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  for (const auto& [k, t] : first) {
    const int root = find(t);
    if (!wall.count(root)) wall[root] = true;
    for (int e = 0; e < 3; ++e) {
      const Faces& f = faces_on[edge(k[e], k[(e + 1) % 3])];
      const bool inner = f.once == 0 && f.repeated.size() == 2;
      const bool rim_edge = f.once == 2 && f.repeated.size() == 1;
      if (rim_edge) rim[root] = true;
      if (!inner && !rim_edge) wall[root] = false;
    }
  }
  std::vector<char> out(triangles.size(), 0);
  for (const auto& [k, t] : first) {
    const int root = find(t);
    out[t] = wall[root] && rim.count(root) > 0;
  }
  return out;
}

}  // namespace

namespace internal {

// Which triangles repeat an earlier one's three vertices (in any order): the triangles are
// bucketed by their smallest vertex (a counting sort), and compared within a bucket.
std::vector<char> RepeatedTriangles(const std::vector<std::array<int, 3>>& triangles,
                                    std::size_t num_points) {
  std::vector<int> start(num_points + 1, 0);
  std::vector<std::array<int, 3>> keys(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    keys[t] = triangles[t];
    std::sort(keys[t].begin(), keys[t].end());
    ++start[keys[t][0] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> order(triangles.size());
  {
    std::vector<int> next(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < triangles.size(); ++t)
      order[next[keys[t][0]]++] = static_cast<int>(t);
  }
  std::vector<char> repeated(triangles.size(), 0);
  for (std::size_t v = 0; v < num_points; ++v) {
    const auto begin = order.begin() + start[v], end = order.begin() + start[v + 1];
    if (end - begin > 16) {
      // A large fan: sorted by key, then by index, the first of equal keys is the one kept.
      std::sort(begin, end,
                [&](int a, int b) { return keys[a] < keys[b] || (keys[a] == keys[b] && a < b); });
      for (auto i = begin + 1; i < end; ++i)
        if (keys[*i] == keys[*(i - 1)]) repeated[*i] = 1;
      continue;
    }
    // Within a bucket the triangles come in increasing order, so the first of equal keys is kept.
    for (auto i = begin; i < end; ++i)
      for (auto j = begin; j < i && !repeated[*i]; ++j)
        if (!repeated[*j] && keys[*j] == keys[*i]) repeated[*i] = 1;
  }
  return repeated;
}

PointMerger::PointMerger(std::size_t expected) {
  std::size_t capacity = 16;
  while (capacity < 2 * expected) capacity <<= 1;
  points_.reserve(expected);
  slots_.assign(capacity, -1);
}

int PointMerger::Add(const std::array<double, 3>& p) {
  if (2 * (points_.size() + 1) > slots_.size()) Rehash(2 * slots_.size());
  const std::size_t mask = slots_.size() - 1;
  const std::uint64_t hash = Bits(p[0]) ^ Mix(Bits(p[1]) ^ Mix(Bits(p[2])));
  for (std::size_t h = Mix(hash) & mask;; h = (h + 1) & mask) {
    if (slots_[h] < 0) {
      slots_[h] = static_cast<int>(points_.size());
      points_.push_back(p);
      return slots_[h];
    }
    const auto& q = points_[slots_[h]];
    if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) return slots_[h];
  }
}

void PointMerger::Rehash(std::size_t capacity) {
  slots_.assign(capacity, -1);
  const std::size_t mask = capacity - 1;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const auto& p = points_[i];
    const std::uint64_t hash = Bits(p[0]) ^ Mix(Bits(p[1]) ^ Mix(Bits(p[2])));
    std::size_t h = Mix(hash) & mask;
    while (slots_[h] >= 0) h = (h + 1) & mask;
    slots_[h] = static_cast<int>(i);
  }
}

std::vector<std::array<double, 3>> PointMerger::TakePoints() {
  std::vector<std::array<double, 3>> out = std::move(points_);
  points_.clear();
  slots_.assign(16, -1);
  return out;
}

std::vector<int> MergeIdenticalPoints(const std::vector<std::array<double, 3>>& points,
                                      std::vector<std::array<double, 3>>* unique) {
  PointMerger merger(points.size());
  std::vector<int> remap(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) remap[i] = merger.Add(points[i]);
  *unique = merger.TakePoints();
  return remap;
}

}  // namespace internal

bool LoadOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  why.precision(17);
  if (!(merge_tolerance >= 0.0 && merge_tolerance <= 1e-3))
    why << "merge_tolerance must be in [0, 0.001] (relative to the largest coordinate), got "
        << merge_tolerance;
  else if (!(max_hole_perimeter > 0.0) || std::isnan(max_hole_perimeter))
    why << "max_hole_perimeter must be > 0 (relative to the bounding box's diagonal), got "
        << max_hole_perimeter;
  else if (!(scale > 0.0) || !std::isfinite(scale))
    why << "scale must be finite and > 0, got " << scale;
  if (why.tellp() == 0) return true;
  if (error != nullptr) *error = why.str();
  return false;
}

CleanTriangles RepairPolygonSoup(const PolygonSoup& soup, const std::vector<int>& patch_ids,
                                 const LoadOptions& options) {
  {
    std::string why;
    if (!options.IsValid(&why)) throw InputError(why);
  }
  ValidateSoup(soup, options.strict);
  const int num_polygons = soup.num_polygons();
  if (!patch_ids.empty() && patch_ids.size() != static_cast<std::size_t>(num_polygons))
    throw InputError(std::to_string(patch_ids.size()) + " patch ids for " +
                     std::to_string(num_polygons) + " polygons");
  MeshDiagnostics diagnostics;
  diagnostics.input_vertices = static_cast<int>(soup.points.size());
  diagnostics.input_polygons = num_polygons;
  diagnostics.line_elements_ignored = soup.line_elements_ignored;
  diagnostics.point_elements_ignored = soup.point_elements_ignored;

  // 1. Merge points with identical coordinates (a mesh saved per patch repeats its seams).
  std::vector<std::array<double, 3>> unique_points;
  const std::vector<int> remap = internal::MergeIdenticalPoints(soup.points, &unique_points);
  diagnostics.duplicate_vertices_merged =
      static_cast<int>(soup.points.size() - unique_points.size());
  // 2. Remove repeated corners; a polygon left with fewer than 3 corners is degenerate.
  // 3. Triangulate.
  std::vector<std::array<int, 3>> triangles;
  triangles.reserve(soup.indices.size() / 3);
  std::vector<int> source;
  source.reserve(soup.indices.size() / 3);
  std::vector<std::size_t> corners;
  for (int p = 0; p < num_polygons; ++p) {
    if (soup.polygon_size(p) < 3) {
      ++diagnostics.faces_skipped_short;
      continue;
    }
    corners.clear();
    for (int i = 0; i < soup.polygon_size(p); ++i) {
      const std::size_t v = static_cast<std::size_t>(remap[soup.polygon(p)[i]]);
      if (corners.empty() || corners.back() != v) corners.push_back(v);
    }
    while (corners.size() > 1 && corners.front() == corners.back()) corners.pop_back();
    std::size_t distinct = corners.size();
    if (corners.size() == 3) {
      distinct = (corners[0] == corners[1] || corners[1] == corners[2] || corners[0] == corners[2])
                     ? 2
                     : 3;
    } else if (corners.size() > 3) {
      std::vector<std::size_t> sorted = corners;
      std::sort(sorted.begin(), sorted.end());
      distinct =
          static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    }
    if (distinct < 3) {
      ++diagnostics.degenerate_faces_dropped;
      continue;
    }
    if (corners.size() == 3) {
      triangles.push_back({static_cast<int>(corners[0]), static_cast<int>(corners[1]),
                           static_cast<int>(corners[2])});
      source.push_back(p);
      continue;
    }
    ++diagnostics.polygons_triangulated;
    for (const auto& t : Triangulate(corners, unique_points)) {
      triangles.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
      source.push_back(p);
    }
  }
  // 4. Drop repeated triangles (the same three vertices), keeping the first; unless strict, a
  // repeated triangle that is the wall between two solids glued there goes with all its copies.
  {
    const std::vector<char> repeated = internal::RepeatedTriangles(triangles, unique_points.size());
    const std::vector<char> wall =
        options.strict ? std::vector<char>() : InnerWalls(triangles, repeated);
    std::size_t kept = 0;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      if (repeated[t]) {
        ++diagnostics.duplicate_faces_dropped;
        continue;
      }
      if (!wall.empty() && wall[t]) {
        ++diagnostics.inner_faces_dropped;
        continue;
      }
      triangles[kept] = triangles[t];
      source[kept] = source[t];
      ++kept;
    }
    triangles.resize(kept);
    source.resize(kept);
  }
  if (triangles.empty() && diagnostics.faces_skipped_short == num_polygons)
    throw InputError("no faces (all " + std::to_string(num_polygons) +
                     " faces have fewer than 3 vertices)");
  if (triangles.empty()) throw InputError("no faces (all polygons are degenerate)");
  // 5. Drop vertices no face uses, keeping the order of the others.
  std::vector<int> new_index(unique_points.size(), -1);
  for (const auto& t : triangles)
    for (const int v : t) new_index[v] = 0;
  int used = 0;
  for (int& index : new_index)
    if (index == 0) index = used++;
  CleanTriangles out;
  out.V.resize(used, 3);
  for (size_t v = 0; v < unique_points.size(); ++v)
    if (new_index[v] >= 0)
      out.V.row(new_index[v]) << unique_points[v][0], unique_points[v][1], unique_points[v][2];
  out.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) out.F(f, k) = new_index[triangles[f][k]];
  if (!patch_ids.empty()) {
    out.patch_ids.resize(source.size());
    for (size_t f = 0; f < source.size(); ++f) out.patch_ids[f] = patch_ids[source[f]];
  }
  out.source_polygon = std::move(source);
  out.diagnostics = diagnostics;
  return internal::RepairTrianglesOf(std::move(out), options);
}

}  // namespace trigrasp
