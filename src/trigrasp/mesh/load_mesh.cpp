// Reading the four mesh formats, repairing the polygon soup, and writing OFF/OBJ. Longer than one
// room: reading, repair and writing are to become units of their own with the fast readers (the
// mesh-core issue); until then each format's precheck stands beside its reader.
#include "trigrasp/mesh/load_mesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"

namespace trigrasp {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;

// Polygons with more sides than this are fanned instead of ear-clipped (ear clipping is cubic in
// the worst case, and such polygons come from garbage rather than from real meshes).
constexpr std::size_t kMaxEarClipSides = 256;

// A reason without the path; LoadMesh prefixes "PATH: ".
struct Reason : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// CGAL's readers report some failures on std::cerr; the command line promises one error line,
// so their chatter is swallowed while they run and our own message says what went wrong.
class SilenceCerr {
 public:
  SilenceCerr() : old_(std::cerr.rdbuf(&null_)) {}
  ~SilenceCerr() { std::cerr.rdbuf(old_); }
  SilenceCerr(const SilenceCerr&) = delete;
  SilenceCerr& operator=(const SilenceCerr&) = delete;

 private:
  struct NullBuffer : std::streambuf {
    int overflow(int c) override { return c == EOF ? 0 : c; }
  };
  NullBuffer null_;
  std::streambuf* old_;
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return path.substr(dot);
}

// A token from a possibly binary file, safe to print: at most 24 characters, non-printable
// bytes shown as '?'.
std::string Quote(const std::string& token) {
  std::string out = "'";
  for (size_t i = 0; i < token.size() && i < 24; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += std::isprint(c) ? static_cast<char>(c) : '?';
  }
  if (token.size() > 24) out += "...";
  return out + "'";
}

bool ParseDouble(const std::string& token, double* x) {
  if (token.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *x = std::strtod(token.c_str(), &end);
  return *end == '\0';  // ERANGE gives +-inf or a denormal; the finiteness check reports inf
}

bool ParseInt(const std::string& token, long long* x) {
  if (token.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *x = std::strtoll(token.c_str(), &end, 10);
  return *end == '\0' && errno != ERANGE;
}

struct Line {
  int number;  // 1-based
  std::vector<std::string> tokens;
};

// Non-empty lines with comments ('#' to the end of the line) removed.
std::vector<Line> TokenLines(const std::string& text) {
  std::vector<Line> lines;
  int number = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++number;
    std::string line = text.substr(pos, end - pos);
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream in(line);
    Line l{number, {}};
    std::string token;
    while (in >> token) l.tokens.push_back(token);
    if (!l.tokens.empty()) lines.push_back(std::move(l));
    pos = end + 1;
  }
  return lines;
}

std::string NonFinite(long long vertex, const std::string& token) {
  return "vertex " + std::to_string(vertex) + " has a non-finite coordinate (" + token + ")";
}

std::string OutOfRange(long long face, long long index, long long num_vertices) {
  return "face " + std::to_string(face) + " has vertex index " + std::to_string(index) +
         " out of range (" + std::to_string(num_vertices) + " vertices)";
}

// CGAL's OFF reader accepts a file with fewer faces than its header promises and says nothing
// about why it fails otherwise, so an ASCII OFF is checked here first, line by line.
void PrecheckOff(const std::string& text) {
  const std::vector<Line> lines = TokenLines(text);
  if (lines.empty()) throw Reason("empty file");
  const std::string keyword = lines[0].tokens[0];
  const bool is_off_keyword =
      keyword.size() >= 3 && keyword.compare(keyword.size() - 3, 3, "OFF") == 0;
  if (!is_off_keyword)
    throw Reason("cannot parse OFF: line " + std::to_string(lines[0].number) +
                 ": expected the keyword OFF, got " + Quote(keyword));
  // Binary OFF and the n-dimensional variants are left to CGAL.
  if (keyword.find('4') != std::string::npos || keyword.find('n') != std::string::npos) return;
  std::vector<std::string> counts(lines[0].tokens.begin() + 1, lines[0].tokens.end());
  if (!counts.empty() && counts[0] == "BINARY") return;
  size_t next = 1;
  int counts_line = lines[0].number;
  if (counts.empty()) {
    if (lines.size() < 2) throw Reason("cannot parse OFF: truncated after the keyword");
    counts = lines[1].tokens;
    counts_line = lines[1].number;
    next = 2;
  }
  long long nv = 0, nf = 0;
  if (counts.size() < 2 || !ParseInt(counts[0], &nv) || !ParseInt(counts[1], &nf) || nv < 0 ||
      nf < 0)
    throw Reason("cannot parse OFF: line " + std::to_string(counts_line) +
                 ": expected the vertex and face counts, got " + Quote(counts[0]));
  const long long remaining = static_cast<long long>(lines.size() - next);
  if (nv > remaining)
    throw Reason("cannot parse OFF: truncated: the header promises " + std::to_string(nv) +
                 " vertices, the file has " + std::to_string(remaining) + " more lines");
  for (long long v = 0; v < nv; ++v, ++next) {
    const Line& l = lines[next];
    for (int k = 0; k < 3; ++k) {
      double x = 0.0;
      if (static_cast<int>(l.tokens.size()) <= k || !ParseDouble(l.tokens[k], &x))
        throw Reason("cannot parse OFF: line " + std::to_string(l.number) + ": vertex " +
                     std::to_string(v) + ": expected 3 coordinates, got " +
                     Quote(static_cast<int>(l.tokens.size()) <= k ? "" : l.tokens[k]));
      if (!std::isfinite(x)) throw Reason(NonFinite(v, l.tokens[k]));
    }
  }
  for (long long f = 0; f < nf; ++f, ++next) {
    if (next >= lines.size())
      throw Reason("cannot parse OFF: truncated: the header promises " + std::to_string(nf) +
                   " faces, the file has " + std::to_string(f));
    const Line& l = lines[next];
    long long k = 0;
    if (!ParseInt(l.tokens[0], &k))
      throw Reason("cannot parse OFF: line " + std::to_string(l.number) + ": face " +
                   std::to_string(f) + ": expected a vertex count, got " + Quote(l.tokens[0]));
    if (k < 3)
      throw Reason("cannot parse OFF: line " + std::to_string(l.number) + ": face " +
                   std::to_string(f) + " has " + std::to_string(k) +
                   " vertices (at least 3 needed)");
    if (static_cast<long long>(l.tokens.size()) - 1 < k)
      throw Reason("cannot parse OFF: line " + std::to_string(l.number) + ": face " +
                   std::to_string(f) + " lists fewer than " + std::to_string(k) +
                   " vertex indices");
    for (long long i = 1; i <= k; ++i) {
      long long index = 0;
      if (!ParseInt(l.tokens[i], &index))
        throw Reason("cannot parse OFF: line " + std::to_string(l.number) + ": face " +
                     std::to_string(f) + ": expected a vertex index, got " + Quote(l.tokens[i]));
      if (index < 0 || index >= nv) throw Reason(OutOfRange(f, index, nv));
    }
  }
}

// CGAL's OBJ reader wraps an index 0 around and gives no reason on failure; this gives one.
void PrecheckObj(const std::string& text) {
  static const std::set<std::string> kIgnored = {"vt", "vn", "vp",     "g",
                                                 "o",  "s",  "usemtl", "mtllib"};
  const std::vector<Line> lines = TokenLines(text);
  if (lines.empty()) throw Reason("empty file");
  long long nv = 0, nf = 0;
  std::vector<std::pair<long long, long long>> positive;  // (face, 1-based index), checked at end
  for (const Line& l : lines) {
    const std::string& tag = l.tokens[0];
    const std::string at = "cannot parse OBJ: line " + std::to_string(l.number) + ": ";
    if (tag == "v") {
      if (l.tokens.size() < 4) throw Reason(at + "a vertex needs 3 coordinates");
      for (int k = 1; k <= 3; ++k) {
        double x = 0.0;
        if (!ParseDouble(l.tokens[k], &x))
          throw Reason(at + "expected a coordinate, got " + Quote(l.tokens[k]));
        if (!std::isfinite(x)) throw Reason(NonFinite(nv, l.tokens[k]));
      }
      ++nv;
    } else if (tag == "f") {
      if (l.tokens.size() < 4)
        throw Reason(at + "face " + std::to_string(nf) + " has " +
                     std::to_string(l.tokens.size() - 1) + " vertices (at least 3 needed)");
      for (size_t i = 1; i < l.tokens.size(); ++i) {
        const std::string index_text = l.tokens[i].substr(0, l.tokens[i].find('/'));
        long long index = 0;
        if (!ParseInt(index_text, &index))
          throw Reason(at + "expected a vertex index, got " + Quote(l.tokens[i]));
        if (index < 0) {
          if (-index > nv) throw Reason(OutOfRange(nf, index, nv));
        } else if (index == 0) {
          throw Reason(OutOfRange(nf, index, nv) + "; OBJ indices start at 1");
        } else {
          positive.emplace_back(nf, index);
        }
      }
      ++nf;
    } else if (!kIgnored.count(tag)) {
      throw Reason(at + "unsupported element " + Quote(tag));
    }
  }
  for (const auto& [face, index] : positive)
    if (index > nv) throw Reason(OutOfRange(face, index, nv));
  if (nf == 0) throw Reason("no faces");  // CGAL's reader fails without saying why
}

std::uint32_t ReadU32(const std::string& text, size_t offset) {
  std::uint32_t x = 0;
  for (int i = 3; i >= 0; --i) x = (x << 8) | static_cast<unsigned char>(text[offset + i]);
  return x;
}

bool LooksBinaryStl(const std::string& text) {
  return text.size() >= 84 && text.size() == 84 + 50ull * ReadU32(text, 80);
}

// CGAL accepts an ASCII STL cut short after the last complete facet.
void PrecheckStl(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  const bool ascii = text.compare(first, 5, "solid") == 0 && !LooksBinaryStl(text);
  if (ascii) {
    if (text.find("endsolid") == std::string::npos)
      throw Reason("cannot parse STL: truncated ASCII STL (no 'endsolid')");
    return;
  }
  if (text.size() < 84)
    throw Reason("cannot parse STL: truncated: " + std::to_string(text.size()) +
                 " bytes, a binary STL has at least 84");
  const std::uint64_t n = ReadU32(text, 80);
  if (text.size() < 84 + 50 * n)
    throw Reason("cannot parse STL: truncated: the header promises " + std::to_string(n) +
                 " triangles (" + std::to_string(84 + 50 * n) + " bytes), the file has " +
                 std::to_string(text.size()) + " bytes");
}

size_t PlyTypeSize(const std::string& type) {
  static const std::map<std::string, size_t> kSizes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kSizes.find(type);
  if (it == kSizes.end()) throw Reason("cannot parse PLY: unknown property type " + Quote(type));
  return it->second;
}

// Checks the header strictly (CGAL's reader dereferences a missing element when a property
// comes first) and that the body is long enough for the element counts it declares, so that
// garbage counts cannot make CGAL's reader allocate or loop for long.
void PrecheckPly(const std::string& text) {
  if (text.compare(0, 3, "ply") != 0) throw Reason("cannot parse PLY: no 'ply' magic word");
  const auto header_end = text.find("end_header");
  if (header_end == std::string::npos) throw Reason("cannot parse PLY: no end_header");
  const auto body_start = text.find('\n', header_end);
  const size_t body_bytes = body_start == std::string::npos ? 0 : text.size() - body_start - 1;
  std::istringstream header(text.substr(0, header_end));
  std::string line, format;
  unsigned long long min_bytes = 0, min_lines = 0, current_count = 0;
  bool in_element = false;
  int number = 0;
  while (std::getline(header, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string at = "cannot parse PLY: line " + std::to_string(number) + ": ";
    std::istringstream in(line);
    std::string word;
    in >> word;
    if (number == 1) {
      if (word != "ply" || (in >> word)) throw Reason(at + "expected 'ply'");
    } else if (word == "format") {
      in >> format;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        throw Reason(at + "unknown format " + Quote(format));
    } else if (word == "comment" || word == "obj_info" || word.empty()) {
      continue;
    } else if (word == "element") {
      std::string name, count_text;
      in >> name >> count_text;
      long long count = 0;
      if (name.empty() || !ParseInt(count_text, &count) || count < 0)
        throw Reason(at + "element " + Quote(name) + " has count " + Quote(count_text));
      current_count = static_cast<unsigned long long>(count);
      in_element = true;
      min_lines = std::min<unsigned long long>(min_lines + current_count, 1ull << 62);
    } else if (word == "property") {
      if (!in_element) throw Reason(at + "a property before any element");
      std::string type, name;
      in >> type;
      if (type == "list") {
        std::string index_type;
        in >> type >> index_type;  // the count type; a list has at least its count
        PlyTypeSize(index_type);
      }
      in >> name;
      if (name.empty()) throw Reason(at + "a property without a name");
      const unsigned long long size = PlyTypeSize(type);
      min_bytes = std::min<unsigned long long>(min_bytes + current_count * size, 1ull << 62);
    } else {
      throw Reason(at + "unexpected " + Quote(word) + " in the header");
    }
  }
  if (format.empty()) throw Reason("cannot parse PLY: no format line");
  if (format == "ascii") {
    unsigned long long lines = 0;
    for (size_t i = body_start == std::string::npos ? text.size() : body_start + 1; i < text.size();
         ++i)
      lines += text[i] == '\n';
    if (!text.empty() && text.back() != '\n') ++lines;
    if (lines < min_lines)
      throw Reason("cannot parse PLY: truncated: the header promises " + std::to_string(min_lines) +
                   " lines of elements, the file has " + std::to_string(lines));
  } else if (body_bytes < min_bytes) {
    throw Reason("cannot parse PLY: truncated: the header promises at least " +
                 std::to_string(min_bytes) + " bytes of elements, the file has " +
                 std::to_string(body_bytes));
  }
}

// Triangulates one planar (or nearly planar) simple polygon by ear clipping in the plane of its
// Newell normal; returns triangles of input indices in the polygon's orientation. Falls back to
// a fan when no ear is found (a self-intersecting polygon) or the polygon is huge.
std::vector<std::array<std::size_t, 3>> Triangulate(const Polygon& polygon,
                                                    const std::vector<Point3>& points) {
  const size_t n = polygon.size();
  std::vector<std::array<std::size_t, 3>> out;
  auto fan = [&](const std::vector<std::size_t>& ring) {
    for (size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({ring[0], ring[i], ring[i + 1]});
  };
  if (n == 3) return {{polygon[0], polygon[1], polygon[2]}};
  double nx = 0, ny = 0, nz = 0;
  for (size_t i = 0; i < n; ++i) {
    const Point3& a = points[polygon[i]];
    const Point3& b = points[polygon[(i + 1) % n]];
    nx += (a.y() - b.y()) * (a.z() + b.z());
    ny += (a.z() - b.z()) * (a.x() + b.x());
    nz += (a.x() - b.x()) * (a.y() + b.y());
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
    const Point3& p = points[polygon[i]];
    if (drop == 0) p2[i] = {p.y(), p.z()};
    if (drop == 1) p2[i] = {p.z(), p.x()};
    if (drop == 2) p2[i] = {p.x(), p.y()};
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

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Reason("cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Reason("cannot read file");
  return buffer.str();
}

TriangleMesh LoadMeshOrReason(const std::string& path, const std::vector<int>& patch_ids) {
  const std::string ext = Lower(Extension(path));
  if (ext != ".off" && ext != ".obj" && ext != ".stl" && ext != ".ply")
    throw Reason("unknown mesh format '" + Extension(path) +
                 "' (expected .off, .obj, .stl or .ply)");
  const std::string text = ReadWholeFile(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw Reason("empty file");

  std::vector<Point3> points;
  std::vector<Polygon> polygons;
  bool ok = false;
  std::string format;
  {
    std::istringstream in(text, std::ios::in | std::ios::binary);
    SilenceCerr silence;
    if (ext == ".off") {
      format = "OFF";
      PrecheckOff(text);
      ok = CGAL::IO::read_OFF(in, points, polygons);
    } else if (ext == ".obj") {
      format = "OBJ";
      PrecheckObj(text);
      ok = CGAL::IO::read_OBJ(in, points, polygons);
    } else if (ext == ".stl") {
      format = "STL";
      PrecheckStl(text);
      std::vector<std::array<std::size_t, 3>> triangles;
      ok = CGAL::IO::read_STL(in, points, triangles);
      for (const auto& t : triangles) polygons.push_back({t[0], t[1], t[2]});
    } else {
      format = "PLY";
      PrecheckPly(text);
      ok = CGAL::IO::read_PLY(in, points, polygons);
    }
  }
  if (!ok) throw Reason("cannot parse " + format + " file");

  MeshDiagnostics diagnostics;
  diagnostics.input_vertices = static_cast<int>(points.size());
  diagnostics.input_polygons = static_cast<int>(polygons.size());
  for (size_t v = 0; v < points.size(); ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(points[v][k]))
        throw Reason(NonFinite(static_cast<long long>(v), std::to_string(points[v][k])));
  for (size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() < 3)
      throw Reason("face " + std::to_string(f) + " has " + std::to_string(polygons[f].size()) +
                   " vertices (at least 3 needed)");
    for (std::size_t index : polygons[f])
      if (index >= points.size())
        throw Reason(OutOfRange(static_cast<long long>(f), static_cast<long long>(index),
                                static_cast<long long>(points.size())));
  }
  if (polygons.empty()) throw Reason("no faces");
  if (!patch_ids.empty() && patch_ids.size() != polygons.size())
    throw Reason(std::to_string(patch_ids.size()) + " patch ids for " +
                 std::to_string(polygons.size()) + " polygons");

  // Repair. CGAL's repair_polygon_soup does the same steps but cannot carry a per-polygon
  // attribute through them, so they are done here to keep patch ids aligned.
  // 1. Merge points with identical coordinates (a mesh saved per patch repeats its seams).
  std::vector<std::size_t> remap(points.size());
  std::vector<Point3> unique_points;
  {
    std::map<std::array<double, 3>, std::size_t> seen;
    for (size_t v = 0; v < points.size(); ++v) {
      const std::array<double, 3> key = {points[v].x(), points[v].y(), points[v].z()};
      const auto [it, inserted] = seen.emplace(key, unique_points.size());
      if (inserted) unique_points.push_back(points[v]);
      remap[v] = it->second;
    }
  }
  diagnostics.duplicate_vertices_merged = static_cast<int>(points.size() - unique_points.size());
  // 2. Remove repeated corners; a polygon left with fewer than 3 corners is degenerate.
  // 3. Triangulate; 4. drop repeated triangles (same three vertices), keeping the first.
  std::vector<std::array<std::size_t, 3>> triangles;
  std::vector<int> triangle_patches;
  std::set<std::array<std::size_t, 3>> seen_triangles;
  for (size_t f = 0; f < polygons.size(); ++f) {
    Polygon corners;
    for (std::size_t index : polygons[f]) {
      const std::size_t v = remap[index];
      if (corners.empty() || corners.back() != v) corners.push_back(v);
    }
    while (corners.size() > 1 && corners.front() == corners.back()) corners.pop_back();
    if (std::set<std::size_t>(corners.begin(), corners.end()).size() < 3) {
      ++diagnostics.degenerate_faces_dropped;
      continue;
    }
    if (corners.size() > 3) ++diagnostics.polygons_triangulated;
    for (const auto& t : Triangulate(corners, unique_points)) {
      std::array<std::size_t, 3> key = t;
      std::sort(key.begin(), key.end());
      if (!seen_triangles.insert(key).second) {
        ++diagnostics.duplicate_faces_dropped;
        continue;
      }
      triangles.push_back(t);
      if (!patch_ids.empty()) triangle_patches.push_back(patch_ids[f]);
    }
  }
  if (triangles.empty()) throw Reason("no faces (all polygons are degenerate)");
  // 5. Drop vertices no face uses, keeping the order of the others.
  std::vector<int> new_index(unique_points.size(), -1);
  for (const auto& t : triangles)
    for (std::size_t v : t) new_index[v] = 0;
  int used = 0;
  for (int& index : new_index)
    if (index == 0) index = used++;
  Eigen::MatrixX3d V(used, 3);
  for (size_t v = 0; v < unique_points.size(); ++v)
    if (new_index[v] >= 0)
      V.row(new_index[v]) << unique_points[v].x(), unique_points[v].y(), unique_points[v].z();
  Eigen::MatrixX3i F(triangles.size(), 3);
  for (size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = new_index[triangles[f][k]];
  try {
    return TriangleMesh(std::move(V), std::move(F), std::move(triangle_patches), diagnostics);
  } catch (const InputError& e) {
    throw Reason(e.what());
  }
}

}  // namespace

TriangleMesh LoadMesh(const std::string& path, const std::vector<int>& patch_ids) {
  try {
    return LoadMeshOrReason(path, patch_ids);
  } catch (const Reason& r) {
    throw InputError(path + ": " + r.what());
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": cannot parse (the file asks for more memory than there is)");
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  } catch (const std::exception& e) {
    // CGAL preconditions and stream failures inside the readers.
    throw InputError(path + ": cannot parse (" + std::string(e.what()) + ")");
  }
}

void WriteMesh(const TriangleMesh& mesh, const std::string& path) {
  const std::string ext = Lower(Extension(path));
  if (ext != ".off" && ext != ".obj")
    throw InputError(path + ": cannot write mesh format '" + Extension(path) +
                     "' (expected .off or .obj)");
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  // 17 significant digits, so that the file reads back to the same vertices.
  auto vertex = [&](std::ostream& out, int v) {
    out << FormatFull(V(v, 0)) << ' ' << FormatFull(V(v, 1)) << ' ' << FormatFull(V(v, 2)) << '\n';
  };
  WriteFileAtomically(path, [&](std::ostream& out) {
    if (ext == ".off") {
      out << "OFF\n" << mesh.num_vertices() << ' ' << mesh.num_faces() << " 0\n";
      for (int v = 0; v < V.rows(); ++v) vertex(out, v);
      for (int f = 0; f < F.rows(); ++f)
        out << "3 " << F(f, 0) << ' ' << F(f, 1) << ' ' << F(f, 2) << '\n';
    } else {
      for (int v = 0; v < V.rows(); ++v) vertex(out << "v ", v);
      for (int f = 0; f < F.rows(); ++f)
        out << "f " << F(f, 0) + 1 << ' ' << F(f, 1) + 1 << ' ' << F(f, 2) + 1 << '\n';
    }
  });
}

}  // namespace trigrasp
