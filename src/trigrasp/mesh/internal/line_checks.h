#pragma once

// The line-by-line checks that stand before CGAL's readers (read_soup.cpp): they let through what
// the readers read right and give the reason for everything else, which the readers do not say.

#include <stdexcept>
#include <string>

namespace trigrasp::internal {

// A reason without the path; ReadPolygonSoup prefixes "PATH: ".
struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string Lower(std::string s);
std::string Extension(const std::string& path);  // ".off", or "" when the name has none
std::string NonFinite(long long vertex, const std::string& token);
std::string OutOfRange(long long face, long long index, long long num_vertices);

// Each throws ReadError with the reason when the file is not one its reader reads right.
void PrecheckOff(const std::string& text);
void PrecheckObj(const std::string& text);
void PrecheckStl(const std::string& text);
void PrecheckPly(const std::string& text);

}  // namespace trigrasp::internal
