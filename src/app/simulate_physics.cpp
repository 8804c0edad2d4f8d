#include "app/simulate_physics.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iomanip>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>

#include <mujoco/mujoco.h>
#include <Eigen/Geometry>

#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/random.h"

namespace trigrasp::app {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

Eigen::Vector3d Vertex(const TriangleMesh& mesh, int f, int k) {
  return mesh.vertices().row(mesh.faces()(f, k)).transpose();
}

// MuJoCo reports warnings (a full contact buffer, an unstable step) through one global hook;
// each thread counts its own, so that a grasp's record says how many its simulation met.
thread_local int tls_warnings = 0;
void CountWarning(const char*) { ++tls_warnings; }

// mj_loadXML keeps the last model's text in a global: one load at a time.
std::mutex& LoadMutex() {
  static std::mutex mutex;
  return mutex;
}

void InstallWarningHook() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = CountWarning; });
}

// Shortest round-trip text of a number for the model's XML.
void Put(std::ostream& out, double x) { out << std::setprecision(17) << x; }
void Put(std::ostream& out, const Eigen::Vector3d& v) {
  Put(out, v.x());
  out << ' ';
  Put(out, v.y());
  out << ' ';
  Put(out, v.z());
}

// The rotation angle between two unit quaternions (w, x, y, z).
double TurnAngle(const double* a, const double* b) {
  double dot = 0.0;
  for (int i = 0; i < 4; ++i) dot += a[i] * b[i];
  return 2.0 * std::acos(std::min(1.0, std::abs(dot)));
}

struct FreeModel {
  mjModel* m = nullptr;
  mjData* base = nullptr;  // the state after the settle
  mjData* work = nullptr;
  ~FreeModel() {
    if (work) mj_deleteData(work);
    if (base) mj_deleteData(base);
    if (m) mj_deleteModel(m);
  }
};

}  // namespace

const char* SimulationOutcomeName(SimulationOutcome outcome) {
  switch (outcome) {
    case SimulationOutcome::kHeld:
      return "held";
    case SimulationOutcome::kContact:
      return "contact";
    case SimulationOutcome::kSettle:
      return "settle";
    case SimulationOutcome::kGravity:
      return "gravity";
    case SimulationOutcome::kWrench:
      return "wrench";
  }
  return "";
}

std::string PhysicsVersion() {
  const int v = mj_version();
  return "mujoco " + std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." +
         std::to_string(v % 10);
}

PhysicsScene::PhysicsScene(const TriangleMesh& mesh, const PhysicsOptions& options)
    : mesh_(mesh), options_(options) {
  if (!mesh.closed() || !mesh.volume() || !(*mesh.volume() > 0.0)) {
    throw InputError("simulate needs a closed mesh that bounds a volume (its mass and inertia)");
  }
  rho_ = mesh.max_radius();
  const double density = options.mass > 0.0 ? 1.0 : options.density;
  mass_ = PolyhedronMassProperties(mesh, density);
  if (options.mass > 0.0) {
    const double scale = options.mass / mass_.mass;
    mass_.mass = options.mass;
    mass_.inertia *= scale;
  }
  radius_ = options.fingertip_radius > 0.0 ? options.fingertip_radius : std::min(5e-3, 0.1 * rho_);
  nominal_depth_ = std::clamp(0.05 * rho_, 1e-3, 5e-3);
  depths_ = PrismDepths(mesh, nominal_depth_, options.wall_fraction);
  InstallWarningHook();
}

PhysicsScene::~PhysicsScene() = default;

std::vector<int> PhysicsScene::ReachableFaces(const std::vector<Contact>& contacts) const {
  // Until a test is decided the centre of mass has moved less than move_threshold rho and the
  // object turned less than turn_threshold, so no surface point moved more than their sum times
  // rho; a fingertip stays on its axis, follows the surface by at most that and the preload, and
  // touches what lies within its diameter. A face whose bounding sphere lies farther from every
  // planned contact cannot be touched before the test that stops it is decided.
  const double moved = (options_.move_threshold + options_.turn_threshold) * rho_;
  const double reach = 2.0 * radius_ + 2.0 * moved + options_.preload + nominal_depth_;
  std::vector<int> faces;
  for (int f = 0; f < mesh_.num_faces(); ++f) {
    const Eigen::Vector3d a = Vertex(mesh_, f, 0), b = Vertex(mesh_, f, 1), c = Vertex(mesh_, f, 2);
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    const double r =
        std::max({(a - centroid).norm(), (b - centroid).norm(), (c - centroid).norm()});
    for (const Contact& contact : contacts) {
      if ((contact.p - centroid).norm() - r <= reach) {
        faces.push_back(f);
        break;
      }
    }
  }
  return faces;
}

std::string PhysicsScene::ModelXml(const GraspToSimulate& grasp) const {
  const int n = static_cast<int>(grasp.contacts.size());
  const bool soft = grasp.torsion > 0.0;
  const double weight = mass_.mass * 9.81;
  const double grip = options_.grip > 0.0 ? options_.grip : options_.grip_weights * weight / n;
  const double finger_mass = std::max(0.01, mass_.mass);
  const double stiffness = grip / options_.preload;
  const double damping = 2.0 * std::sqrt(stiffness * finger_mass);
  const std::vector<int> faces = ReachableFaces(grasp.contacts);
  const Eigen::Vector3d& com = mass_.center_of_mass;
  const int nconmax = 48 * n + 32;

  std::ostringstream x;
  x << "<mujoco model=\"grasp\">\n<compiler angle=\"radian\"/>\n";
  x << "<option timestep=\"";
  Put(x, options_.timestep);
  x << "\" integrator=\"Euler\" solver=\"Newton\" iterations=\"100\" tolerance=\"1e-10\" "
       "jacobian=\"dense\" cone=\"elliptic\" impratio=\"1\" noslip_iterations=\"10\" "
       "gravity=\"0 0 0\"/>\n";
  x << "<size nconmax=\"" << nconmax << "\" njmax=\"" << 4 * nconmax << "\"/>\n";
  x << "<default><geom solref=\"0.004 1\" solimp=\"0.95 0.99 0.001\" condim=\"" << (soft ? 4 : 3)
    << "\" friction=\"";
  Put(x, grasp.mu);
  x << ' ';
  Put(x, soft ? grasp.torsion : 0.0);
  x << " 0\"/></default>\n<asset>\n";
  for (int f : faces) {
    const Eigen::Matrix<double, 6, 3> v = PrismVertices(mesh_, f, depths_(f));
    x << "<mesh name=\"p" << f << "\" vertex=\"";
    for (int k = 0; k < 6; ++k) {
      if (k) x << ' ';
      Put(x, Eigen::Vector3d(v.row(k).transpose() - com));
    }
    x << "\"/>\n";
  }
  x << "</asset>\n<worldbody>\n<body name=\"object\" pos=\"";
  Put(x, com);
  x << "\">\n<freejoint/>\n<inertial pos=\"0 0 0\" mass=\"";
  Put(x, mass_.mass);
  const Eigen::Matrix3d& I = mass_.inertia;
  x << "\" fullinertia=\"";
  for (double v : {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}) {
    Put(x, v);
    x << ' ';
  }
  x << "\"/>\n";
  for (int f : faces) {
    x << "<geom name=\"g" << f << "\" type=\"mesh\" mesh=\"p" << f
      << "\" contype=\"1\" conaffinity=\"0\" group=\"1\"/>\n";
  }
  x << "</body>\n";
  for (int i = 0; i < n; ++i) {
    const Contact& c = grasp.contacts[i];
    x << "<body name=\"finger" << i << "\" pos=\"";
    Put(x, Eigen::Vector3d(c.p + radius_ * c.n_out));
    x << "\">\n<joint name=\"slide" << i << "\" type=\"slide\" axis=\"";
    Put(x, Eigen::Vector3d(-c.n_out));
    x << "\" stiffness=\"";
    Put(x, stiffness);
    x << "\" springref=\"";
    Put(x, options_.preload);
    x << "\" damping=\"";
    Put(x, damping);
    x << "\"/>\n<inertial pos=\"0 0 0\" mass=\"";
    Put(x, finger_mass);
    x << "\" diaginertia=\"";
    const double inertia = 0.4 * finger_mass * radius_ * radius_;
    Put(x, Eigen::Vector3d::Constant(inertia));
    x << "\"/>\n<geom name=\"tip" << i << "\" type=\"sphere\" size=\"";
    Put(x, radius_);
    x << "\" contype=\"0\" conaffinity=\"1\"/>\n</body>\n";
  }
  x << "</worldbody>\n</mujoco>\n";
  return x.str();
}

SimulationResult PhysicsScene::Simulate(const GraspToSimulate& grasp) const {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(grasp.contacts.size());
  if (n < 1) throw InputError("simulate: a grasp needs at least one contact");
  SimulationResult result;
  tls_warnings = 0;
  const std::string xml = ModelXml(grasp);
  result.prisms = static_cast<int>(ReachableFaces(grasp.contacts).size());
  result.mass = mass_.mass;
  result.fingertip_radius = radius_;
  const double weight = mass_.mass * 9.81;
  result.grip = options_.grip > 0.0 ? options_.grip : options_.grip_weights * weight / n;
  const double total_grip = result.grip * n;

  FreeModel model;
  {
    std::lock_guard<std::mutex> lock(LoadMutex());
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    TRIGRASP_CHECK(mj_makeEmptyFileVFS(vfs.get(), "grasp.xml", static_cast<int>(xml.size())) == 0,
                   "MuJoCo's virtual file system refused the model");
    const int index = mj_findFileVFS(vfs.get(), "grasp.xml");
    std::memcpy(vfs->filedata[index], xml.data(), xml.size());
    char error[1000] = "";
    model.m = mj_loadXML("grasp.xml", vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
    if (!model.m) throw InputError(std::string("simulate: MuJoCo refused the model: ") + error);
  }
  mjModel* m = model.m;
  model.base = mj_makeData(m);
  model.work = mj_makeData(m);
  mjData* d = model.base;

  const int object = mj_name2id(m, mjOBJ_BODY, "object");
  const int qadr = m->jnt_qposadr[m->body_jntadr[object]];
  std::vector<int> finger_dof(n), finger_geom(n), finger_body(n);
  for (int i = 0; i < n; ++i) {
    const std::string s = std::to_string(i);
    finger_dof[i] = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, ("slide" + s).c_str())];
    finger_geom[i] = mj_name2id(m, mjOBJ_GEOM, ("tip" + s).c_str());
    finger_body[i] = mj_name2id(m, mjOBJ_BODY, ("finger" + s).c_str());
  }
  // The face of each prism geom, for its depth.
  std::vector<int> geom_face(m->ngeom, -1);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (name && name[0] == 'g') geom_face[g] = std::atoi(name + 1);
  }
  auto finger_of = [&](int geom) {
    for (int i = 0; i < n; ++i) {
      if (finger_geom[i] == geom) return i;
    }
    return -1;
  };

  const double rho = rho_;
  const double move_limit = options_.move_threshold * rho;
  auto set_gravity = [&](mjData* data, const Eigen::Vector3d& g) {
    for (int k = 0; k < 3; ++k) m->opt.gravity[k] = g(k);
    // The fingers' weight along their slides, compensated (2.2 has no gravcomp attribute).
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d axis = -grasp.contacts[i].n_out;
      data->qfrc_applied[finger_dof[i]] = -m->body_mass[finger_body[i]] * g.dot(axis);
    }
  };
  auto track_penetration = [&](const mjData* data) {
    for (int c = 0; c < data->ncon; ++c) {
      const mjContact& con = data->contact[c];
      const int g = geom_face[con.geom1] >= 0 ? con.geom1 : con.geom2;
      if (geom_face[g] < 0 || con.dist >= 0.0) continue;
      result.penetration = std::max(result.penetration, -con.dist / depths_(geom_face[g]));
    }
  };
  // Runs `steps` steps from the state in `data`; false once the object has moved or turned past
  // the thresholds from (ref_pos, ref_quat), where the run stops.
  auto run = [&](mjData* data, int steps, const double* ref_pos, const double* ref_quat,
                 const std::function<void(int)>& before, bool penetration) {
    for (int s = 0; s < steps; ++s) {
      if (before) before(s);
      mj_step(m, data);
      const double* pos = data->qpos + qadr;
      const double moved = std::sqrt((pos[0] - ref_pos[0]) * (pos[0] - ref_pos[0]) +
                                     (pos[1] - ref_pos[1]) * (pos[1] - ref_pos[1]) +
                                     (pos[2] - ref_pos[2]) * (pos[2] - ref_pos[2]));
      if (penetration) track_penetration(data);
      if (!(moved < move_limit) ||
          !(TurnAngle(data->qpos + qadr + 3, ref_quat) < options_.turn_threshold)) {
        return false;
      }
    }
    return true;
  };
  auto steps_of = [&](double seconds) {
    return static_cast<int>(std::lround(seconds / options_.timestep));
  };
  auto finish = [&](SimulationOutcome outcome, std::string message) {
    result.outcome = outcome;
    result.held = outcome == SimulationOutcome::kHeld;
    result.message = std::move(message);
    result.penetration_warning = result.penetration > options_.penetration_warning;
    result.physics_warnings = tls_warnings;
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };

  // The settle, without gravity.
  double pos0[3], quat0[4];
  std::copy(d->qpos + qadr, d->qpos + qadr + 3, pos0);
  std::copy(d->qpos + qadr + 3, d->qpos + qadr + 7, quat0);
  set_gravity(d, Eigen::Vector3d::Zero());
  const bool settled = run(d, steps_of(options_.settle_seconds), pos0, quat0, nullptr, true);
  mj_forward(m, d);
  // Each fingertip's contact: its deepest one, against the planned point moved with the object.
  Eigen::Map<const Eigen::Vector3d> x_obj(d->qpos + qadr);
  const Eigen::Quaterniond q_obj(d->qpos[qadr + 3], d->qpos[qadr + 4], d->qpos[qadr + 5],
                                 d->qpos[qadr + 6]);
  const Eigen::Matrix3d R = q_obj.normalized().toRotationMatrix();
  result.fingers.assign(n, FingerContactError());
  std::vector<double> deepest(n, std::numeric_limits<double>::infinity());
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    int i = finger_of(con.geom2);
    double sign = 1.0;  // frame's normal from geom1 to geom2: outward when geom2 is the tip
    if (i < 0) {
      i = finger_of(con.geom1);
      sign = -1.0;
    }
    if (i < 0 || con.dist > deepest[i]) continue;
    deepest[i] = con.dist;
    const Eigen::Vector3d planned_p = x_obj + R * (grasp.contacts[i].p - mass_.center_of_mass);
    const Eigen::Vector3d planned_n = R * grasp.contacts[i].n_out;
    const Eigen::Vector3d normal = sign * Eigen::Vector3d(con.frame[0], con.frame[1], con.frame[2]);
    result.fingers[i].touching = true;
    result.fingers[i].distance =
        (Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]) - planned_p).norm();
    result.fingers[i].normal_angle = std::acos(std::clamp(normal.dot(planned_n), -1.0, 1.0));
  }
  if (!settled) return finish(SimulationOutcome::kSettle, "the object moved during the settle");
  for (int i = 0; i < n; ++i) {
    if (!result.fingers[i].touching) {
      return finish(SimulationOutcome::kContact,
                    "fingertip " + std::to_string(i) + " does not touch the object");
    }
  }
  double pos_ref[3], quat_ref[4];
  std::copy(d->qpos + qadr, d->qpos + qadr + 3, pos_ref);
  std::copy(d->qpos + qadr + 3, d->qpos + qadr + 7, quat_ref);

  // Gravity along each axis, each from the settled state.
  const char* kAxes[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  std::string fell;
  for (int a = 0; a < 6; ++a) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    g(a / 2) = (a % 2 == 0 ? 9.81 : -9.81);
    mjData* w = mj_copyData(model.work, m, d);
    set_gravity(w, g);
    if (run(w, steps_of(options_.gravity_seconds), pos_ref, quat_ref, nullptr, true)) {
      result.gravity_held.push_back(kAxes[a]);
    } else if (fell.empty()) {
      fell = kAxes[a];
    }
  }
  set_gravity(model.work, Eigen::Vector3d::Zero());
  for (int k = 0; k < 3; ++k) m->opt.gravity[k] = 0.0;

  // The wrench test: random unit directions of (force, torque / rho), then Q's facet direction.
  Rng rng = StreamRng(options_.seed, 0);
  for (int k = 0; k < options_.directions; ++k) {
    Vector6 u;
    do {
      for (int j = 0; j < 6; ++j) u(j) = StandardNormal(rng);
    } while (!(u.norm() > 1e-12));
    result.directions.push_back(u.normalized());
  }
  const bool has_facet = grasp.facet_normal.norm() > 0.0;
  // The hull reaches Q along the facet's normal u: the grasp can push Q u, so it resists the
  // disturbance -Q u at unit grip.
  if (has_facet) result.directions.push_back(-grasp.facet_normal.normalized());
  const int ramp = steps_of(options_.ramp_seconds), hold = steps_of(options_.hold_seconds);
  auto probe = [&](const Vector6& u, double load) {
    mjData* w = mj_copyData(model.work, m, d);
    set_gravity(w, Eigen::Vector3d::Zero());
    const double newtons = load * total_grip;
    return run(
        w, ramp + hold, pos_ref, quat_ref,
        [&](int s) {
          const double f = newtons * std::min(1.0, (s + 1.0) / std::max(1, ramp));
          for (int j = 0; j < 3; ++j) {
            w->xfrc_applied[6 * object + j] = f * u(j);
            w->xfrc_applied[6 * object + 3 + j] = f * rho * u(3 + j);
          }
        },
        false);
  };
  for (const Vector6& u : result.directions) {
    double lo = options_.min_load, hi = options_.max_load, load = 0.0;
    if (!probe(u, lo)) {
      load = 0.0;
    } else if (probe(u, hi)) {
      load = hi;
    } else {
      for (int b = 0; b < options_.bisections; ++b) {
        const double mid = std::sqrt(lo * hi);
        (probe(u, mid) ? lo : hi) = mid;
      }
      load = lo;
    }
    result.loads.push_back(load);
  }
  result.q_sim =
      result.loads.empty() ? 0.0 : *std::min_element(result.loads.begin(), result.loads.end());
  result.q_sim_facet = has_facet ? result.loads.back() : std::numeric_limits<double>::quiet_NaN();
  if (!fell.empty()) {
    return finish(SimulationOutcome::kGravity, "the object fell under gravity along " + fell);
  }
  if (!(result.q_sim >= options_.min_q_sim)) {
    std::ostringstream message;
    message << "the grasp resisted " << result.q_sim
            << " x its grip along some wrench direction, under " << options_.min_q_sim;
    return finish(SimulationOutcome::kWrench, message.str());
  }
  return finish(SimulationOutcome::kHeld, "");
}

}  // namespace trigrasp::app
