#pragma once

// Reading a mesh file into a polygon soup: the first of the loader's three units (read, repair,
// the TriangleMesh itself; load_mesh.h joins them).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "trigrasp/mesh/load_options.h"
#include "trigrasp/mesh/polygon_soup.h"

namespace trigrasp {

// Reads OFF, OBJ, STL or PLY (by extension, case-insensitive) into a polygon soup: every point
// finite, every polygon indices into the points, at least one polygon. Throws InputError
// "PATH: reason" for a missing or empty file, an unknown extension, a parse error, a truncated
// file, an index out of range, a non-finite coordinate or no faces. A face of fewer than 3
// corners is kept in the soup (the repair skips it), and refused with options.strict; OBJ's line
// (l) and point (p) elements are counted and left out.
//
// The common layouts (ASCII OFF; OBJ; ASCII and binary STL; ASCII and little-endian PLY with x,
// y, z and one face list) are parsed in one pass over the bytes. Anything else, and every file
// that pass is unsure of, goes to the reference readers behind a line-by-line check: CGAL's for
// OFF and STL, trigrasp's own for OBJ and PLY (the header-driven walk of every element and
// property in every encoding, which CGAL's PLY reader does not read). They decide acceptance and
// give the reason; the one pass accepts only what they accept, with the same points, polygons and
// counts (internal::ReadPolygonSoupReference; a test compares the two on a corpus).
PolygonSoup ReadPolygonSoup(const std::string& path, const LoadOptions& options = {});

namespace internal {

// Told, now and then, that the one pass will not read bytes before this offset again.
using ReleaseFn = std::function<void(std::size_t offset)>;

// The one-pass parse of `bytes` as `format` ("OFF", "OBJ", "STL", "PLY"); nothing when the file
// is not in a layout it reads or is not valid, which is then for the reference to judge.
std::optional<PolygonSoup> ReadPolygonSoupFast(std::string_view bytes, const std::string& format,
                                               const ReleaseFn& release = nullptr);

// The check and the reference readers alone (what ReadPolygonSoup falls back to).
PolygonSoup ReadPolygonSoupReference(const std::string& path, const LoadOptions& options = {});

}  // namespace internal

}  // namespace trigrasp
