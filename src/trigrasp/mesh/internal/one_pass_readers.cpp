// The one-pass readers of the plain layouts of OFF, OBJ, STL and PLY.
#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trigrasp/mesh/read_soup.h"
#include "trigrasp/mesh/repair_soup.h"

namespace trigrasp {
namespace {

using internal::ReleaseFn;

// ---------------------------------------------------------------------------------------------
// The one pass. Each parser accepts a strict form of its format, in which CGAL's reader and the
// checks above agree with it on every byte, and gives up (nothing) on anything else: a '\r', a
// comment where a number belongs, a number from_chars does not consume whole, a count that does
// not match, trailing bytes. Giving up is never an error; the reference then decides.

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

template <typename T>
bool Number(std::string_view token, T* x) {
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *x);
  return ec == std::errc() && ptr == end;
}

// The bytes of a line-oriented text format: tokens are runs of characters other than ' ', '\t'
// and '\n'.
class Text {
 public:
  explicit Text(std::string_view s) : p_(s.data()), end_(s.data() + s.size()) {}

  std::string_view Token() {
    while (p_ < end_ && IsBlank(*p_)) ++p_;
    const char* begin = p_;
    while (p_ < end_ && !IsBlank(*p_) && *p_ != '\n') ++p_;
    return {begin, static_cast<std::size_t>(p_ - begin)};
  }
  // Blanks up to the end of the line, which is consumed; false when a token comes first.
  bool EndOfLine() {
    while (p_ < end_ && IsBlank(*p_)) ++p_;
    if (p_ == end_) return true;
    if (*p_ != '\n') return false;
    ++p_;
    return true;
  }
  // The rest of the current line, consumed with its end.
  std::string_view RestOfLine() {
    const char* begin = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    std::string_view line(begin, static_cast<std::size_t>(p_ - begin));
    if (p_ < end_) ++p_;
    return line;
  }
  bool Finite(double* x) { return Number(Token(), x) && std::isfinite(*x); }
  bool FiniteFloat(double* x) {
    float f = 0.0f;
    if (!Number(Token(), &f) || !std::isfinite(f)) return false;
    *x = f;
    return true;
  }
  bool Int(long long* x) { return Number(Token(), x); }
  bool AtEnd() const { return p_ == end_; }
  bool OnlyWhitespaceLeft() const {
    for (const char* q = p_; q < end_; ++q)
      if (!IsBlank(*q) && *q != '\n') return false;
    return true;
  }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  const char* position() const { return p_; }

 private:
  const char* p_;
  const char* end_;
};

// nf lines "k i1 .. ik" (3 <= k <= max_corners, each index in [0, nv)), then only whitespace:
// the faces of ASCII OFF and ASCII PLY.
bool ReadFaceLines(Text& t, long long nf, long long nv, long long max_corners, PolygonSoup* soup) {
  soup->starts.reserve(static_cast<std::size_t>(nf) + 1);
  soup->indices.reserve(3 * static_cast<std::size_t>(nf));
  for (long long f = 0; f < nf; ++f) {
    long long k = 0;
    if (!t.Int(&k) || k < 3 || k > max_corners) return false;
    for (long long i = 0; i < k; ++i) {
      long long index = 0;
      if (!t.Int(&index) || index < 0 || index >= nv) return false;
      soup->indices.push_back(static_cast<int>(index));
    }
    if (!t.EndOfLine()) return false;
    soup->starts.push_back(static_cast<int>(soup->indices.size()));
  }
  return t.OnlyWhitespaceLeft();
}

// ASCII OFF: "OFF", then "nv nf ne", nv lines of 3 coordinates, nf lines "k i1 .. ik".
std::optional<PolygonSoup> FastOff(std::string_view bytes) {
  Text t(bytes);
  if (t.Token() != "OFF" || !t.EndOfLine()) return std::nullopt;
  long long nv = 0, nf = 0, ne = 0;
  if (!t.Int(&nv) || !t.Int(&nf) || !t.Int(&ne) || !t.EndOfLine()) return std::nullopt;
  // A vertex line has at least 6 bytes ("0 0 0\n"), a face line at least 8.
  // An edge count beyond INT_MAX / 2 is refused by the reference (CGAL doubles it in an int).
  if (ne < 0 || ne > std::numeric_limits<int>::max() / 2) return std::nullopt;
  if (nv < 1 || nf < 1 || nv > static_cast<long long>(t.remaining() / 6) ||
      nf > static_cast<long long>(t.remaining() / 8))
    return std::nullopt;
  PolygonSoup soup;
  soup.format = "OFF";
  soup.points.resize(static_cast<std::size_t>(nv));
  for (auto& p : soup.points)
    if (!t.Finite(&p[0]) || !t.Finite(&p[1]) || !t.Finite(&p[2]) || !t.EndOfLine())
      return std::nullopt;
  if (!ReadFaceLines(t, nf, nv, nv, &soup)) return std::nullopt;
  return soup;
}

// OBJ: "v x y z", "f i i/t i/t/n i//n ..." with positive indices separated by spaces (at least
// 3), comment lines and the elements the check ignores (l and p counted).
std::optional<PolygonSoup> FastObj(std::string_view bytes) {
  Text t(bytes);
  PolygonSoup soup;
  soup.format = "OBJ";
  long long max_index = 0;
  std::vector<int> corners;
  while (!t.AtEnd()) {
    const std::string_view tag = t.Token();
    if (tag.empty()) {
      if (!t.EndOfLine()) return std::nullopt;
    } else if (tag == "v") {
      std::array<double, 3> p;
      if (!t.Finite(&p[0]) || !t.Finite(&p[1]) || !t.Finite(&p[2]) || !t.EndOfLine())
        return std::nullopt;
      soup.points.push_back(p);
    } else if (tag == "f") {
      // CGAL reads an index, then skips to the next space: a tab or a long token would read
      // differently.
      const std::string_view line = t.RestOfLine();
      if (line.find('\t') != std::string_view::npos) return std::nullopt;
      Text l(line);
      corners.clear();
      for (std::string_view token = l.Token(); !token.empty(); token = l.Token()) {
        if (token.size() > 255) return std::nullopt;
        long long index = 0;
        if (!Number(token.substr(0, token.find('/')), &index) || index < 1 || index > INT_MAX)
          return std::nullopt;
        max_index = std::max(max_index, index);
        corners.push_back(static_cast<int>(index - 1));
      }
      if (corners.size() < 3) return std::nullopt;
      soup.AddPolygon(corners.data(), static_cast<int>(corners.size()));
    } else if (tag[0] == '#' || tag == "vt" || tag == "vn" || tag == "vp" || tag == "g" ||
               tag == "o" || tag == "s" || tag == "usemtl" || tag == "mtllib" || tag == "l" ||
               tag == "p") {
      const std::string_view rest = t.RestOfLine();
      if (rest.find('\r') != std::string_view::npos) return std::nullopt;
      // A line continued on the next one (a backslash at its end) is the reference's to join.
      const std::size_t last = rest.find_last_not_of(" \t");
      if (last != std::string_view::npos && rest[last] == '\\') return std::nullopt;
      if (tag == "l") ++soup.line_elements_ignored;
      if (tag == "p") ++soup.point_elements_ignored;
    } else {
      return std::nullopt;
    }
  }
  if (soup.points.empty() || soup.num_polygons() == 0 ||
      max_index > static_cast<long long>(soup.points.size()))
    return std::nullopt;
  return soup;
}

bool LittleEndianHost() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

template <typename T>
T Load(const char* p) {
  T x;
  std::memcpy(&x, p, sizeof(T));
  return x;
}

// Binary STL, as CGAL reads it: identical corners (== on each coordinate) become one point, in
// the order of their first appearance.
std::optional<PolygonSoup> FastBinaryStl(std::string_view bytes) {
  const std::uint64_t n = Load<std::uint32_t>(bytes.data() + 80);
  if (n == 0 || n > static_cast<std::uint64_t>(INT_MAX / 3)) return std::nullopt;
  internal::PointMerger merger(n / 2 + 16);  // a closed mesh has about half as many vertices
  PolygonSoup soup;
  soup.format = "STL";
  soup.indices.reserve(3 * n);
  for (std::uint64_t f = 0; f < n; ++f) {
    const char* facet = bytes.data() + 84 + 50 * f + 12;  // after the normal
    for (int k = 0; k < 3; ++k) {
      std::array<double, 3> corner;
      for (int j = 0; j < 3; ++j) {
        const float x = Load<float>(facet + 12 * k + 4 * j);
        if (!std::isfinite(x)) return std::nullopt;
        corner[j] = x;
      }
      soup.indices.push_back(merger.Add(corner));
    }
  }
  soup.points = merger.TakePoints();
  soup.starts.resize(n + 1);
  for (std::uint64_t f = 0; f <= n; ++f) soup.starts[f] = static_cast<int>(3 * f);
  return soup;
}

bool IsSpace(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

// ASCII STL: CGAL's token machine (solid, facet, vertex, endfacet, endsolid; every other word
// ignored), with whitespace as std::isspace has it.
std::optional<PolygonSoup> FastAsciiStl(std::string_view bytes, const ReleaseFn& release) {
  const char* p = bytes.data();
  const char* end = p + bytes.size();
  auto word = [&]() {
    while (p < end && IsSpace(*p)) ++p;
    const char* begin = p;
    while (p < end && !IsSpace(*p)) ++p;
    return std::string_view(begin, static_cast<std::size_t>(p - begin));
  };
  // The text is about 180 bytes per triangle: what has been read is let go every 16 MB.
  constexpr std::size_t kReleaseEvery = std::size_t{1} << 24;
  std::size_t released = 0;
  internal::PointMerger merger(bytes.size() / 400 + 16);
  std::vector<int> indices;
  indices.reserve(bytes.size() / 60);
  bool in_solid = false, solid_found = false;
  for (std::string_view s = word(); !s.empty(); s = word()) {
    if (s == "solid") {
      if (in_solid) return std::nullopt;
      in_solid = true;
    }
    if (s == "facet") {
      int count = 0;
      for (;;) {
        const std::string_view w = word();
        if (w.empty()) return std::nullopt;
        if (w == "endfacet") {
          if (count != 3) return std::nullopt;
          break;
        }
        if (w == "vertex") {
          if (count >= 3) return std::nullopt;
          std::array<double, 3> c;
          for (double& x : c)
            if (!Number(word(), &x) || !std::isfinite(x)) return std::nullopt;
          if (indices.size() >= static_cast<std::size_t>(INT_MAX)) return std::nullopt;
          indices.push_back(merger.Add(c));
          ++count;
        }
      }
      const std::size_t done = static_cast<std::size_t>(p - bytes.data());
      if (release && done - released >= kReleaseEvery) release(released = done);
    } else if (s == "endsolid") {
      in_solid = false;
      solid_found = true;
    }
  }
  if (in_solid || !solid_found || indices.empty()) return std::nullopt;
  PolygonSoup soup;
  soup.format = "STL";
  soup.points = merger.TakePoints();
  soup.indices = std::move(indices);
  const std::size_t n = soup.indices.size() / 3;
  soup.starts.resize(n + 1);
  for (std::size_t f = 0; f <= n; ++f) soup.starts[f] = static_cast<int>(3 * f);
  return soup;
}

std::optional<PolygonSoup> FastStl(std::string_view bytes, const ReleaseFn& release) {
  // CGAL skips leading whitespace (std::isspace), reads 6 characters and takes the file for
  // ASCII when they are "solid" and a separator; the check skips " \t\r\n" only.
  std::size_t first = 0;
  while (first < bytes.size() && IsSpace(bytes[first])) ++first;
  if (first + 6 > bytes.size()) return std::nullopt;
  const bool solid =
      bytes.compare(first, 5, "solid") == 0 &&
      (bytes[first + 5] == '\n' || bytes[first + 5] == '\r' || bytes[first + 5] == ' ');
  if (solid && bytes.find_first_not_of(" \t\r\n") != first) return std::nullopt;
  const bool binary_size =
      bytes.size() >= 84 && bytes.size() == 84 + 50ull * Load<std::uint32_t>(bytes.data() + 80);
  if (!solid) return binary_size && LittleEndianHost() ? FastBinaryStl(bytes) : std::nullopt;
  if (!binary_size) return FastAsciiStl(bytes, release);
  // "solid" and the size of a binary file: CGAL tries ASCII first, which finds nothing when
  // neither word is in the file; then it reads the binary.
  if (bytes.find("facet") != std::string_view::npos ||
      bytes.find("endsolid") != std::string_view::npos || !LittleEndianHost())
    return std::nullopt;
  return FastBinaryStl(bytes);
}

// PLY, ASCII or binary little-endian: one vertex element with exactly the properties x, y, z
// (float or double), then one face element with exactly one list (uchar count, int or uint
// indices) named vertex_indices or vertex_index.
std::optional<PolygonSoup> FastPly(std::string_view bytes) {
  Text t(bytes);
  if (t.RestOfLine() != "ply") return std::nullopt;
  bool ascii = false, format = false;
  long long nv = -1, nf = -1;
  int coordinate_size[3] = {0, 0, 0};
  int properties = 0;
  bool unsigned_indices = false, face_list = false;
  for (;;) {
    if (t.AtEnd()) return std::nullopt;
    Text line(t.RestOfLine());
    const std::string_view word = line.Token();
    if (word == "comment" || word == "obj_info") continue;
    if (word == "end_header") {
      if (!line.EndOfLine()) return std::nullopt;
      break;
    }
    if (word == "format" && !format) {
      const std::string_view name = line.Token();
      const std::string_view version = line.Token();
      if ((name != "ascii" && name != "binary_little_endian") || version.empty() ||
          !line.EndOfLine())
        return std::nullopt;
      ascii = name == "ascii";
      format = true;
    } else if (word == "element") {
      const std::string_view name = line.Token();
      long long count = 0;
      if (!line.Int(&count) || count < 1 || !line.EndOfLine()) return std::nullopt;
      if (name == "vertex" && nv < 0 && nf < 0) {
        nv = count;
      } else if (name == "face" && nv >= 0 && nf < 0 && properties == 3) {
        nf = count;
      } else {
        return std::nullopt;
      }
    } else if (word == "property" && nv >= 0 && nf < 0) {
      const std::string_view type = line.Token();
      const std::string_view name = line.Token();
      static constexpr std::string_view kAxes[3] = {"x", "y", "z"};
      if (properties >= 3 || name != kAxes[properties] || !line.EndOfLine()) return std::nullopt;
      if (type == "float" || type == "float32") {
        coordinate_size[properties] = 4;
      } else if (type == "double" || type == "float64") {
        coordinate_size[properties] = 8;
      } else {
        return std::nullopt;
      }
      ++properties;
    } else if (word == "property" && nf >= 0 && !face_list) {
      const std::string_view list = line.Token();
      const std::string_view count_type = line.Token();
      const std::string_view index_type = line.Token();
      const std::string_view name = line.Token();
      if (list != "list" || (count_type != "uchar" && count_type != "uint8") ||
          (name != "vertex_indices" && name != "vertex_index") || !line.EndOfLine())
        return std::nullopt;
      if (index_type == "int" || index_type == "int32") {
        unsigned_indices = false;
      } else if (index_type == "uint" || index_type == "uint32") {
        unsigned_indices = true;
      } else {
        return std::nullopt;
      }
      face_list = true;
    } else {
      return std::nullopt;
    }
  }
  if (!format || !face_list || nv > INT_MAX || nf > INT_MAX) return std::nullopt;
  PolygonSoup soup;
  soup.format = "PLY";
  // The smallest vertex is 6 bytes in ASCII and 12 in binary, the smallest face 8 and 13.
  const std::size_t left = t.remaining();
  if (static_cast<std::size_t>(nv) > left / 6 || static_cast<std::size_t>(nf) > left / 8)
    return std::nullopt;
  soup.points.resize(static_cast<std::size_t>(nv));
  soup.starts.reserve(static_cast<std::size_t>(nf) + 1);
  soup.indices.reserve(3 * static_cast<std::size_t>(nf));
  if (ascii) {
    for (auto& p : soup.points) {
      for (int k = 0; k < 3; ++k)
        if (!(coordinate_size[k] == 4 ? t.FiniteFloat(&p[k]) : t.Finite(&p[k])))
          return std::nullopt;
      if (!t.EndOfLine()) return std::nullopt;
    }
    if (!ReadFaceLines(t, nf, nv, 255, &soup)) return std::nullopt;
    return soup;
  }
  if (!LittleEndianHost()) return std::nullopt;
  const char* p = t.position();
  const char* end = bytes.data() + bytes.size();
  const std::size_t vertex_bytes = coordinate_size[0] + coordinate_size[1] + coordinate_size[2];
  if (static_cast<std::size_t>(end - p) < vertex_bytes * static_cast<std::size_t>(nv))
    return std::nullopt;
  for (auto& point : soup.points) {
    for (int k = 0; k < 3; ++k) {
      point[k] = coordinate_size[k] == 4 ? Load<float>(p) : Load<double>(p);
      if (!std::isfinite(point[k])) return std::nullopt;
      p += coordinate_size[k];
    }
  }
  for (long long f = 0; f < nf; ++f) {
    if (p >= end) return std::nullopt;
    const int k = static_cast<unsigned char>(*p++);
    if (k < 3 || static_cast<std::size_t>(end - p) < 4u * k) return std::nullopt;
    for (int i = 0; i < k; ++i, p += 4) {
      const long long index = unsigned_indices ? Load<std::uint32_t>(p) : Load<std::int32_t>(p);
      if (index < 0 || index >= nv) return std::nullopt;
      soup.indices.push_back(static_cast<int>(index));
    }
    soup.starts.push_back(static_cast<int>(soup.indices.size()));
  }
  if (p != end) return std::nullopt;
  return soup;
}

}  // namespace

namespace internal {

std::optional<PolygonSoup> ReadPolygonSoupFast(std::string_view bytes, const std::string& format,
                                               const ReleaseFn& release) {
  if (format == "OFF") return FastOff(bytes);
  if (format == "OBJ") return FastObj(bytes);
  if (format == "STL") return FastStl(bytes, release);
  if (format == "PLY") return FastPly(bytes);
  return std::nullopt;
}

}  // namespace internal
}  // namespace trigrasp
