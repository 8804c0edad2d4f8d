#pragma once

#include <string>
#include <vector>

#include "trigrasp/mesh/load_options.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp {

// Reads OFF, OBJ, STL or PLY (by extension, case-insensitive; ReadPolygonSoup), multiplies every
// coordinate by options.scale (the file's unit in metres), repairs the polygon soup
// (RepairPolygonSoup: skips faces of fewer than 3 corners, merges duplicated vertices and
// boundary vertices within the tolerance, drops degenerate and repeated faces, triangulates
// polygons, splits non-manifold edges and vertices, orients the faces consistently and outward,
// and with options.fill_holes closes small holes for the centre of mass) and builds the
// TriangleMesh; its diagnostics() count what was done. When `patch_ids` is not empty it holds one
// id per input polygon; the ids follow their polygons through triangulation and repair. Throws
// InputError with the text "PATH: reason" for invalid options, a missing or empty file, an
// unknown extension, a parse error, a truncated file, an index out of range, non-finite
// coordinates (also once scaled) or no faces; with options.strict also for a face of fewer than
// 3 corners and for a non-manifold edge.
TriangleMesh LoadMesh(const std::string& path, const std::vector<int>& patch_ids = {},
                      const LoadOptions& options = {});

// Writes OFF or OBJ (by extension), atomically (a temporary name, then a rename). Throws
// InputError for another extension or when the file cannot be written.
void WriteMesh(const TriangleMesh& mesh, const std::string& path);

}  // namespace trigrasp
