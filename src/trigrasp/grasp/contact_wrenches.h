#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp {

using Wrench = Eigen::Matrix<double, 6, 1>;
using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// A hard-finger contact: position p_W and outward unit surface normal n_out.
struct Contact {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_out = Eigen::Vector3d::UnitZ();
};

// The friction model and the torque convention: w = [d ; (p - torque_origin) x d / torque_scale].
struct GraspModel {
  double mu = 0.5;                                          // friction coefficient
  int cone_edges = 8;                                       // m
  Eigen::Vector3d torque_origin = Eigen::Vector3d::Zero();  // c, the centre of mass by default
  double torque_scale = 1.0;                                // rho, the largest radius by default

  // False, and says why in *error (naming the field: "cone_edges must be at least 3, got 2"),
  // when an option is out of range.
  bool IsValid(std::string* error) const;
};

// The point torques are taken about. The centre of mass (with rho the largest radius) makes Q
// independent of the object's placement and scale, and is the one to plan with; the others are
// the readings of a file's own frame that the fidelity study compares with the paper.
enum class TorqueOrigin {
  kCentreOfMass,       // "com": the volume (closed mesh) or area (open mesh) centroid
  kMeshOrigin,         // "mesh-origin": (0, 0, 0) of the file's coordinates
  kBoundingBoxMin,     // "bbox-min": the corner of the axis-aligned bounding box nearest -inf
  kBoundingBoxCentre,  // "bbox-centre": the centre of the axis-aligned bounding box
};
const char* TorqueOriginName(TorqueOrigin origin);
// Throws InputError naming the bad value and the accepted ones.
TorqueOrigin ParseTorqueOrigin(const std::string& name);
// The point of `mesh` that `origin` names.
Eigen::Vector3d TorqueOriginOf(const TriangleMesh& mesh, TorqueOrigin origin);

// mu and m as given, c and rho from the mesh (its centre of mass and max radius), so Q does not
// change when the object is scaled.
GraspModel MeshGraspModel(const TriangleMesh& mesh, double mu, int cone_edges);

// 6 by (n m) elementary wrenches: column i m + j is edge j of contact i's cone. The cone opens
// around the inward normal -n_out. Throws InputError for an invalid model or a non-unit normal.
Wrenches ContactWrenches(const std::vector<Contact>& contacts, const GraspModel& model);

// 6 by m: the wrenches of one contact, written into `out` (resized when needed).
void ContactWrenchesOf(const Contact& contact, const GraspModel& model, Wrenches* out);

namespace internal {

// ContactWrenchesOf for a model that its caller validated once at its own public boundary (the
// planner, for every candidate it builds): the contact is checked, the model is not.
void ContactWrenchesOfValidModel(const Contact& contact, const GraspModel& model, Wrenches* out);

}  // namespace internal

// The contact at a mesh point: its position and the face's outward normal.
Contact ContactAt(const TriangleMesh& mesh, const SurfacePoint& point);

}  // namespace trigrasp
