// The line-by-line checks before CGAL's readers.
#include "trigrasp/mesh/internal/line_checks.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace trigrasp::internal {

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

// Binary OFF (Geomview's: big-endian int32 counts, float32 coordinates, each face an int32
// count, its indices and an int32 colour count with that many floats). CGAL's reader allocates
// what the counts say, so every count is checked against the bytes that are left first, and
// every face is walked (a 4OFF's face count once asked for gigabytes).
std::int64_t BigEndianI32(const std::string& text, std::size_t offset) {
  std::uint32_t x = 0;
  for (int i = 0; i < 4; ++i) x = (x << 8) | static_cast<unsigned char>(text[offset + i]);
  return static_cast<std::int32_t>(x);
}

// The third count of an OFF header (edges) is not used, but CGAL's header reader doubles it in
// an int: one beyond INT_MAX / 2 is undefined behaviour there.
void CheckEdgeCount(long long ne, const std::string& where) {
  if (ne >= 0 && ne <= std::numeric_limits<int>::max() / 2) return;
  throw ReadError("cannot parse OFF: " + where + "the edge count must be in [0, " +
                  std::to_string(std::numeric_limits<int>::max() / 2) + "], got " +
                  std::to_string(ne));
}

// The prefixes of an OFF keyword, [ST][C][N][4][n]OFF: texture coordinates, a colour, a normal,
// a homogeneous coordinate and a dimension. Texture coordinates are refused (CGAL's scanner
// reads them past the end of a short line, and a grasp has no use for them), and so is anything
// else before "OFF".
struct OffKeyword {
  bool colour = false, normal = false, homogeneous = false, n_dimensional = false;
};

OffKeyword ParseOffKeyword(const std::string& keyword) {
  std::string rest = keyword.substr(0, keyword.size() - 3);
  OffKeyword k;
  if (rest.rfind("ST", 0) == 0)
    throw ReadError("cannot parse OFF: " + keyword +
                    " has texture coordinates, which are not read");
  const auto take = [&rest](char c) {
    if (rest.empty() || rest[0] != c) return false;
    rest = rest.substr(1);
    return true;
  };
  k.colour = take('C');
  k.normal = take('N');
  k.homogeneous = take('4');
  k.n_dimensional = take('n');
  if (!rest.empty()) throw ReadError("cannot parse OFF: unknown keyword " + Quote(keyword));
  return k;
}

void PrecheckBinaryOff(const std::string& text, const std::string& keyword) {
  // Beside x, y, z a vertex has a colour (4 floats), a normal (3) and a homogeneous coordinate
  // (1) as the keyword says. The n-dimensional variant is not read in binary.
  const OffKeyword k = ParseOffKeyword(keyword);
  if (k.n_dimensional)
    throw ReadError("cannot parse OFF: a binary " + keyword + " (n-dimensional) is not read");
  const std::size_t vertex_bytes =
      12 + (k.colour ? 16 : 0) + (k.normal ? 12 : 0) + (k.homogeneous ? 4 : 0);
  const std::size_t binary = text.find("BINARY");
  const std::size_t body = text.find('\n', binary);
  if (body == std::string::npos || text.size() - body - 1 < 12)
    throw ReadError("cannot parse OFF: truncated: a binary OFF needs 12 bytes of counts");
  std::size_t p = body + 1;
  const std::int64_t nv = BigEndianI32(text, p), nf = BigEndianI32(text, p + 4);
  const std::int64_t ne = BigEndianI32(text, p + 8);
  p += 12;
  if (nv < 0 || nf < 0)
    throw ReadError("cannot parse OFF: the binary counts must be >= 0, got " + std::to_string(nv) +
                    " vertices and " + std::to_string(nf) + " faces");
  CheckEdgeCount(ne, "");
  const std::uint64_t need = vertex_bytes * nv + 8ull * nf, left = text.size() - p;
  if (left < need)
    throw ReadError("cannot parse OFF: truncated: the header promises " + std::to_string(nv) +
                    " vertices and " + std::to_string(nf) + " faces (at least " +
                    std::to_string(need) + " bytes), the file has " + std::to_string(left));
  p += vertex_bytes * static_cast<std::size_t>(nv);
  for (std::int64_t f = 0; f < nf; ++f) {
    for (const char* what : {"vertex indices", "colour components"}) {
      if (text.size() - p < 4)
        throw ReadError("cannot parse OFF: truncated: face " + std::to_string(f) + " is cut short");
      const std::int64_t k = BigEndianI32(text, p);
      p += 4;
      if (k < 0 || static_cast<std::uint64_t>(k) > (text.size() - p) / 4)
        throw ReadError("cannot parse OFF: face " + std::to_string(f) + " has " +
                        std::to_string(k) + " " + what + ", more than the file holds");
      p += 4 * static_cast<std::size_t>(k);
    }
  }
}

// CGAL's OFF reader accepts a file with fewer faces than its header promises and says nothing
// about why it fails otherwise, so an ASCII OFF is checked here first, line by line.
void PrecheckOff(const std::string& text, bool strict) {
  const std::vector<Line> lines = TokenLines(text);
  if (lines.empty()) throw ReadError("empty file");
  const std::string keyword = lines[0].tokens[0];
  const bool is_off_keyword =
      keyword.size() >= 3 && keyword.compare(keyword.size() - 3, 3, "OFF") == 0;
  if (!is_off_keyword)
    throw ReadError("cannot parse OFF: line " + std::to_string(lines[0].number) +
                    ": expected the keyword OFF, got " + Quote(keyword));
  std::vector<std::string> counts(lines[0].tokens.begin() + 1, lines[0].tokens.end());
  if (!counts.empty() && counts[0] == "BINARY") {
    PrecheckBinaryOff(text, keyword);
    return;
  }
  // The homogeneous (4OFF) and n-dimensional (nOFF) variants: their counts are first held
  // against the numbers the file has (a short file cannot make CGAL allocate for a billion
  // vertices), then their lines are checked as a plain OFF's, with dim coordinates a vertex.
  const OffKeyword parsed = ParseOffKeyword(keyword);
  const bool homogeneous = parsed.homogeneous;
  const bool n_dimensional = parsed.n_dimensional;
  // A vertex line also holds a normal (3 numbers) and a colour (at least 1) when the keyword
  // says so; CGAL's scanner reads them without looking at the line's length.
  const int extra = (parsed.normal ? 3 : 0) + (parsed.colour ? 1 : 0);
  long long dim = 3, nv = 0, nf = 0;
  size_t next = 1;
  int counts_line = lines[0].number;
  if (homogeneous || n_dimensional) {
    std::vector<std::string> numbers = counts;
    for (size_t i = 1; i < lines.size(); ++i)
      numbers.insert(numbers.end(), lines[i].tokens.begin(), lines[i].tokens.end());
    size_t at = 0;
    if (n_dimensional && !(at < numbers.size() && ParseInt(numbers[at++], &dim) && dim >= 1))
      throw ReadError("cannot parse OFF: expected the dimension after " + keyword);
    if (homogeneous) ++dim;
    if (!(at + 1 < numbers.size() && ParseInt(numbers[at], &nv) && ParseInt(numbers[at + 1], &nf) &&
          nv >= 0 && nf >= 0))
      throw ReadError("cannot parse OFF: expected the vertex and face counts after " + keyword);
    long long ne = 0;
    if (at + 2 < numbers.size() && ParseInt(numbers[at + 2], &ne)) CheckEdgeCount(ne, "");
    const double needed = static_cast<double>(nv) * static_cast<double>(dim) + 4.0 * nf;
    if (needed > static_cast<double>(numbers.size()))
      throw ReadError("cannot parse OFF: truncated: the header promises " + std::to_string(nv) +
                      " vertices of " + std::to_string(dim) + " coordinates and " +
                      std::to_string(nf) + " faces, the file has " +
                      std::to_string(numbers.size()) + " numbers");
    if (dim != (homogeneous ? 4 : 3))
      throw ReadError("cannot parse OFF: only points in 3 dimensions are read, " + keyword +
                      " has " + std::to_string(homogeneous ? dim - 1 : dim));
    // The vertices start on the line after the one holding the face count.
    size_t seen = counts.size(), line = 0;
    while (seen < at + 2 && line + 1 < lines.size()) seen += lines[++line].tokens.size();
    next = line + 1;
  } else {
    if (counts.empty()) {
      if (lines.size() < 2) throw ReadError("cannot parse OFF: truncated after the keyword");
      counts = lines[1].tokens;
      counts_line = lines[1].number;
      next = 2;
    }
    if (counts.size() < 2 || !ParseInt(counts[0], &nv) || !ParseInt(counts[1], &nf) || nv < 0 ||
        nf < 0)
      throw ReadError("cannot parse OFF: line " + std::to_string(counts_line) +
                      ": expected the vertex and face counts, got " + Quote(counts[0]));
    // CGAL's reader takes the edge count from the next line when this one has none, and reads
    // the file from there shifted by a number.
    if (counts.size() < 3)
      throw ReadError("cannot parse OFF: line " + std::to_string(counts_line) +
                      ": expected the vertex, face and edge counts, got two numbers");
    long long ne = 0;
    if (ParseInt(counts[2], &ne)) CheckEdgeCount(ne, "line " + std::to_string(counts_line) + ": ");
  }
  const long long remaining = static_cast<long long>(lines.size() - next);
  if (nv > remaining)
    throw ReadError("cannot parse OFF: truncated: the header promises " + std::to_string(nv) +
                    " vertices, the file has " + std::to_string(remaining) + " more lines");
  for (long long v = 0; v < nv; ++v, ++next) {
    const Line& l = lines[next];
    if (static_cast<long long>(l.tokens.size()) < dim + extra && extra > 0)
      throw ReadError("cannot parse OFF: line " + std::to_string(l.number) + ": vertex " +
                      std::to_string(v) + ": " + keyword + " needs at least " +
                      std::to_string(dim + extra) + " numbers, got " +
                      std::to_string(l.tokens.size()));
    for (int k = 0; k < dim; ++k) {
      double x = 0.0;
      if (static_cast<int>(l.tokens.size()) <= k || !ParseDouble(l.tokens[k], &x))
        throw ReadError("cannot parse OFF: line " + std::to_string(l.number) + ": vertex " +
                        std::to_string(v) + ": expected " + std::to_string(dim) +
                        " coordinates, got " +
                        Quote(static_cast<int>(l.tokens.size()) <= k ? "" : l.tokens[k]));
      if (!std::isfinite(x)) throw ReadError(NonFinite(v, l.tokens[k]));
    }
  }
  for (long long f = 0; f < nf; ++f, ++next) {
    if (next >= lines.size())
      throw ReadError("cannot parse OFF: truncated: the header promises " + std::to_string(nf) +
                      " faces, the file has " + std::to_string(f));
    const Line& l = lines[next];
    long long k = 0;
    if (!ParseInt(l.tokens[0], &k))
      throw ReadError("cannot parse OFF: line " + std::to_string(l.number) + ": face " +
                      std::to_string(f) + ": expected a vertex count, got " + Quote(l.tokens[0]));
    if (k < 0 || (strict && k < 3))
      throw ReadError("cannot parse OFF: line " + std::to_string(l.number) + ": face " +
                      std::to_string(f) + " has " + std::to_string(k) +
                      " vertices (at least 3 needed)");
    if (static_cast<long long>(l.tokens.size()) - 1 < k)
      throw ReadError("cannot parse OFF: line " + std::to_string(l.number) + ": face " +
                      std::to_string(f) + " lists fewer than " + std::to_string(k) +
                      " vertex indices");
    for (long long i = 1; i <= k; ++i) {
      long long index = 0;
      if (!ParseInt(l.tokens[i], &index))
        throw ReadError("cannot parse OFF: line " + std::to_string(l.number) + ": face " +
                        std::to_string(f) + ": expected a vertex index, got " + Quote(l.tokens[i]));
      if (index < 0 || index >= nv) throw ReadError(OutOfRange(f, index, nv));
    }
  }
}

// The statements of OBJ that hold no polygon (and free-form geometry, which is not read).
const std::set<std::string>& IgnoredObjStatements() {
  static const std::set<std::string> kIgnored = {
      "vt",     "vn",         "vp",        "g",      "o",        "s",        "mg",   "usemtl",
      "mtllib", "maplib",     "usemap",    "bevel",  "c_interp", "d_interp", "lod",  "ctech",
      "stech",  "shadow_obj", "trace_obj", "cstype", "deg",      "bmat",     "step", "curv",
      "curv2",  "surf",       "parm",      "trim",   "hole",     "scrv",     "sp",   "end",
      "con",    "call",       "csh",       "bsp",    "bzp",      "cdc",      "cdp",  "res"};
  return kIgnored;
}

// The logical lines of an OBJ file: a line ending in a backslash goes on on the next one (the
// backslash becomes a blank), comments ('#' to the end of the line) removed, empty lines left
// out; each numbered by its first physical line.
std::vector<Line> ObjLines(const std::string& text) {
  std::vector<Line> lines;
  int number = 0;
  std::size_t pos = 0;
  std::string logical;
  int first = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++number;
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (logical.empty()) first = number;
    std::size_t last = line.find_last_not_of(" \t\r");
    if (last != std::string::npos && line[last] == '\\' && pos <= text.size()) {
      line.resize(last);
      logical += line + " ";
      continue;
    }
    logical += line;
    if (const auto hash = logical.find('#'); hash != std::string::npos) logical.resize(hash);
    std::istringstream in(logical);
    Line l{first, {}};
    std::string token;
    while (in >> token) l.tokens.push_back(token);
    if (!l.tokens.empty()) lines.push_back(std::move(l));
    logical.clear();
  }
  return lines;
}

// OBJ: v (the first three numbers), f (the vertex index before each '/'; negative ones count
// back from the last vertex read), l and p counted, the statements above skipped.
RawSoup ReadObj(const std::string& text, bool strict) {
  const std::vector<Line> lines = ObjLines(text);
  if (lines.empty()) throw ReadError("empty file");
  RawSoup soup;
  long long nv = 0, nf = 0;
  std::vector<std::pair<long long, long long>> positive;  // (face, 1-based index), checked at end
  for (const Line& l : lines) {
    const std::string& tag = l.tokens[0];
    const std::string at = "cannot parse OBJ: line " + std::to_string(l.number) + ": ";
    if (tag == "v") {
      if (l.tokens.size() < 4) throw ReadError(at + "a vertex needs 3 coordinates");
      std::array<double, 3> p;
      for (int k = 1; k <= 3; ++k) {
        if (!ParseDouble(l.tokens[k], &p[k - 1]))
          throw ReadError(at + "expected a coordinate, got " + Quote(l.tokens[k]));
        if (!std::isfinite(p[k - 1])) throw ReadError(NonFinite(nv, l.tokens[k]));
      }
      soup.points.push_back(p);
      ++nv;
    } else if (tag == "f") {
      if (strict && l.tokens.size() < 4)
        throw ReadError(at + "face " + std::to_string(nf) + " has " +
                        std::to_string(l.tokens.size() - 1) + " vertices (at least 3 needed)");
      for (size_t i = 1; i < l.tokens.size(); ++i) {
        const std::string index_text = l.tokens[i].substr(0, l.tokens[i].find('/'));
        long long index = 0;
        if (!ParseInt(index_text, &index))
          throw ReadError(at + "expected a vertex index, got " + Quote(l.tokens[i]));
        if (index < 0) {
          if (-index > nv) throw ReadError(OutOfRange(nf, index, nv));
          soup.indices.push_back(nv + index);
        } else if (index == 0) {
          throw ReadError(OutOfRange(nf, index, nv) + "; OBJ indices start at 1");
        } else {
          positive.emplace_back(nf, index);
          soup.indices.push_back(index - 1);
        }
      }
      soup.starts.push_back(soup.indices.size());
      ++nf;
    } else if (tag == "l") {
      ++soup.line_elements_ignored;
    } else if (tag == "p") {
      ++soup.point_elements_ignored;
    } else if (!IgnoredObjStatements().count(tag)) {
      throw ReadError(at + "unsupported element " + Quote(tag));
    }
  }
  for (const auto& [face, index] : positive)
    if (index > nv) throw ReadError(OutOfRange(face, index, nv));
  if (nf == 0) throw ReadError("no faces");
  return soup;
}

std::uint32_t ReadU32(const std::string& text, size_t offset) {
  std::uint32_t x = 0;
  for (int i = 3; i >= 0; --i) x = (x << 8) | static_cast<unsigned char>(text[offset + i]);
  return x;
}

bool LooksBinaryStl(const std::string& text) {
  return text.size() >= 84 && text.size() == 84 + 50ull * ReadU32(text, 80);
}

// ASCII STL as CGAL's reader walks it (whitespace-separated words; "facet" to "endfacet", three
// numbers after each "vertex"): the facets of fewer than 3 vertices, and the first of more.
StlFacets ScanStlFacets(const std::string& t) {
  std::size_t p = 0;
  const auto word = [&]() {
    while (p < t.size() && std::isspace(static_cast<unsigned char>(t[p]))) ++p;
    const std::size_t begin = p;
    while (p < t.size() && !std::isspace(static_cast<unsigned char>(t[p]))) ++p;
    return std::string_view(t).substr(begin, p - begin);
  };
  StlFacets out;
  std::size_t facets = 0;
  bool in_solid = false;
  for (std::string_view w = word(); !w.empty(); w = word()) {
    if (w == "solid") {
      if (in_solid) break;
      in_solid = true;
    }
    if (w == "endsolid") in_solid = false;
    if (w != "facet") continue;
    const std::size_t begin = p - 5;
    int count = 0;
    for (std::string_view v = word(); !v.empty(); v = word()) {
      if (v == "endfacet") {
        if (count < 3) {
          out.short_facets.push_back(facets);
          out.short_bytes.emplace_back(begin, p);
        }
        break;
      }
      if (v != "vertex") continue;
      if (++count > 3 && out.first_long_facet < 0)
        out.first_long_facet = static_cast<long long>(facets);
      for (int k = 0; k < 3; ++k) word();
    }
    ++facets;
  }
  return out;
}

// CGAL accepts an ASCII STL cut short after the last complete facet.
StlFacets PrecheckStl(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  const bool ascii = text.compare(first, 5, "solid") == 0 && !LooksBinaryStl(text);
  if (ascii) {
    if (text.find("endsolid") == std::string::npos)
      throw ReadError("cannot parse STL: truncated ASCII STL (no 'endsolid')");
    return ScanStlFacets(text);
  }
  if (text.size() < 84)
    throw ReadError("cannot parse STL: truncated: " + std::to_string(text.size()) +
                    " bytes, a binary STL has at least 84");
  const std::uint64_t n = ReadU32(text, 80);
  if (text.size() < 84 + 50 * n)
    throw ReadError("cannot parse STL: truncated: the header promises " + std::to_string(n) +
                    " triangles (" + std::to_string(84 + 50 * n) + " bytes), the file has " +
                    std::to_string(text.size()) + " bytes");
  // CGAL merges equal corners through an ordered map, in which a NaN is "equal" to whatever it
  // meets: a non-finite corner could vanish into another point instead of being refused.
  for (std::uint64_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) {
        float x;
        std::memcpy(&x, text.data() + 84 + 50 * t + 12 * (k + 1) + 4 * j, sizeof x);
        if (!std::isfinite(x))
          throw ReadError(NonFinite(static_cast<long long>(3 * t + k), std::to_string(x)));
      }
  return {};
}

}  // namespace trigrasp::internal
