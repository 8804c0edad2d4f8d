// Reading a mesh file into a polygon soup: one pass over the bytes for the common layouts, and
// CGAL's readers behind a line-by-line check for everything else and for every refusal.
#include "trigrasp/mesh/read_soup.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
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

#include "trigrasp/error.h"
#include "trigrasp/mesh/repair_soup.h"

namespace trigrasp {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;

// A reason without the path; ReadPolygonSoup prefixes "PATH: ".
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

// ASCII OFF: "OFF", then "nv nf ne", nv lines of 3 coordinates, nf lines "k i1 .. ik".
std::optional<PolygonSoup> FastOff(std::string_view bytes) {
  Text t(bytes);
  if (t.Token() != "OFF" || !t.EndOfLine()) return std::nullopt;
  long long nv = 0, nf = 0, ne = 0;
  if (!t.Int(&nv) || !t.Int(&nf) || !t.Int(&ne) || !t.EndOfLine()) return std::nullopt;
  // A vertex line has at least 6 bytes ("0 0 0\n"), a face line at least 8.
  if (nv < 1 || nf < 1 || nv > static_cast<long long>(t.remaining() / 6) ||
      nf > static_cast<long long>(t.remaining() / 8))
    return std::nullopt;
  PolygonSoup soup;
  soup.format = "OFF";
  soup.points.resize(static_cast<std::size_t>(nv));
  for (auto& p : soup.points)
    if (!t.Finite(&p[0]) || !t.Finite(&p[1]) || !t.Finite(&p[2]) || !t.EndOfLine())
      return std::nullopt;
  soup.starts.reserve(static_cast<std::size_t>(nf) + 1);
  soup.indices.reserve(3 * static_cast<std::size_t>(nf));
  for (long long f = 0; f < nf; ++f) {
    long long k = 0;
    if (!t.Int(&k) || k < 3 || k > nv) return std::nullopt;
    for (long long i = 0; i < k; ++i) {
      long long index = 0;
      if (!t.Int(&index) || index < 0 || index >= nv) return std::nullopt;
      soup.indices.push_back(static_cast<int>(index));
    }
    if (!t.EndOfLine()) return std::nullopt;
    soup.starts.push_back(static_cast<int>(soup.indices.size()));
  }
  if (!t.OnlyWhitespaceLeft()) return std::nullopt;
  return soup;
}

// OBJ: "v x y z", "f i i/t i/t/n i//n ..." with positive indices separated by spaces, comment
// lines and the elements the check ignores.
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
               tag == "o" || tag == "s" || tag == "usemtl" || tag == "mtllib") {
      const std::string_view rest = t.RestOfLine();
      if (rest.find('\r') != std::string_view::npos) return std::nullopt;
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
  std::vector<std::array<double, 3>> corners(3 * n);
  for (std::uint64_t f = 0; f < n; ++f) {
    const char* facet = bytes.data() + 84 + 50 * f + 12;  // after the normal
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) {
        const float x = Load<float>(facet + 12 * k + 4 * j);
        if (!std::isfinite(x)) return std::nullopt;
        corners[3 * f + k][j] = x;
      }
  }
  PolygonSoup soup;
  soup.format = "STL";
  soup.indices = internal::MergeIdenticalPoints(corners, &soup.points);
  soup.starts.resize(n + 1);
  for (std::uint64_t f = 0; f <= n; ++f) soup.starts[f] = static_cast<int>(3 * f);
  return soup;
}

// std::isspace in the "C" locale, which the streams CGAL reads with use.
bool IsSpace(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

// ASCII STL: CGAL's token machine (solid, facet, vertex, endfacet, endsolid; every other word
// ignored), with whitespace as std::isspace has it.
std::optional<PolygonSoup> FastAsciiStl(std::string_view bytes) {
  const char* p = bytes.data();
  const char* end = p + bytes.size();
  auto word = [&]() {
    while (p < end && IsSpace(*p)) ++p;
    const char* begin = p;
    while (p < end && !IsSpace(*p)) ++p;
    return std::string_view(begin, static_cast<std::size_t>(p - begin));
  };
  std::vector<std::array<double, 3>> corners;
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
          corners.push_back(c);
          ++count;
        }
      }
    } else if (s == "endsolid") {
      in_solid = false;
      solid_found = true;
    }
  }
  if (in_solid || !solid_found || corners.empty() ||
      corners.size() / 3 > static_cast<std::size_t>(INT_MAX / 3))
    return std::nullopt;
  PolygonSoup soup;
  soup.format = "STL";
  soup.indices = internal::MergeIdenticalPoints(corners, &soup.points);
  const std::size_t n = corners.size() / 3;
  soup.starts.resize(n + 1);
  for (std::size_t f = 0; f <= n; ++f) soup.starts[f] = static_cast<int>(3 * f);
  return soup;
}

std::optional<PolygonSoup> FastStl(std::string_view bytes) {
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
  if (!binary_size) return FastAsciiStl(bytes);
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
    for (long long f = 0; f < nf; ++f) {
      long long k = 0;
      if (!t.Int(&k) || k < 3 || k > 255) return std::nullopt;
      for (long long i = 0; i < k; ++i) {
        long long index = 0;
        if (!t.Int(&index) || index < 0 || index >= nv) return std::nullopt;
        soup.indices.push_back(static_cast<int>(index));
      }
      if (!t.EndOfLine()) return std::nullopt;
      soup.starts.push_back(static_cast<int>(soup.indices.size()));
    }
    if (!t.OnlyWhitespaceLeft()) return std::nullopt;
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

// ---------------------------------------------------------------------------------------------

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Reason("cannot open file");
  const std::streamoff size = in.tellg();
  if (size < 0) throw Reason("cannot read file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw Reason("cannot read file");
  return bytes;
}

// The format named by the path's extension; a Reason for another one.
std::string FormatOf(const std::string& path) {
  const std::string ext = Lower(Extension(path));
  if (ext == ".off") return "OFF";
  if (ext == ".obj") return "OBJ";
  if (ext == ".stl") return "STL";
  if (ext == ".ply") return "PLY";
  throw Reason("unknown mesh format '" + Extension(path) + "' (expected .off, .obj, .stl or .ply)");
}

// The check, CGAL's reader, and the soup's own validity.
PolygonSoup ReferenceOrReason(const std::string& text, const std::string& format) {
  std::vector<Point3> points;
  std::vector<Polygon> polygons;
  bool ok = false;
  {
    std::istringstream in(text, std::ios::in | std::ios::binary);
    SilenceCerr silence;
    if (format == "OFF") {
      PrecheckOff(text);
      ok = CGAL::IO::read_OFF(in, points, polygons);
    } else if (format == "OBJ") {
      PrecheckObj(text);
      ok = CGAL::IO::read_OBJ(in, points, polygons);
    } else if (format == "STL") {
      PrecheckStl(text);
      std::vector<std::array<std::size_t, 3>> triangles;
      ok = CGAL::IO::read_STL(in, points, triangles);
      for (const auto& t : triangles) polygons.push_back({t[0], t[1], t[2]});
    } else {
      PrecheckPly(text);
      ok = CGAL::IO::read_PLY(in, points, polygons);
    }
  }
  if (!ok) throw Reason("cannot parse " + format + " file");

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
  if (points.size() > static_cast<std::size_t>(INT_MAX))
    throw Reason("more than " + std::to_string(INT_MAX) + " vertices");
  PolygonSoup soup;
  soup.format = format;
  soup.points.resize(points.size());
  for (size_t v = 0; v < points.size(); ++v)
    soup.points[v] = {points[v].x(), points[v].y(), points[v].z()};
  soup.starts.reserve(polygons.size() + 1);
  for (const Polygon& polygon : polygons) {
    for (const std::size_t index : polygon) soup.indices.push_back(static_cast<int>(index));
    soup.starts.push_back(static_cast<int>(soup.indices.size()));
  }
  return soup;
}

PolygonSoup ReadOrReason(const std::string& path, bool fast) {
  const std::string format = FormatOf(path);
  const std::string text = ReadWholeFile(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw Reason("empty file");
  if (fast) {
    std::optional<PolygonSoup> soup = internal::ReadPolygonSoupFast(text, format);
    if (soup) return std::move(*soup);
  }
  return ReferenceOrReason(text, format);
}

// Runs `read`, turning whatever it throws into InputError "PATH: reason".
template <typename Read>
PolygonSoup WithPath(const std::string& path, Read read) {
  try {
    return read();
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

}  // namespace

PolygonSoup ReadPolygonSoup(const std::string& path) {
  return WithPath(path, [&] { return ReadOrReason(path, true); });
}

namespace internal {

std::optional<PolygonSoup> ReadPolygonSoupFast(std::string_view bytes, const std::string& format) {
  if (format == "OFF") return FastOff(bytes);
  if (format == "OBJ") return FastObj(bytes);
  if (format == "STL") return FastStl(bytes);
  if (format == "PLY") return FastPly(bytes);
  return std::nullopt;
}

PolygonSoup ReadPolygonSoupReference(const std::string& path) {
  return WithPath(path, [&] { return ReadOrReason(path, false); });
}

}  // namespace internal
}  // namespace trigrasp
