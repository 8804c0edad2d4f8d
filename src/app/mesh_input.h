#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/options.h"
#include "trigrasp/mesh/load_options.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp::app {

// The section of the mesh's options in --help and the docstrings; docs/cli.md uses the same.
inline constexpr const char* kMeshSection = "The mesh";

// How a command reads its mesh: the file's unit (the mesh is scaled to metres as it is read), and
// the loader's choices (LoadOptions::strict, LoadOptions::fill_holes).
struct MeshInputOptions {
  std::string units = "m";  // one of MeshUnits()
  bool strict = false;
  bool fill_holes = false;
};

// "m", "cm", "mm", "in".
const std::vector<std::string>& MeshUnits();
// Metres per unit: 1, 0.01, 0.001, 0.0254. The unit must be one of MeshUnits().
double MetresPerUnit(const std::string& units);

// units, strict, fill_holes, in kMeshSection.
OptionGroup<MeshInputOptions> MeshInputGroup();
// The group alone (`trigrasp info`, Python's load).
OptionTable MeshInputTable(MeshInputOptions* options);

// A mesh as the commands read it: the mesh, and the patch file beside it when there is one
// (NAME.patches.json next to NAME.off, see datasets/README.md), whose "face_patch" gives each
// face its patch id.
struct MeshInput {
  std::string path;
  std::string hash;  // FileHash of the mesh file: a record's "mesh_hash"
  TriangleMesh mesh;
  std::optional<std::string> patches_path;
  nlohmann::json patches;  // the patch file's "patches" array (null when absent)
  MeshInputOptions options;
  double scale = 1.0;  // what the file's coordinates were multiplied by (metres per unit)
};

// The patch file beside `mesh_path` (same stem, .patches.json), if it exists.
std::optional<std::string> PatchFileBeside(const std::string& mesh_path);

// Loads the mesh and, when present, its patch file (explicit_patches overrides the one beside
// it), its coordinates multiplied by MetresPerUnit(options.units) times `extra_scale` (a label
// manifest's scale). Throws InputError "PATH: reason" for a bad mesh or patch file.
MeshInput LoadMeshInput(const std::string& mesh_path, const std::string& explicit_patches = "",
                        const MeshInputOptions& options = {}, double extra_scale = 1.0);

// The mesh alone, its faces' patch ids given (from a patch file its caller read: smooth's), with
// no patch file recorded.
MeshInput LoadMeshWithPatchIds(const std::string& mesh_path, const std::vector<int>& face_patch,
                               const MeshInputOptions& options = {}, double extra_scale = 1.0);

// Adds to a record's settings the mesh's options that are not their defaults ("units" but "m",
// "strict", "fill_holes"), so that records read with the defaults keep their bytes.
void AddMeshSettings(const MeshInputOptions& options, nlohmann::json* settings);

// The mesh options a result's record was made with: its settings' "units", "strict" and
// "fill_holes" (AddMeshSettings), the defaults where absent, so that a command reading a result
// (view, simulate) reads its mesh as the result's command did. A unit that is not one of
// MeshUnits() is an InputError naming `where`.
MeshInputOptions RecordMeshOptions(const nlohmann::json& record, const std::string& where);

// A record's "mesh_input": {"units", "scale", "repairs": {what the loader repaired, counted}}.
nlohmann::json MeshInputJson(const MeshInput& input);
// What the loader repaired, skipped and closed (MeshDiagnostics), one count per key.
nlohmann::ordered_json MeshRepairsJson(const MeshDiagnostics& d);

// The likely unit mismatch between a mesh and a hand, or "" when there is none: when the hand's
// `opening` (its largest reach: a jaw's max_width, a hand's max_span; infinity or 0: none) is
// below a tenth of every extent of the mesh's bounding box, or when the mesh's largest extent is
// below a tenth of the hand's `finger` size (0: none). Names the unit that would make the mesh
// about a hand's size: "the mesh is 80 m across; is it in mm? (--units mm)".
std::string UnitMismatch(const MeshInput& input, double opening, double finger);

}  // namespace trigrasp::app
