#pragma once

// The grasp model as a user chooses it: friction, the cones, the metric, the torque convention
// and the contact type, checked in the library's words, and the GraspModel they give on a mesh
// (or on a set of points). The command line and the Python module build their models here, so a
// C++ user of the library builds the same one.

#include <Eigen/Core>
#include <string>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/grasp/metric.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp {

// What rho, the torque scale of w = [d ; (p - c) x d / rho], is.
enum class TorqueScaleKind {
  kMaxRadius,   // "max_radius": the largest vertex distance from the centre of mass (default)
  kMeanRadius,  // "mean_radius": the mean vertex distance from the centre of mass
  kUnit,        // "unit": 1, the file's own units (a reading of the paper's)
  kLength,      // a length in mesh units
};

struct TorqueScale {
  TorqueScaleKind kind = TorqueScaleKind::kMaxRadius;
  double length = 1.0;  // kLength: rho itself, finite and > 0
};

// "max_radius", "mean_radius", "unit", or the length as the shortest text that reads back to it
// ("0.7", "200", "1e-09"). ParseTorqueScale reads it back.
std::string TorqueScaleName(const TorqueScale& scale);
// One of the names, or a number (a length; whether it is usable is IsValid's to say). Throws
// InputError "expected max_radius, mean_radius, unit or a number, got 'big'" otherwise.
TorqueScale ParseTorqueScale(const std::string& text);

// rho must lie within this factor of the object's largest radius, either way: beyond it the
// torques are rounding next to the forces (or the forces next to the torques), and Q says nothing.
inline constexpr double kTorqueScaleRange = 1e6;

// gamma, a soft contact's largest torsional moment per unit normal force: a length in mesh units
// or a multiple of rho.
struct Torsion {
  // The default, 5% of rho: a pad of a tenth of the object's radius with torsional friction 0.5.
  double value = 0.05;
  bool per_rho = true;  // value times rho; false: value is the length

  // gamma in mesh units for the torque scale rho.
  double LengthFor(double rho) const { return per_rho ? value * rho : value; }
};

// "0.05rho", or the length ("0.004"), in the shortest text that reads back. ParseTorsion reads
// it back.
std::string TorsionName(const Torsion& torsion);
// A number (a length) or a number followed by "rho". Throws InputError "expected a length or a
// multiple of rho like 0.05rho, got 'abc'" otherwise.
Torsion ParseTorsion(const std::string& text);

// The grasp model's options. The defaults are the command line's: mu 0.5, 8 cone edges, the
// paper's L1 metric, torques about the centre of mass scaled by the largest radius (so that Q
// does not change when the object is moved or scaled), hard contacts.
struct GraspModelOptions {
  double mu = 0.5;     // friction coefficient, in [0, kMaxMu]
  int cone_edges = 8;  // m, in [3, kMaxConeEdges]
  // The Q the model is judged by. The GraspModel does not hold it: the planner and the evaluators
  // take it (PlannerOptions::metric, QualityOptions::metric, GraspQuality).
  Metric metric = Metric::kL1;
  TorqueScale torque_scale;
  TorqueOrigin torque_origin = TorqueOrigin::kCentreOfMass;
  ContactType contact = ContactType::kHard;
  Torsion torsion;  // kSoft only; its range (> 0, at most kMaxTorsionScale rho) needs rho

  // False, and says why in *error (naming the field: "mu must be in [0, 100], got -1"), when an
  // option is out of range. What depends on the object (rho's range, gamma's) is checked by
  // MakeGraspModel.
  bool IsValid(std::string* error) const;
};

// The model on `mesh`: mu, m and the contact type as given; c the torque origin; rho as the
// torque scale says (the radii from the centre of mass), within kTorqueScaleRange of the largest
// radius; for a soft contact gamma = torsion.LengthFor(rho). Throws InputError when the options
// are invalid (IsValid), and OptionError naming "torque_scale" or "torsion" when rho or gamma is
// out of range for this mesh.
GraspModel MakeGraspModel(const TriangleMesh& mesh, const GraspModelOptions& options);

// The same on a set of points (a point cloud, one per row): c the points' centroid (whatever
// torque_origin says: a cloud has no centre of mass), the radii from it; with no points c = 0 and
// a largest radius of 1.
GraspModel MakeGraspModel(const Eigen::MatrixX3d& points, const GraspModelOptions& options);

}  // namespace trigrasp
