// Reading a mesh file into a polygon soup: the one-pass readers (internal/one_pass_readers.cpp)
// for the plain layouts, and the line checks (internal/line_checks.cpp) with CGAL's readers for
// everything else and for every refusal.
#include "trigrasp/mesh/read_soup.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>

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

// The check, CGAL's reader, and the soup's own validity.
PolygonSoup ReferenceOrReadError(const std::string& text, const std::string& format) {
  std::vector<Point3> points;
  std::vector<Polygon> polygons;
  bool ok = false;
  {
    std::istringstream in(text, std::ios::in | std::ios::binary);
    SilenceCerr silence;
    if (format == "OFF") {
      internal::PrecheckOff(text);
      ok = CGAL::IO::read_OFF(in, points, polygons);
    } else if (format == "OBJ") {
      internal::PrecheckObj(text);
      ok = CGAL::IO::read_OBJ(in, points, polygons);
    } else if (format == "STL") {
      internal::PrecheckStl(text);
      std::vector<std::array<std::size_t, 3>> triangles;
      ok = CGAL::IO::read_STL(in, points, triangles);
      for (const auto& t : triangles) polygons.push_back({t[0], t[1], t[2]});
    } else {
      internal::PrecheckPly(text);
      ok = CGAL::IO::read_PLY(in, points, polygons);
    }
  }
  if (!ok) throw ReadError("cannot parse " + format + " file");

  for (size_t v = 0; v < points.size(); ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(points[v][k]))
        throw ReadError(
            internal::NonFinite(static_cast<long long>(v), std::to_string(points[v][k])));
  for (size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() < 3)
      throw ReadError("face " + std::to_string(f) + " has " + std::to_string(polygons[f].size()) +
                      " vertices (at least 3 needed)");
    for (std::size_t index : polygons[f])
      if (index >= points.size())
        throw ReadError(internal::OutOfRange(static_cast<long long>(f),
                                             static_cast<long long>(index),
                                             static_cast<long long>(points.size())));
  }
  if (polygons.empty()) throw ReadError("no faces");
  if (points.size() > static_cast<std::size_t>(INT_MAX))
    throw ReadError("more than " + std::to_string(INT_MAX) + " vertices");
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

PolygonSoup ReadOrReadError(const std::string& path, bool fast) {
  const std::string format = FormatOf(path);
  const MappedFile file(path);
  const std::string_view bytes = file.bytes();
  if (bytes.find_first_not_of(" \t\r\n") == std::string_view::npos) throw ReadError("empty file");
  if (fast) {
    std::optional<PolygonSoup> soup = internal::ReadPolygonSoupFast(
        bytes, format, [&file](std::size_t offset) { file.Release(offset); });
    if (soup) return std::move(*soup);
  }
  return ReferenceOrReadError(std::string(bytes), format);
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

PolygonSoup ReadPolygonSoup(const std::string& path) {
  return WithPath(path, [&] { return ReadOrReadError(path, true); });
}

namespace internal {

PolygonSoup ReadPolygonSoupReference(const std::string& path) {
  return WithPath(path, [&] { return ReadOrReadError(path, false); });
}

}  // namespace internal
}  // namespace trigrasp
