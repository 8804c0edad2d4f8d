#pragma once

// What `trigrasp info` prints about a mesh, as a JSON object (the command and the Python module's
// Mesh.info() share it).

#include <nlohmann/json.hpp>

#include "cli/mesh_input.h"

namespace trigrasp::cli {

// vertices, triangles, closed, boundary_edges, components, non_manifold_edges,
// non_manifold_vertices, degenerate_faces, orientation_ambiguous, area, volume, center_of_mass,
// max_radius, bbox, and when present out_of_range and patches (see `trigrasp info --help`).
nlohmann::ordered_json MeshInfoJson(const MeshInput& input);

}  // namespace trigrasp::cli
