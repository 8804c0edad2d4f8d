#include "trigrasp/grasp/grasp_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "trigrasp/error.h"
#include "trigrasp/format_number.h"

namespace trigrasp {
namespace {

// The shortest text that reads back to x, in positional notation where a person would write it
// so ("200", "0.001") and in exponent notation otherwise ("1e-09", "2.5e+20").
std::string ReadableNumber(double x) {
  const std::string shortest = FormatShortest(x);
  if (!std::isfinite(x) || x == 0.0) return shortest;
  const int exponent = static_cast<int>(std::floor(std::log10(std::abs(x))));
  if (exponent < -4 || exponent >= 16) return shortest;
  // The significant digits of the shortest form, written out in positional notation.
  for (int decimals = std::max(0, -exponent); decimals <= 17 + std::max(0, -exponent); ++decimals) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, x);
    if (std::strtod(text, nullptr) == x) return text;
  }
  return shortest;
}

// A number and nothing else (strtod's syntax; its range is the caller's to check).
bool ReadNumber(const std::string& text, double* x) {
  char* end = nullptr;
  *x = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0';
}

}  // namespace

std::string TorqueScaleName(const TorqueScale& scale) {
  switch (scale.kind) {
    case TorqueScaleKind::kMaxRadius:
      return "max_radius";
    case TorqueScaleKind::kMeanRadius:
      return "mean_radius";
    case TorqueScaleKind::kUnit:
      return "unit";
    case TorqueScaleKind::kLength:
      return ReadableNumber(scale.length);
  }
  return "?";
}

TorqueScale ParseTorqueScale(const std::string& text) {
  TorqueScale scale;
  if (text == "max_radius") return scale;
  if (text == "mean_radius") {
    scale.kind = TorqueScaleKind::kMeanRadius;
  } else if (text == "unit") {
    scale.kind = TorqueScaleKind::kUnit;
  } else if (ReadNumber(text, &scale.length)) {
    scale.kind = TorqueScaleKind::kLength;
  } else {
    throw InputError("expected max_radius, mean_radius, unit or a number, got '" + text + "'");
  }
  return scale;
}

std::string TorsionName(const Torsion& torsion) {
  return ReadableNumber(torsion.value) + (torsion.per_rho ? "rho" : "");
}

Torsion ParseTorsion(const std::string& text) {
  Torsion torsion;
  torsion.per_rho = text.size() > 3 && text.compare(text.size() - 3, 3, "rho") == 0;
  const std::string number = torsion.per_rho ? text.substr(0, text.size() - 3) : text;
  if (!ReadNumber(number, &torsion.value) || !std::isfinite(torsion.value)) {
    throw InputError("expected a length or a multiple of rho like 0.05rho, got '" + text + "'");
  }
  return torsion;
}

bool GraspModelOptions::IsValid(std::string* error) const {
  // The model's own checks of what is known before the object: mu, m, and a torque scale given
  // as a length.
  GraspModel model;
  model.mu = mu;
  model.cone_edges = cone_edges;
  if (torque_scale.kind == TorqueScaleKind::kLength) model.torque_scale = torque_scale.length;
  return model.IsValid(error);
}

namespace {

// rho of `points` about c, as the options say, checked against the largest radius.
double TorqueScaleOf(const Eigen::MatrixX3d& points, const Eigen::Vector3d& c, double max_radius,
                     const TorqueScale& scale) {
  double rho = max_radius;
  if (scale.kind == TorqueScaleKind::kLength) {
    rho = scale.length;
  } else if (scale.kind == TorqueScaleKind::kUnit) {
    rho = 1.0;
  } else if (scale.kind == TorqueScaleKind::kMeanRadius && points.rows() > 0) {
    rho = (points.rowwise() - c.transpose()).rowwise().norm().mean();
  }
  if (!(rho >= max_radius / kTorqueScaleRange && rho <= max_radius * kTorqueScaleRange)) {
    throw OptionError("torque_scale", "rho = " + FormatFull(rho) +
                                          " must be within 1e-6 to 1e6 times the object's largest "
                                          "radius " +
                                          FormatFull(max_radius));
  }
  return rho;
}

// The contact type and its torsion, once rho is known.
void SetContact(const GraspModelOptions& options, GraspModel* model) {
  model->contact = options.contact;
  if (options.contact != ContactType::kSoft) return;
  model->torsion = options.torsion.LengthFor(model->torque_scale);
  std::string error;
  if (!model->IsValid(&error)) throw OptionError("torsion", error);
}

void Validate(const GraspModelOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
}

}  // namespace

GraspModel MakeGraspModel(const TriangleMesh& mesh, const GraspModelOptions& options) {
  Validate(options);
  GraspModel model = MeshGraspModel(mesh, options.mu, options.cone_edges);
  model.torque_origin = TorqueOriginOf(mesh, options.torque_origin);
  model.torque_scale = TorqueScaleOf(mesh.vertices(), mesh.center_of_mass(), mesh.max_radius(),
                                     options.torque_scale);
  SetContact(options, &model);
  return model;
}

GraspModel MakeGraspModel(const Eigen::MatrixX3d& points, const GraspModelOptions& options) {
  Validate(options);
  GraspModel model;
  model.mu = options.mu;
  model.cone_edges = options.cone_edges;
  model.torque_origin = points.rows() > 0 ? Eigen::Vector3d(points.colwise().mean().transpose())
                                          : Eigen::Vector3d::Zero();
  const double max_radius =
      points.rows() > 0
          ? (points.rowwise() - model.torque_origin.transpose()).rowwise().norm().maxCoeff()
          : 1.0;
  model.torque_scale = TorqueScaleOf(points, model.torque_origin, max_radius, options.torque_scale);
  SetContact(options, &model);
  return model;
}

}  // namespace trigrasp
