#pragma once

// `trigrasp view`: a result on its mesh as one self-contained HTML page. The records it reads
// (one, or one of a JSON Lines file by its seed), the check that a record was made on the mesh,
// and the page's data; the page runs the viewer's script (src/viewer), which the caller reads.

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/options.h"

namespace trigrasp::app {

struct ViewOptions {
  std::string out;                       // the page; "" for RESULT with .html for its extension
  std::optional<std::uint64_t> episode;  // the record of this seed, of a JSON Lines RESULT
  // A labels file's page (label_view.h): how many of its top grasps, and whether its top
  // negatives too; given only for a labels file.
  std::optional<long> top;
  bool negatives = false;
};

// The grasps a labels page draws by default, of each kind.
inline constexpr long kDefaultTopGrasps = 10;

// The jaw's boxes as the page draws them: the fingers open at max_width, and the palm behind
// them (JawOptions' fields, planner/jaw.h).
struct JawBoxSizes {
  double max_width = 0.0, finger_thickness = 0.0, finger_width = 0.0, finger_depth = 0.0;
  double palm_length = 0.0, palm_width = 0.0, palm_depth = 0.0;  // palm_width 0: no palm
};

// {"fingers": [{"size", "matrix"} x 2], "palm": {"size", "matrix"}} (no "palm" without one): each
// box's size along its axes and its pose (row-major 4 x 4: `pose` times the box's centre in the
// grasp frame), without the path in that the collision check adds.
nlohmann::json JawBoxesJson(const Eigen::Matrix4d& pose, const JawBoxSizes& sizes);

// The page's mesh ("vertices", "faces": base64 float32 and uint32) into *data.
void AddMeshData(const TriangleMesh& mesh, nlohmann::json* data);

// The page's initial camera, looking at the box [lo, hi] (see `trigrasp view --help`).
nlohmann::json CameraJson(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

// The panel's width in pixels, left of the view (the page data says it: `panel_width`).
inline constexpr int kPanelWidth = 240;

// `trigrasp view`'s options, bound to *options.
OptionTable ViewTable(ViewOptions* options);

// The record the file at `path` holds: its one record, or the one of seed `episode` of its JSON
// Lines (required when it holds several). Throws InputError "PATH: why" for a file that is not a
// trigrasp result.
nlohmann::json ReadResultRecord(const std::string& path,
                                const std::optional<std::uint64_t>& episode);

// Throws InputError naming the difference when `record` was made on another mesh than `input`
// (its mesh_hash, or when it has none its triangle count and its contacts' positions).
void CheckSameMesh(const nlohmann::json& record, const MeshInput& input,
                   const std::string& result_path);

// The page's data: the mesh, the contacts, the paths, the jaw, the panel and the camera.
nlohmann::json PageData(const nlohmann::json& record, const MeshInput& input,
                        const std::string& result_path);

// The HTML page of `data` with the viewer's script `bundle` inlined.
std::string ViewPage(const nlohmann::json& data, const std::string& bundle);

// Where a page goes by default: RESULT with .html for its extension.
std::string DefaultPagePath(const std::string& result_path);

// Writes the page to `path` atomically; only a page of trigrasp view (or nothing) is replaced.
void WriteViewPage(const std::string& path, const std::string& page);

// Whether the file at `path` starts with HDF5's signature (at 0, or at 512, 1024, 2048, ...
// bytes after a user block): a labels file for `view`, told apart without libhdf5.
bool LooksLikeHdf5(const std::string& path);

// The text of a file; InputError "PATH: cannot read WHAT (why)" when it cannot be read.
std::string ReadFileText(const std::string& path, const std::string& what);

}  // namespace trigrasp::app
