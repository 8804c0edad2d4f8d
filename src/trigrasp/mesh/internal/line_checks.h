#pragma once

// The reference readers' units (read_soup.cpp): the line-by-line checks that stand before CGAL's
// readers of OFF and STL (they let through what those read right and give the reason for
// everything else, which the readers do not say), and trigrasp's own readers of OBJ and PLY.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::internal {

// A reason without the path; ReadPolygonSoup prefixes "PATH: ".
struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string Lower(std::string s);
std::string Extension(const std::string& path);  // ".off", or "" when the name has none
std::string NonFinite(long long vertex, const std::string& token);
std::string OutOfRange(long long face, long long index, long long num_vertices);
// A token from a possibly binary file, safe to print: at most 24 characters, quoted.
std::string Quote(const std::string& token);
// The whole token as a number (strtod, strtoll); false otherwise.
bool ParseDouble(const std::string& token, double* x);
bool ParseInt(const std::string& token, long long* x);

// What a reference reader read, before the checks every format shares (ReadPolygonSoupReference:
// finite points, indices in range, a face of fewer than 3 corners refused when strict).
struct RawSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::size_t> starts{0};
  std::vector<long long> indices;
  int line_elements_ignored = 0;
  int point_elements_ignored = 0;
};

// Each throws ReadError with the reason when the file is not one its reader reads right.
// A face of fewer than 3 corners is refused with its line when strict.
void PrecheckOff(const std::string& text, bool strict);
// For ASCII STL also the facets of fewer than 3 vertices, which CGAL's reader refuses (their
// positions among the facets and their bytes, to be blanked out for it), and the first facet of
// more than 3, the reason when CGAL's reader fails.
struct StlFacets {
  std::vector<std::size_t> short_facets;
  std::vector<std::pair<std::size_t, std::size_t>> short_bytes;  // [begin, end) of each
  long long first_long_facet = -1;
};
StlFacets PrecheckStl(const std::string& text);

// trigrasp's own readers (ReadObj in line_checks.cpp, read_ply.cpp): OBJ with line
// continuations, l and p elements counted and skipped; PLY with every property of every element
// in every encoding, what is not x, y, z or the face list skipped.
RawSoup ReadObj(const std::string& text, bool strict);
RawSoup ReadPly(const std::string& text);
// ReadPly's checks alone (the header, every count against the bytes, x, y and z), for the point
// cloud reader, which hands the file to PCL afterwards.
void PrecheckPly(const std::string& text);

}  // namespace trigrasp::internal
