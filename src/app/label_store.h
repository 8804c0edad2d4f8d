#pragma once

// One object's grasp labels as an HDF5 file (libhdf5 inside label_store.cpp), in a layout made for
// numpy and modelled on the ACRONYM data set's files: numbers as numeric datasets and attributes,
// strings as UTF-8 strings, no JSON anywhere. docs/formats.md ("Label folders") is the schema:
//   /object    attributes: file, label_root, mesh_hash, scale, units and `trigrasp info`'s fields
//              (nested names joined by '_'); datasets center_of_mass (3), bbox_min, bbox_max (3)
//   /grasps    datasets of the N grasps (label_grasps.h), attributes of how they were chosen
//   /settings  attributes: the run's settings
//   /index     attributes: the object's line of index.jsonl
//   /          attributes: format, format_version, run_key (what a rerun must match)
// A value that is missing is NaN. Objects' and datasets' modification times are not recorded, so
// the same labels give the same bytes.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/label_grasps.h"

namespace trigrasp::app {

inline constexpr int kLabelsFormatVersion = 2;

struct ObjectLabels {
  std::string file;        // the mesh as the input lists it, relative to label_root
  std::string label_root;  // the input folder, or the manifest's folder (absolute)
  std::string mesh_hash;   // FileHash of the mesh file
  double scale = 1.0;
  std::string units = "m";  // the units of the mesh's coordinates after the scale
  nlohmann::json info;      // MeshInfoJson of the (scaled) mesh
  std::string planner;      // plan, plan-jaw or sample
  std::string contact;      // the run's contact type: hard or soft (what force_closure is of)
  nlohmann::json settings;
  std::string key;       // the run's key (its hash is stored)
  nlohmann::json index;  // the object's index line
  ObjectGraspLabels labels;
  double negatives = 0.0;  // the share of negatives asked for
  long robust_samples = 0;
};

// Writes the labels to `path` (atomically: complete or absent). Throws InputError "PATH: why".
void WriteObjectLabels(const std::string& path, const ObjectLabels& labels);

// The run key's hash and the index line of a labels file, or nothing when the file is absent or
// not a complete labels file of this format.
struct LabelsHead {
  std::string key_hash;
  nlohmann::json index;
};
std::optional<LabelsHead> ReadLabelsHead(const std::string& path);

// Whether `path` is an HDF5 file (by its signature), whatever it holds.
bool IsHdf5File(const std::string& path);

// What `trigrasp view` draws of a labels file: the object's mesh as the run read it, the gripper
// (the run's settings) and the grasps' datasets, flat in row-major order.
struct LabelFile {
  std::string file, label_root, units, mesh_hash;  // /object's attributes
  double scale = 1.0;
  std::string planner, contact;  // /grasps@planner, @contact
  std::string status, error;     // /index@status ("labelled" or "refused"), @error when refused
  long robust_samples = 0;
  nlohmann::json settings = nlohmann::json::object();  // /settings's attributes
  long grasps = 0, contacts = 0;                       // N and n
  std::vector<double> points, normals;                 // (N, n, 3)
  std::vector<double> q, q_soft, pfc, min_mu;          // (N)
  std::vector<std::uint8_t> positive, force_closure;   // (N)
  std::vector<double> transforms, width;               // the jaw: (N, 4, 4), (N)
  std::vector<std::uint8_t> collision_free;            // the jaw: (N)
};

// Reads a labels file of this format. Throws InputError "PATH: why" for a file that is not one
// (not HDF5, another format or version, a dataset missing or of the wrong shape).
LabelFile ReadLabelFile(const std::string& path);

// The hash that a file stores of a run key: FNV-1a (64 bits) as 16 hex digits.
std::string KeyHash(const std::string& key);

}  // namespace trigrasp::app
