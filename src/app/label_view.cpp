#include "app/label_view.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <Eigen/Core>

#include "app/files.h"
#include "trigrasp/error.h"

namespace trigrasp::app {
namespace {

double Setting(const LabelFile& labels, const std::string& labels_path, const std::string& key) {
  const nlohmann::json& s = labels.settings;
  if (!s.contains(key) || !s[key].is_number()) {
    throw InputError(labels_path + ": /settings has no number " + key + " (the gripper)");
  }
  return s[key].get<double>();
}

// A number for the page's JSON: NaN (a missing value) as null, which is what JSON has for it.
nlohmann::json Number(double x) { return std::isnan(x) ? nlohmann::json() : nlohmann::json(x); }

}  // namespace

MeshInput LoadLabelMesh(const LabelFile& labels, const std::string& labels_path,
                        const std::string& mesh_path) {
  if (labels.status == "refused") {
    throw InputError(labels_path + ": an object trigrasp label refused (" + labels.error +
                     "): it has no grasps to draw");
  }
  std::string path = mesh_path;
  if (path.empty()) {
    const std::filesystem::path file(labels.file);
    path = file.is_absolute() ? file.string()
                              : (std::filesystem::path(labels.label_root) / file).string();
  }
  MeshInputOptions options;  // the scale recorded is the whole factor, the unit's included
  options.strict = labels.settings.value("strict", 0) != 0;
  options.fill_holes = labels.settings.value("fill_holes", 0) != 0;
  MeshInput input = [&] {
    try {
      return LoadMeshInput(path, "", options, labels.scale);
    } catch (const InputError& e) {
      throw InputError(labels_path + ": its mesh cannot be read (" + e.what() +
                       "); give it: trigrasp view MESH " + labels_path);
    }
  }();
  if (input.hash != labels.mesh_hash) {
    throw InputError(labels_path + ": labelled on a mesh with hash \"" + labels.mesh_hash +
                     "\", and " + path + " has hash \"" + input.hash + "\" (another mesh)");
  }
  input.options.units = labels.units;
  return input;
}

std::vector<long> TopGrasps(const LabelFile& labels, long top, bool negatives) {
  const bool robust = labels.robust_samples > 0;
  const std::vector<double>& q = labels.contact == "soft" ? labels.q_soft : labels.q;
  auto key = [&](long i, int k) {
    const double x = k == 0 ? (robust ? labels.pfc[i] : q[i]) : q[i];
    return std::isnan(x) ? -std::numeric_limits<double>::infinity() : x;
  };
  auto better = [&](long a, long b) {
    for (int k = 0; k < 2; ++k) {
      if (key(a, k) != key(b, k)) return key(a, k) > key(b, k);
    }
    return a < b;
  };
  std::vector<long> out;
  for (const bool positive : {true, false}) {
    if (!positive && !negatives) break;
    std::vector<long> kind;
    for (long i = 0; i < labels.grasps; ++i) {
      if ((labels.positive[i] != 0) == positive) kind.push_back(i);
    }
    const long k = std::min<long>(top, static_cast<long>(kind.size()));
    std::partial_sort(kind.begin(), kind.begin() + k, kind.end(), better);
    out.insert(out.end(), kind.begin(), kind.begin() + k);
  }
  return out;
}

nlohmann::json LabelPageData(const LabelFile& labels, const MeshInput& input,
                             const std::string& labels_path, const ViewOptions& options) {
  const TriangleMesh& mesh = input.mesh;
  const bool jaw = labels.planner == "plan-jaw";
  JawBoxSizes sizes;
  if (jaw) {
    sizes.max_width = Setting(labels, labels_path, "jaw_max_width");
    sizes.finger_thickness = Setting(labels, labels_path, "jaw_finger_thickness");
    sizes.finger_width = Setting(labels, labels_path, "jaw_finger_width");
    sizes.finger_depth = Setting(labels, labels_path, "jaw_finger_depth");
    sizes.palm_length = Setting(labels, labels_path, "jaw_palm_length");
    sizes.palm_width = Setting(labels, labels_path, "jaw_palm_width");
    sizes.palm_depth = Setting(labels, labels_path, "jaw_palm_depth");
  }
  const std::vector<long> drawn =
      TopGrasps(labels, options.top.value_or(kDefaultTopGrasps), options.negatives);
  Eigen::Vector3d lo = mesh.bbox_min(), hi = mesh.bbox_max();
  const double radius = std::max((hi - lo).norm() / 2, 1e-12);
  const long n = labels.contacts;
  nlohmann::json grasps = nlohmann::json::array();
  long positives_drawn = 0;
  for (const long i : drawn) {
    const bool positive = labels.positive[i] != 0;
    positives_drawn += positive ? 1 : 0;
    nlohmann::json g = {{"index", i},
                        {"positive", positive},
                        {"q", Number(labels.q[i])},
                        {"q_soft", Number(labels.q_soft[i])},
                        {"pfc", Number(labels.pfc[i])},
                        {"force_closure", labels.force_closure[i] != 0}};
    g["contacts"] = nlohmann::json::array();
    for (long c = 0; c < n; ++c) {
      const double* p = &labels.points[3 * (i * n + c)];
      const double* v = &labels.normals[3 * (i * n + c)];
      g["contacts"].push_back({{"p", {p[0], p[1], p[2]}}, {"n", {v[0], v[1], v[2]}}});
    }
    if (jaw) {
      Eigen::Matrix4d pose;
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) pose(r, c) = labels.transforms[16 * i + 4 * r + c];
      }
      g["width"] = labels.width[i];
      g["collision_free"] = labels.collision_free[i] != 0;
      g["gripper"] = JawBoxesJson(pose, sizes);
      // The camera takes in the grippers drawn: every corner of their boxes.
      nlohmann::json boxes = g["gripper"]["fingers"];
      if (g["gripper"].contains("palm")) boxes.push_back(g["gripper"]["palm"]);
      for (const auto& box : boxes) {
        Eigen::Matrix4d m;
        for (int r = 0; r < 4; ++r) {
          for (int c = 0; c < 4; ++c) m(r, c) = box["matrix"][4 * r + c].get<double>();
        }
        for (int k = 0; k < 8; ++k) {
          Eigen::Vector4d corner(0, 0, 0, 1);
          for (int a = 0; a < 3; ++a) {
            corner[a] = ((k >> a) & 1 ? 0.5 : -0.5) * box["size"][a].get<double>();
          }
          const Eigen::Vector3d x = (m * corner).head<3>();
          lo = lo.cwiseMin(x);
          hi = hi.cwiseMax(x);
        }
      }
    }
    grasps.push_back(g);
  }
  nlohmann::json data;
  data["title"] = labels.planner + " labels of " + labels.file;
  AddMeshData(mesh, &data);
  data["contacts"] = nlohmann::json::array();
  data["paths"] = nlohmann::json::array();
  data["grasps"] = grasps;
  data["mu"] = labels.settings.value("mu", 0.5);
  data["cone_length"] = 0.15 * radius;
  data["marker_radius"] = 0.025 * radius;
  const bool robust = labels.robust_samples > 0;
  const std::string q_key = labels.contact == "soft" ? "q_soft" : "q";
  long positives = 0;
  for (const std::uint8_t p : labels.positive) positives += p != 0 ? 1 : 0;
  nlohmann::json panel;
  panel["planner"] = labels.planner;
  panel["object"] = labels.file;
  panel["grasps"] = labels.grasps;
  panel["positives"] = positives;
  panel["negatives"] = labels.grasps - positives;
  panel["ranked_by"] = robust ? "pfc, then " + q_key : q_key;
  panel["positives_drawn"] = positives_drawn;
  panel["negatives_drawn"] = static_cast<long>(drawn.size()) - positives_drawn;
  panel["triangles"] = mesh.num_faces();
  panel["settings"] = labels.settings;
  data["panel"] = panel;
  data["panel_width"] = kPanelWidth;
  data["camera"] = CameraJson(lo, hi);
  return data;
}

}  // namespace trigrasp::app
