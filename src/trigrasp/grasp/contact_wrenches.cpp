#include "trigrasp/grasp/contact_wrenches.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "trigrasp/error.h"
#include "trigrasp/grasp/friction_cone.h"

namespace trigrasp {

bool GraspModel::IsValid(std::string* error) const {
  std::ostringstream why;
  why.precision(17);
  if (!(std::isfinite(mu) && mu >= 0.0)) {
    why << "friction coefficient mu must be finite and >= 0, got " << mu;
  } else if (cone_edges < 3) {
    why << "cone edges m must be >= 3, got " << cone_edges;
  } else if (!torque_origin.allFinite()) {
    why << "torque origin must be finite, got [" << torque_origin.x() << ", " << torque_origin.y()
        << ", " << torque_origin.z() << "]";
  } else if (!(std::isfinite(torque_scale) && torque_scale > 0.0)) {
    why << "torque scale must be finite and > 0, got " << torque_scale;
  } else {
    return true;
  }
  if (error) *error = why.str();
  return false;
}

GraspModel MeshGraspModel(const TriangleMesh& mesh, double mu, int cone_edges) {
  GraspModel model;
  model.mu = mu;
  model.cone_edges = cone_edges;
  model.torque_origin = mesh.center_of_mass();
  model.torque_scale = mesh.max_radius();
  return model;
}

void ContactWrenchesOf(const Contact& contact, const GraspModel& model, Wrenches* out) {
  if (!contact.p.allFinite()) {
    std::ostringstream why;
    why.precision(17);
    why << "contact point must be finite, got [" << contact.p.x() << ", " << contact.p.y() << ", "
        << contact.p.z() << "]";
    throw InputError(why.str());
  }
  // FrictionCone checks mu, m and the normal's length (it sees the inward normal, so the message
  // is phrased for -n_out; report the outward one the caller gave instead).
  if (!contact.n_out.allFinite() || std::abs(contact.n_out.norm() - 1.0) > 1e-6) {
    std::ostringstream why;
    why.precision(17);
    why << "contact normal must have unit length, got [" << contact.n_out.x() << ", "
        << contact.n_out.y() << ", " << contact.n_out.z() << "]";
    throw InputError(why.str());
  }
  if (model.cone_edges >= 3) out->resize(6, model.cone_edges);  // FrictionCone rejects fewer
  FrictionCone(-contact.n_out, model.mu, model.cone_edges, out->topRows<3>());
  const Eigen::Vector3d r = (contact.p - model.torque_origin) / model.torque_scale;
  for (Eigen::Index j = 0; j < out->cols(); ++j) {
    const Eigen::Vector3d d = out->col(j).head<3>();
    out->col(j).tail<3>() = r.cross(d);
  }
}

Wrenches ContactWrenches(const std::vector<Contact>& contacts, const GraspModel& model) {
  std::string error;
  if (!model.IsValid(&error)) throw InputError(error);
  const int m = model.cone_edges;
  Wrenches W(6, static_cast<Eigen::Index>(contacts.size()) * m);
  Wrenches one;
  for (size_t i = 0; i < contacts.size(); ++i) {
    try {
      ContactWrenchesOf(contacts[i], model, &one);
    } catch (const InputError& e) {
      throw InputError("contact " + std::to_string(i) + ": " + e.what());
    }
    W.middleCols(static_cast<Eigen::Index>(i) * m, m) = one;
  }
  return W;
}

}  // namespace trigrasp
