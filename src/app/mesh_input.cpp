#include "app/mesh_input.h"

#include <filesystem>
#include <fstream>

#include "app/files.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp::app {

std::optional<std::string> PatchFileBeside(const std::string& mesh_path) {
  std::filesystem::path p(mesh_path);
  p.replace_extension(".patches.json");
  std::error_code ec;
  if (std::filesystem::is_regular_file(p, ec)) return p.string();
  return std::nullopt;
}

MeshInput LoadMeshInput(const std::string& mesh_path, const std::string& explicit_patches) {
  std::optional<std::string> patches_path =
      explicit_patches.empty() ? PatchFileBeside(mesh_path) : std::optional(explicit_patches);
  nlohmann::json patches;
  std::vector<int> face_patch;
  if (patches_path) {
    std::ifstream in(*patches_path);
    if (!in) throw InputError(*patches_path + ": cannot open file");
    const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) {
      throw InputError(*patches_path + ": cannot parse the patch file (not a JSON object)");
    }
    if (!j.contains("patches") || !j["patches"].is_array()) {
      throw InputError(*patches_path + ": no \"patches\" array");
    }
    patches = j["patches"];
    if (j.contains("face_patch")) {
      const auto& fp = j["face_patch"];
      if (!fp.is_array()) throw InputError(*patches_path + ": \"face_patch\" is not an array");
      for (const auto& id : fp) {
        if (!id.is_number_integer() || id.get<long>() < 0 ||
            id.get<long>() >= static_cast<long>(patches.size())) {
          throw InputError(*patches_path + ": \"face_patch\" holds an id that is not a patch");
        }
        face_patch.push_back(id.get<int>());
      }
    }
  }
  TriangleMesh mesh = LoadMesh(mesh_path, face_patch);
  return MeshInput{mesh_path, FileHash(mesh_path), std::move(mesh), patches_path,
                   std::move(patches)};
}

}  // namespace trigrasp::app
