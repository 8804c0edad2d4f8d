#pragma once

// One object's grasp labels as an HDF5 file (libhdf5 inside label_store.cpp), in a layout modelled
// on the ACRONYM data set's files:
//   /object  attributes: file (the mesh as listed), mesh_hash, scale, info (`trigrasp info`'s JSON)
//   /grasps  datasets (N grasps, n contacts): seeds (N) uint64, q (N), force_closure (N) uint8,
//            evaluations (N) int64, seconds (N), contacts_face (N, n) int64 (-1: no contact),
//            contacts_bary (N, n, 2), points (N, n, 3), normals (N, n, 3); with --min-mu
//            min_mu (N) (inf: no mu up to 10 closes the grasp); for plan-jaw width (N),
//            approach (N, 3) and pose (N, 4, 4). A value a grasp does not have is NaN.
//            attributes: planner, settings (the run's settings as JSON)
//   /        attributes: label (the run's key: what must match for a rerun to keep the file),
//            index (the object's line of index.jsonl)
// Objects' and datasets' modification times are not recorded, so the same labels give the same
// bytes.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace trigrasp::app {

struct ObjectLabels {
  std::string file;       // the mesh as the input lists it
  std::string mesh_hash;  // FileHash of the mesh file
  double scale = 1.0;
  nlohmann::json info;  // MeshInfoJson of the (scaled) mesh
  std::string planner;  // plan, plan-jaw or sample
  nlohmann::json settings;
  std::string key;                      // the run's key
  nlohmann::json index;                 // the object's index line
  int contacts = 0;                     // n
  std::vector<nlohmann::json> records;  // one per grasp, as the planner's command writes it
  bool min_mu = false;
};

// Writes the labels to `path` (atomically: complete or absent). Throws InputError "PATH: why".
void WriteObjectLabels(const std::string& path, const ObjectLabels& labels);

// The root attributes label and index of a labels file, or nothing when the file is absent or
// not a complete labels file.
struct LabelsHead {
  std::string key;
  nlohmann::json index;
};
std::optional<LabelsHead> ReadLabelsHead(const std::string& path);

}  // namespace trigrasp::app
