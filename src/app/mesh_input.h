#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp::app {

// A mesh as the commands read it: the mesh, and the patch file beside it when there is one
// (NAME.patches.json next to NAME.off, see datasets/README.md), whose "face_patch" gives each
// face its patch id.
struct MeshInput {
  std::string path;
  std::string hash;  // FileHash of the mesh file: a record's "mesh_hash"
  TriangleMesh mesh;
  std::optional<std::string> patches_path;
  nlohmann::json patches;  // the patch file's "patches" array (null when absent)
};

// The patch file beside `mesh_path` (same stem, .patches.json), if it exists.
std::optional<std::string> PatchFileBeside(const std::string& mesh_path);

// Loads the mesh and, when present, its patch file (explicit_patches overrides the one beside
// it). Throws InputError "PATH: reason" for a bad mesh or patch file.
MeshInput LoadMeshInput(const std::string& mesh_path, const std::string& explicit_patches = "");

}  // namespace trigrasp::app
