#pragma once

#include <string>
#include <vector>

#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp {

// Reads OFF, OBJ, STL or PLY (by extension, case-insensitive; ReadPolygonSoup), repairs the
// polygon soup (RepairPolygonSoup: merges duplicated vertices, drops degenerate and repeated
// faces, triangulates polygons, orients the faces consistently and outward) and builds the
// TriangleMesh. When `patch_ids` is not empty it holds one id per input polygon; the ids follow
// their polygons through triangulation and repair. Throws InputError with the text
// "PATH: reason" for a missing or empty file, an unknown extension, a parse error, a truncated
// file, an index out of range, non-finite coordinates, non-manifold edges or no faces.
TriangleMesh LoadMesh(const std::string& path, const std::vector<int>& patch_ids = {});

// Writes OFF or OBJ (by extension), atomically (a temporary name, then a rename). Throws
// InputError for another extension or when the file cannot be written.
void WriteMesh(const TriangleMesh& mesh, const std::string& path);

}  // namespace trigrasp
