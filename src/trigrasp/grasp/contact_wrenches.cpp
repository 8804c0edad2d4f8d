#include "trigrasp/grasp/contact_wrenches.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "trigrasp/error.h"
#include "trigrasp/grasp/friction_cone.h"

namespace trigrasp {
namespace {

// A normal whose length is off by more than this is a caller's mistake, not rounding.
constexpr double kUnitTolerance = 1e-6;

}  // namespace

bool GraspModel::IsValid(std::string* error) const {
  // The planner checks its model for every contact it builds: the stream is made only to say why.
  const bool mu_ok = mu >= 0.0 && mu <= kMaxMu;
  const bool edges_ok = cone_edges >= 3 && cone_edges <= kMaxConeEdges;
  const bool scale_ok = std::isfinite(torque_scale) && torque_scale > 0.0;
  const bool torsion_ok =
      contact == ContactType::kHard
          ? torsion == 0.0
          : std::isfinite(torsion) && torsion > 0.0 && torsion <= kMaxTorsionScale * torque_scale;
  if (mu_ok && edges_ok && torque_origin.allFinite() && scale_ok && torsion_ok) return true;
  std::ostringstream why;
  why.precision(17);
  if (!mu_ok) {
    why << "mu must be in [0, " << kMaxMu << "], got " << mu;
  } else if (!edges_ok) {
    why << "cone_edges must be in [3, " << kMaxConeEdges << "], got " << cone_edges;
  } else if (!torque_origin.allFinite()) {
    why << "torque_origin must be finite, got [" << torque_origin.x() << ", " << torque_origin.y()
        << ", " << torque_origin.z() << "]";
  } else if (!scale_ok) {
    why << "torque_scale must be finite and > 0, got " << torque_scale;
  } else if (contact == ContactType::kHard) {
    why << "torsion applies to soft contacts only, got " << torsion << " for a hard contact";
  } else {
    why << "torsion must be > 0 and at most " << kMaxTorsionScale << " times the torque scale "
        << torque_scale << ", got " << torsion;
  }
  if (error) *error = why.str();
  return false;
}

const char* ContactTypeName(ContactType type) {
  return type == ContactType::kSoft ? "soft" : "hard";
}

ContactType ParseContactType(const std::string& name) {
  if (name == "hard") return ContactType::kHard;
  if (name == "soft") return ContactType::kSoft;
  throw InputError("unknown contact type '" + name + "' (expected hard or soft)");
}

const char* TorqueOriginName(TorqueOrigin origin) {
  switch (origin) {
    case TorqueOrigin::kCentreOfMass:
      return "com";
    case TorqueOrigin::kMeshOrigin:
      return "mesh-origin";
    case TorqueOrigin::kBoundingBoxMin:
      return "bbox-min";
    case TorqueOrigin::kBoundingBoxCentre:
      return "bbox-centre";
  }
  return "?";
}

TorqueOrigin ParseTorqueOrigin(const std::string& name) {
  for (const TorqueOrigin o : {TorqueOrigin::kCentreOfMass, TorqueOrigin::kMeshOrigin,
                               TorqueOrigin::kBoundingBoxMin, TorqueOrigin::kBoundingBoxCentre}) {
    if (name == TorqueOriginName(o)) return o;
  }
  throw InputError("unknown torque origin '" + name +
                   "' (expected com, mesh-origin, bbox-min or bbox-centre)");
}

Eigen::Vector3d TorqueOriginOf(const TriangleMesh& mesh, TorqueOrigin origin) {
  switch (origin) {
    case TorqueOrigin::kCentreOfMass:
      return mesh.center_of_mass();
    case TorqueOrigin::kMeshOrigin:
      return Eigen::Vector3d::Zero();
    case TorqueOrigin::kBoundingBoxMin:
      return mesh.vertices().colwise().minCoeff().transpose();
    case TorqueOrigin::kBoundingBoxCentre:
      return 0.5 * (mesh.vertices().colwise().minCoeff() + mesh.vertices().colwise().maxCoeff())
                       .transpose();
  }
  return mesh.center_of_mass();
}

GraspModel MeshGraspModel(const TriangleMesh& mesh, double mu, int cone_edges) {
  GraspModel model;
  model.mu = mu;
  model.cone_edges = cone_edges;
  model.torque_origin = mesh.center_of_mass();
  model.torque_scale = mesh.max_radius();
  return model;
}

namespace {

// Throws InputError unless the contact's point is finite and its normal a unit vector.
void CheckContact(const Contact& contact) {
  if (!contact.p.allFinite()) {
    std::ostringstream why;
    why.precision(17);
    why << "contact point must be finite, got [" << contact.p.x() << ", " << contact.p.y() << ", "
        << contact.p.z() << "]";
    throw InputError(why.str());
  }
  if (!contact.n_out.allFinite() || std::abs(contact.n_out.norm() - 1.0) > kUnitTolerance) {
    std::ostringstream why;
    why.precision(17);
    why << "contact normal must have unit length, got [" << contact.n_out.x() << ", "
        << contact.n_out.y() << ", " << contact.n_out.z() << "]";
    throw InputError(why.str());
  }
}

// The wrenches of a checked contact under a valid model, into the 6 by w block `out`.
template <typename Block>
void WriteContactWrenches(const Contact& contact, const GraspModel& model, Block&& out) {
  const int m = model.cone_edges;
  internal::WriteFrictionCone(-contact.n_out, model.mu, m, out.leftCols(m).template topRows<3>());
  const Eigen::Vector3d r = (contact.p - model.torque_origin) / model.torque_scale;
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Vector3d d = out.col(j).template head<3>();
    out.col(j).template tail<3>() = r.cross(d);
  }
  if (model.contact == ContactType::kSoft) {
    const Eigen::Vector3d t = (model.torsion / model.torque_scale) * contact.n_out;
    out.col(m) << 0.0, 0.0, 0.0, t;
    out.col(m + 1) << 0.0, 0.0, 0.0, -t;
  }
}

}  // namespace

void ContactWrenchesOf(const Contact& contact, const GraspModel& model, Wrenches* out) {
  CheckContact(contact);
  // The model's checks are a handful of comparisons, next to the cone's arithmetic.
  std::string error;
  if (!model.IsValid(&error)) throw InputError(error);
  out->resize(6, model.wrenches_per_contact());
  WriteContactWrenches(contact, model, *out);
}

namespace internal {

void ContactWrenchesOfValidModel(const Contact& contact, const GraspModel& model, Wrenches* out) {
  CheckContact(contact);
  out->resize(6, model.wrenches_per_contact());
  WriteContactWrenches(contact, model, *out);
}

}  // namespace internal

Wrenches ContactWrenches(const std::vector<Contact>& contacts, const GraspModel& model) {
  std::string error;
  if (!model.IsValid(&error)) throw InputError(error);
  const int m = model.wrenches_per_contact();
  Wrenches W(6, static_cast<Eigen::Index>(contacts.size()) * m);
  for (size_t i = 0; i < contacts.size(); ++i) {
    try {
      CheckContact(contacts[i]);
    } catch (const InputError& e) {
      throw InputError("contact " + std::to_string(i) + ": " + e.what());
    }
    WriteContactWrenches(contacts[i], model, W.middleCols(static_cast<Eigen::Index>(i) * m, m));
  }
  return W;
}

}  // namespace trigrasp
