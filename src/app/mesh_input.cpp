#include "app/mesh_input.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/files.h"
#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp::app {

const std::vector<std::string>& MeshUnits() {
  static const std::vector<std::string> units = {"m", "cm", "mm", "in"};
  return units;
}

double MetresPerUnit(const std::string& units) {
  if (units == "m") return 1.0;
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  TRIGRASP_CHECK(units == "in", ("a unit that is not one of MeshUnits: " + units).c_str());
  return 0.0254;
}

OptionGroup<MeshInputOptions> MeshInputGroup() {
  using T = MeshInputOptions;
  OptionGroup<T> g;
  Option units = MakeOption("units", "--units", OptionType::kChoice, "U",
                            "the unit of the mesh file's coordinates, m, cm, mm or in (default m): "
                            "the mesh is scaled to metres as it is read, and every length of the "
                            "result and of the options is in metres",
                            kMeshSection);
  units.choices = MeshUnits();
  g.options.push_back({units, [](const OptionValue& v, T* o) { o->units = Choose(v, MeshUnits()); },
                       [](const T& o) { return OptionValue(o.units); }});
  Option strict =
      MakeOption("strict", "--strict", OptionType::kSwitch, "",
                 "refuse instead of repair: a face of fewer than 3 corners refuses the "
                 "file, a non-manifold edge the mesh, and no vertices are merged within "
                 "a tolerance",
                 kMeshSection);
  g.options.push_back({strict, [](const OptionValue& v, T* o) { o->strict = std::get<bool>(v); },
                       [](const T& o) { return OptionValue(o.strict); }});
  Option fill = MakeOption("fill_holes", "--fill-holes", OptionType::kSwitch, "",
                           "close the small holes of an open mesh (boundaries up to half the "
                           "bounding box's diagonal long) for its centre of mass and volume; the "
                           "planner still walks on the faces of the file",
                           kMeshSection);
  g.options.push_back({fill, [](const OptionValue& v, T* o) { o->fill_holes = std::get<bool>(v); },
                       [](const T& o) { return OptionValue(o.fill_holes); }});
  return g;
}

OptionTable MeshInputTable(MeshInputOptions* options) {
  OptionTable table;
  table.Add(MeshInputGroup(), options);
  return table;
}

std::optional<std::string> PatchFileBeside(const std::string& mesh_path) {
  std::filesystem::path p(mesh_path);
  p.replace_extension(".patches.json");
  std::error_code ec;
  if (std::filesystem::is_regular_file(p, ec)) return p.string();
  return std::nullopt;
}

MeshInput LoadMeshInput(const std::string& mesh_path, const std::string& explicit_patches,
                        const MeshInputOptions& options, double extra_scale) {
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
  MeshInput input = LoadMeshWithPatchIds(mesh_path, face_patch, options, extra_scale);
  input.patches_path = std::move(patches_path);
  input.patches = std::move(patches);
  return input;
}

MeshInput LoadMeshWithPatchIds(const std::string& mesh_path, const std::vector<int>& face_patch,
                               const MeshInputOptions& options, double extra_scale) {
  LoadOptions load;
  load.strict = options.strict;
  load.fill_holes = options.fill_holes;
  load.scale = MetresPerUnit(options.units) * extra_scale;
  TriangleMesh mesh = LoadMesh(mesh_path, face_patch, load);
  return MeshInput{mesh_path, FileHash(mesh_path), std::move(mesh), std::nullopt, nullptr,
                   options,   load.scale};
}

nlohmann::ordered_json MeshRepairsJson(const MeshDiagnostics& d) {
  nlohmann::ordered_json j;
  j["duplicate_vertices_merged"] = d.duplicate_vertices_merged;
  j["vertices_merged_within_tolerance"] = d.vertices_merged_within_tolerance;
  j["merge_distance"] = d.merge_distance;
  j["degenerate_faces_dropped"] = d.degenerate_faces_dropped;
  j["duplicate_faces_dropped"] = d.duplicate_faces_dropped;
  j["inner_faces_dropped"] = d.inner_faces_dropped;
  j["polygons_triangulated"] = d.polygons_triangulated;
  j["faces_skipped_short"] = d.faces_skipped_short;
  j["line_elements_ignored"] = d.line_elements_ignored;
  j["point_elements_ignored"] = d.point_elements_ignored;
  j["non_manifold_edges_split"] = d.non_manifold_edges_split;
  j["non_manifold_vertices_split"] = d.non_manifold_vertices;
  j["one_sided_edges_cut"] = d.one_sided_edges_cut;
  j["reoriented"] = d.reoriented;
  j["holes"] = d.holes;
  j["holes_filled"] = d.holes_filled;
  return j;
}

void AddMeshSettings(const MeshInputOptions& options, nlohmann::json* settings) {
  if (options.units != "m") (*settings)["units"] = options.units;
  if (options.strict) (*settings)["strict"] = true;
  if (options.fill_holes) (*settings)["fill_holes"] = true;
}

MeshInputOptions RecordMeshOptions(const nlohmann::json& record, const std::string& where) {
  MeshInputOptions options;
  if (!record.is_object() || !record.contains("settings") || !record["settings"].is_object()) {
    return options;
  }
  const nlohmann::json& settings = record["settings"];
  if (settings.contains("units")) {
    const nlohmann::json& units = settings["units"];
    const std::vector<std::string>& known = MeshUnits();
    if (!units.is_string() ||
        std::find(known.begin(), known.end(), units.get<std::string>()) == known.end()) {
      throw InputError(where + ": settings.units is " + units.dump() +
                       ", not one of m, cm, mm, in");
    }
    options.units = units.get<std::string>();
  }
  const auto flag = [&](const char* key) {
    return settings.contains(key) && settings[key].is_boolean() && settings[key].get<bool>();
  };
  options.strict = flag("strict");
  options.fill_holes = flag("fill_holes");
  return options;
}

nlohmann::json MeshInputJson(const MeshInput& input) {
  return {{"units", input.options.units},
          {"scale", input.scale},
          {"repairs", nlohmann::json::parse(MeshRepairsJson(input.mesh.diagnostics()).dump())}};
}

std::string UnitMismatch(const MeshInput& input, double opening, double finger) {
  const Eigen::Vector3d extent = input.mesh.bbox_max() - input.mesh.bbox_min();
  const double across = extent.maxCoeff();
  const bool too_large =
      std::isfinite(opening) && opening > 0.0 && opening < extent.minCoeff() / 10;
  const bool too_small = finger > 0.0 && across < finger / 10;
  if (!too_large && !too_small) return "";
  // The unit that makes the file's numbers about a hand's size (0.1 m), on a log scale.
  const double file_across = across / input.scale;
  std::string best = input.options.units;
  double best_gap = std::abs(std::log(across / 0.1));
  for (const std::string& u : MeshUnits()) {
    const double gap = std::abs(std::log(file_across * MetresPerUnit(u) / 0.1));
    if (gap < best_gap) {
      best_gap = gap;
      best = u;
    }
  }
  // Three significant digits: "50", "0.08", "5e-05".
  const auto shown = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return std::string(buf);
  };
  std::ostringstream out;
  out << "the mesh is " << shown(across) << " m across";
  if (best != input.options.units) {
    out << "; is it in " << best << "? (--units " << best << ")";
  } else if (too_large) {
    out << ", beyond the hand's reach of " << shown(opening)
        << " m; are its units right? (--units)";
  } else {
    out << ", smaller than the hand's fingers of " << shown(finger)
        << " m; are its units right? (--units)";
  }
  return out.str();
}

}  // namespace trigrasp::app
