#pragma once

// The mesh loader's check of a PLY file (its header, every count against the bytes, the x, y and z
// properties), for the point-cloud reader, which hands the file to PCL afterwards: PCL's PLY reader
// takes a negative count for a huge one and allocates it. A shared internal of the library
// (src/trigrasp/internal/): the mesh module implements it (mesh/ply_check.cpp) with its own
// reader's checks.

#include <string>

namespace trigrasp::internal {

// Empty when `bytes` (a whole file) passes the check; otherwise the reason, without the path.
std::string PlyProblem(const std::string& bytes);

}  // namespace trigrasp::internal
