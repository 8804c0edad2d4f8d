#pragma once
// The steps the two halves of the mesh repair share (repair_soup.cpp reads polygons into
// triangles, repair_triangles.cpp repairs the triangles).
#include <array>
#include <cstddef>
#include <vector>

#include "trigrasp/mesh/load_options.h"
#include "trigrasp/mesh/repair_soup.h"

namespace trigrasp::internal {

// Which triangles repeat an earlier one's three vertices (in any order), per triangle.
std::vector<char> RepeatedTriangles(const std::vector<std::array<int, 3>>& triangles,
                                    std::size_t num_points);

// RepairTriangles on a CleanTriangles that carries the soup's diagnostics (repair_soup.h gives
// the steps).
CleanTriangles RepairTrianglesOf(CleanTriangles in, const LoadOptions& options);

}  // namespace trigrasp::internal
