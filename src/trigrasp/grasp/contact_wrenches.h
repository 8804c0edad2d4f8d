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

// A soft contact's torsion is at most this many times the torque scale (torques are divided by
// it: beyond, the torsional wrenches would dwarf every other column).
inline constexpr double kMaxTorsionScale = 1e6;

// How a fingertip touches the object.
enum class ContactType {
  kHard,  // a point contact with friction: the m edges of its friction cone (the paper's)
  // A soft finger: the cone's edges and the torsional friction wrenches +-[0; gamma n / rho],
  // the moment about the contact normal n that the contact patch resists (GraspModel::torsion).
  kSoft,
};
const char* ContactTypeName(ContactType type);  // "hard", "soft"
// Throws InputError naming the bad value and the accepted ones.
ContactType ParseContactType(const std::string& name);

// The friction model and the torque convention: w = [d ; (p - torque_origin) x d / torque_scale]
// for each cone edge d, and for a soft contact also w = [0 ; +-torsion n / torque_scale].
struct GraspModel {
  double mu = 0.5;                                          // friction coefficient
  int cone_edges = 8;                                       // m
  Eigen::Vector3d torque_origin = Eigen::Vector3d::Zero();  // c, the centre of mass by default
  double torque_scale = 1.0;                                // rho, the largest radius by default
  ContactType contact = ContactType::kHard;
  // kSoft only: gamma, the largest torsional moment per unit normal force, a length in mesh
  // units (the torsional friction coefficient times the contact patch's radius); > 0.
  double torsion = 0.0;

  // The wrench columns of one contact: m, and 2 more for a soft contact.
  int wrenches_per_contact() const { return cone_edges + (contact == ContactType::kSoft ? 2 : 0); }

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

// 6 by (n w) elementary wrenches, w = model.wrenches_per_contact(): column i w + j is edge j of
// contact i's cone (j < m), then for a soft contact its two torsional wrenches. The cone opens
// around the inward normal -n_out. Throws InputError for an invalid model or a non-unit normal.
Wrenches ContactWrenches(const std::vector<Contact>& contacts, const GraspModel& model);

// 6 by w: the wrenches of one contact, written into `out` (resized when needed).
void ContactWrenchesOf(const Contact& contact, const GraspModel& model, Wrenches* out);

namespace internal {

// ContactWrenchesOf for a model that its caller validated once at its own public boundary (the
// planner, for every candidate it builds): the contact is checked, the model is not.
void ContactWrenchesOfValidModel(const Contact& contact, const GraspModel& model, Wrenches* out);

}  // namespace internal

// The contact at a mesh point: its position and the face's outward normal.
Contact ContactAt(const TriangleMesh& mesh, const SurfacePoint& point);

}  // namespace trigrasp
