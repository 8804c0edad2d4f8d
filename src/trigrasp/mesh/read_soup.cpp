// Reading a mesh file into a polygon soup: the one-pass readers (internal/one_pass_readers.cpp)
// for the plain layouts, and the line checks (internal/line_checks.cpp) with CGAL's readers for
// everything else and for every refusal.
#include "trigrasp/mesh/read_soup.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/STL.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <new>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "trigrasp/error.h"
#include "trigrasp/mesh/internal/line_checks.h"

namespace trigrasp {
namespace {

using internal::ReadError;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;

// CGAL's readers report some failures on std::cerr; the command line promises one error line,
// so their chatter is swallowed while they run and our own message says what went wrong.
// std::cerr is one for the process and meshes may be read on several threads at once: the first
// reader to start silences it and the last to end restores it.
class SilenceCerr {
 public:
  SilenceCerr() {
    std::lock_guard<std::mutex> lock(state().mutex);
    if (state().readers++ == 0) state().old = std::cerr.rdbuf(&state().null);
  }
  ~SilenceCerr() {
    std::lock_guard<std::mutex> lock(state().mutex);
    if (--state().readers == 0) std::cerr.rdbuf(state().old);
  }
  SilenceCerr(const SilenceCerr&) = delete;
  SilenceCerr& operator=(const SilenceCerr&) = delete;

 private:
  struct NullBuffer : std::streambuf {
    int overflow(int c) override { return c == EOF ? 0 : c; }
  };
  struct State {
    std::mutex mutex;
    int readers = 0;
    std::streambuf* old = nullptr;
    NullBuffer null;
  };
  static State& state() {
    static State s;
    return s;
  }
};

// A regular file's bytes, mapped read-only (no copy, no zeroing); empty for an empty file.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    // O_NONBLOCK: opening a pipe would otherwise wait for a writer (and a device may never end).
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw ReadError("cannot open file");
    struct stat st;
    if (::fstat(fd_, &st) != 0) throw ReadError("cannot read file");
    if (S_ISDIR(st.st_mode)) throw ReadError("is a directory, not a mesh file");
    if (!S_ISREG(st.st_mode)) throw ReadError("not a regular file (a pipe, a device or a socket)");
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ == 0) return;
    void* data = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
    if (data == MAP_FAILED) throw ReadError("cannot read file");
    data_ = static_cast<const char*>(data);
    ::madvise(data, size_, MADV_SEQUENTIAL);  // read ahead, and let read pages go
    ::madvise(data, size_, MADV_WILLNEED);
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
    if (fd_ >= 0) ::close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::string_view bytes() const { return {data_ == nullptr ? "" : data_, size_}; }
  // The pages before `offset` leave memory (read again from the file if touched again).
  void Release(std::size_t offset) const {
    const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    const std::size_t length = offset / page * page;
    if (data_ != nullptr && length > 0) ::madvise(const_cast<char*>(data_), length, MADV_DONTNEED);
  }

 private:
  int fd_ = -1;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

// The format named by the path's extension; a Reason for another one.
std::string FormatOf(const std::string& path) {
  const std::string ext = internal::Lower(internal::Extension(path));
  if (ext == ".off") return "OFF";
  if (ext == ".obj") return "OBJ";
  if (ext == ".stl") return "STL";
  if (ext == ".ply") return "PLY";
  throw ReadError("unknown mesh format '" + internal::Extension(path) +
                  "' (expected .off, .obj, .stl or .ply)");
}

// The check, the reference reader (CGAL's for OFF and STL, trigrasp's own for OBJ and PLY), and
// the soup's own validity.
PolygonSoup ReferenceOrReadError(std::string text, const std::string& format, bool strict) {
  internal::RawSoup raw;
  if (format == "OBJ") {
    raw = internal::ReadObj(text, strict);
  } else if (format == "PLY") {
    raw = internal::ReadPly(text);
  } else {
    std::vector<Point3> points;
    std::vector<Polygon> polygons;
    bool ok = false;
    internal::StlFacets facets;
    if (format == "OFF") {
      internal::PrecheckOff(text, strict);
    } else {
      facets = internal::PrecheckStl(text);
    }
    {
      std::istringstream in(text, std::ios::in | std::ios::binary);
      SilenceCerr silence;
      if (format == "OFF") {
        ok = CGAL::IO::read_OFF(in, points, polygons);
      } else {
        std::vector<std::array<std::size_t, 3>> triangles;
        ok = CGAL::IO::read_STL(in, points, triangles);
        // CGAL's reader refuses a facet of fewer than 3 vertices: unless strict, they are
        // blanked out for it and read again, and become empty polygons where they stood.
        std::vector<std::size_t> empty;
        if (!ok && !strict && !facets.short_facets.empty()) {
          std::string blanked = text;
          for (const auto& [begin, end] : facets.short_bytes)
            blanked.replace(begin, end - begin, end - begin, ' ');
          std::istringstream again(blanked, std::ios::in | std::ios::binary);
          points.clear();
          triangles.clear();
          ok = CGAL::IO::read_STL(again, points, triangles);
          empty = facets.short_facets;
        }
        const std::size_t count = triangles.size() + empty.size();
        for (std::size_t facet = 0, next = 0; facet < count; ++facet) {
          if (next < triangles.size() && !std::binary_search(empty.begin(), empty.end(), facet)) {
            const auto& t = triangles[next++];
            polygons.push_back({t[0], t[1], t[2]});
          } else {
            polygons.emplace_back();
          }
        }
      }
    }
    if (!ok && !strict && facets.first_long_facet >= 0)
      throw ReadError("cannot parse STL: facet " + std::to_string(facets.first_long_facet) +
                      " has more than 3 vertices (an STL facet is a triangle)");
    if (!ok) throw ReadError("cannot parse " + format + " file");
    raw.points.resize(points.size());
    for (size_t v = 0; v < points.size(); ++v)
      raw.points[v] = {points[v].x(), points[v].y(), points[v].z()};
    for (const Polygon& polygon : polygons) {
      for (const std::size_t index : polygon) raw.indices.push_back(static_cast<long long>(index));
      raw.starts.push_back(raw.indices.size());
    }
  }

  const std::vector<std::array<double, 3>>& points = raw.points;
  for (size_t v = 0; v < points.size(); ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(points[v][k]))
        throw ReadError(
            internal::NonFinite(static_cast<long long>(v), std::to_string(points[v][k])));
  const std::size_t num_polygons = raw.starts.size() - 1;
  const long long nv = static_cast<long long>(points.size());
  for (size_t f = 0; f < num_polygons; ++f) {
    const std::size_t size = raw.starts[f + 1] - raw.starts[f];
    if (strict && size < 3)
      throw ReadError("face " + std::to_string(f) + " has " + std::to_string(size) +
                      " vertices (at least 3 needed)");
    for (std::size_t i = raw.starts[f]; i < raw.starts[f + 1]; ++i)
      if (raw.indices[i] < 0 || raw.indices[i] >= nv)
        throw ReadError(internal::OutOfRange(static_cast<long long>(f), raw.indices[i], nv));
  }
  if (num_polygons == 0) throw ReadError("no faces");
  if (points.size() > static_cast<std::size_t>(INT_MAX) ||
      raw.indices.size() > static_cast<std::size_t>(INT_MAX))
    throw ReadError("more than " + std::to_string(INT_MAX) + " vertices");
  PolygonSoup soup;
  soup.format = format;
  soup.points = std::move(raw.points);
  soup.starts.assign(raw.starts.begin(), raw.starts.end());
  soup.indices.assign(raw.indices.begin(), raw.indices.end());
  soup.line_elements_ignored = raw.line_elements_ignored;
  soup.point_elements_ignored = raw.point_elements_ignored;
  return soup;
}

PolygonSoup ReadOrReadError(const std::string& path, bool fast, bool strict) {
  const std::string format = FormatOf(path);
  const MappedFile file(path);
  const std::string_view bytes = file.bytes();
  if (bytes.find_first_not_of(" \t\r\n") == std::string_view::npos) throw ReadError("empty file");
  if (fast) {
    std::optional<PolygonSoup> soup = internal::ReadPolygonSoupFast(
        bytes, format, [&file](std::size_t offset) { file.Release(offset); });
    if (soup) return std::move(*soup);
  }
  return ReferenceOrReadError(std::string(bytes), format, strict);
}

// Runs `read`, turning whatever it throws into InputError "PATH: reason".
template <typename Read>
PolygonSoup WithPath(const std::string& path, Read read) {
  try {
    return read();
  } catch (const ReadError& r) {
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

PolygonSoup ReadPolygonSoup(const std::string& path, const LoadOptions& options) {
  return WithPath(path, [&] { return ReadOrReadError(path, true, options.strict); });
}

namespace internal {

PolygonSoup ReadPolygonSoupReference(const std::string& path, const LoadOptions& options) {
  return WithPath(path, [&] { return ReadOrReadError(path, false, options.strict); });
}

}  // namespace internal
}  // namespace trigrasp
