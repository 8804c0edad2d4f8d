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

// A point's distance to the axis-aligned box [lo, hi].
double BoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
}

// The model's options, sizes and the contacts' defaults, shared by the fingertips' and the jaw's.
void AppendHeader(std::ostream& x, const PhysicsOptions& options, const GraspToSimulate& grasp,
                  int nconmax) {
  const bool soft = grasp.torsion > 0.0;
  x << "<mujoco model=\"grasp\">\n<compiler angle=\"radian\"/>\n";
  x << "<option timestep=\"";
  Put(x, options.timestep);
  x << "\" integrator=\"Euler\" solver=\"Newton\" iterations=\"100\" tolerance=\"1e-10\" "
       "jacobian=\"dense\" cone=\"elliptic\" impratio=\"1\" noslip_iterations=\"10\" "
       "gravity=\"0 0 0\"/>\n";
  x << "<size nconmax=\"" << nconmax << "\" njmax=\"" << 4 * nconmax << "\"/>\n";
  x << "<default><geom solref=\"0.004 1\" solimp=\"0.95 0.99 0.001\" condim=\"" << (soft ? 4 : 3)
    << "\" friction=\"";
  Put(x, grasp.mu);
  x << ' ';
  Put(x, soft ? grasp.torsion : 0.0);
  x << " 0\"/></default>\n";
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

// The model of an MJCF text; throws InputError when MuJoCo refuses it.
mjModel* LoadModel(const std::string& xml) {
  std::lock_guard<std::mutex> lock(LoadMutex());
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  TRIGRASP_CHECK(mj_makeEmptyFileVFS(vfs.get(), "grasp.xml", static_cast<int>(xml.size())) == 0,
                 "MuJoCo's virtual file system refused the model");
  const int index = mj_findFileVFS(vfs.get(), "grasp.xml");
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML("grasp.xml", vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) throw InputError(std::string("simulate: MuJoCo refused the model: ") + error);
  return m;
}

}  // namespace

std::vector<GeomPose> PhysicsScene::GeomPoses(const GraspToSimulate& grasp,
                                              const std::vector<std::string>& names) const {
  FreeModel model;
  model.m = LoadModel(ModelXml(grasp));
  model.base = mj_makeData(model.m);
  mj_forward(model.m, model.base);
  std::vector<GeomPose> poses;
  for (const std::string& name : names) {
    const int g = mj_name2id(model.m, mjOBJ_GEOM, name.c_str());
    if (g < 0) throw InputError("simulate: the model has no geom '" + name + "'");
    GeomPose pose;
    for (int r = 0; r < 3; ++r) {
      pose.position(r) = model.base->geom_xpos[3 * g + r];
      pose.half_size(r) = model.m->geom_size[3 * g + r];
      for (int c = 0; c < 3; ++c) pose.rotation(r, c) = model.base->geom_xmat[9 * g + 3 * r + c];
    }
    poses.push_back(pose);
  }
  return poses;
}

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
    case SimulationOutcome::kLift:
      return "lift";
    case SimulationOutcome::kShake:
      return "shake";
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

void PhysicsScene::AppendPrismAssets(std::ostream& x, const std::vector<int>& faces) const {
  const Eigen::Vector3d& com = mass_.center_of_mass;
  for (int f : faces) {
    const Eigen::Matrix<double, 6, 3> v = PrismVertices(mesh_, f, depths_(f));
    x << "<mesh name=\"p" << f << "\" vertex=\"";
    for (int k = 0; k < 6; ++k) {
      if (k) x << ' ';
      Put(x, Eigen::Vector3d(v.row(k).transpose() - com));
    }
    x << "\"/>\n";
  }
}

void PhysicsScene::AppendObject(std::ostream& x, const std::vector<int>& faces) const {
  x << "<body name=\"object\" pos=\"";
  Put(x, mass_.center_of_mass);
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
}

std::vector<int> PhysicsScene::JawReachableFaces(const JawToSimulate& jaw,
                                                 const std::vector<Contact>& contacts) const {
  // As ReachableFaces: until a test is decided no surface point moved more than (move_threshold
  // + turn_threshold) rho in the gripper's frame. Each finger sweeps from open to its contact's
  // plane across the axis: the contact's face lies under the middle of the finger's inner face,
  // so its prism stops the finger there, within that bound and the prism's depth. A face whose
  // bounding sphere lies farther from every box, swept, is never touched before a test is
  // decided.
  const double reach = (options_.move_threshold + options_.turn_threshold) * rho_ + nominal_depth_;
  const Eigen::Matrix3d R = jaw.pose.topLeftCorner<3, 3>();
  const Eigen::Vector3d origin = jaw.pose.topRightCorner<3, 1>();
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes = JawBoxes(jaw.jaw, 0.0);
  boxes[0].second.x() =
      std::max(boxes[0].second.x(), (R.transpose() * (contacts[0].p - origin)).x());
  boxes[1].first.x() = std::min(boxes[1].first.x(), (R.transpose() * (contacts[1].p - origin)).x());
  std::vector<int> faces;
  for (int f = 0; f < mesh_.num_faces(); ++f) {
    const Eigen::Vector3d a = Vertex(mesh_, f, 0), b = Vertex(mesh_, f, 1), c = Vertex(mesh_, f, 2);
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    const double r =
        std::max({(a - centroid).norm(), (b - centroid).norm(), (c - centroid).norm()});
    const Eigen::Vector3d local = R.transpose() * (centroid - origin);
    for (const auto& [lo, hi] : boxes) {
      if (BoxDistance(local, lo, hi) - r <= reach) {
        faces.push_back(f);
        break;
      }
    }
  }
  return faces;
}

std::string PhysicsScene::ModelXml(const GraspToSimulate& grasp) const {
  if (grasp.jaw) return JawModelXml(grasp);
  const int n = static_cast<int>(grasp.contacts.size());
  const double weight = mass_.mass * 9.81;
  const double grip = options_.grip > 0.0 ? options_.grip : options_.grip_weights * weight / n;
  const double finger_mass = std::max(0.01, mass_.mass);
  const double stiffness = grip / options_.preload;
  const double damping = 2.0 * std::sqrt(stiffness * finger_mass);
  const std::vector<int> faces = ReachableFaces(grasp.contacts);
  const int nconmax = 48 * n + 32;

  std::ostringstream x;
  AppendHeader(x, options_, grasp, nconmax);
  x << "<asset>\n";
  AppendPrismAssets(x, faces);
  x << "</asset>\n<worldbody>\n";
  AppendObject(x, faces);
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

std::string PhysicsScene::JawModelXml(const GraspToSimulate& grasp) const {
  const JawToSimulate& jaw = *grasp.jaw;
  const JawOptions& o = jaw.jaw;
  const double weight = mass_.mass * 9.81;
  const double grip = options_.grip > 0.0 ? options_.grip : options_.grip_weights * weight / 2;
  const double finger_mass = std::max(0.01, mass_.mass);
  // Heavy, so that a step's contact forces hardly move it before its state is set again.
  const double gripper_mass = std::max(1.0, 100.0 * mass_.mass);
  const std::vector<int> faces = JawReachableFaces(jaw, grasp.contacts);
  // A box meets a prism in one contact (MuJoCo 2.2's convex collider); three boxes.
  const int nconmax = std::min(3 * static_cast<int>(faces.size()), 1000) + 32;
  const Eigen::Matrix3d R = jaw.pose.topLeftCorner<3, 3>();
  const Eigen::Quaterniond q(R);
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes = JawBoxes(o, 0.0);
  auto box_geom = [&](const std::string& name, const Eigen::Vector3d& half,
                      const Eigen::Vector3d& pos, std::ostream& out) {
    out << "<geom name=\"" << name << "\" type=\"box\" size=\"";
    Put(out, half);
    out << "\" pos=\"";
    Put(out, pos);
    out << "\" contype=\"0\" conaffinity=\"1\"/>\n";
  };

  std::ostringstream x;
  AppendHeader(x, options_, grasp, nconmax);
  x << "<asset>\n";
  AppendPrismAssets(x, faces);
  x << "</asset>\n<worldbody>\n";
  AppendObject(x, faces);
  x << "<body name=\"gripper\" pos=\"";
  Put(x, Eigen::Vector3d(jaw.pose.topRightCorner<3, 1>()));
  x << "\" quat=\"";
  Put(x, q.w());
  x << ' ';
  Put(x, Eigen::Vector3d(q.x(), q.y(), q.z()));
  x << "\">\n<joint name=\"lift\" type=\"slide\" axis=\"0 0 -1\"/>\n<inertial pos=\"0 0 0\" "
       "mass=\"";
  Put(x, gripper_mass);
  x << "\" diaginertia=\"";
  Put(x, Eigen::Vector3d::Constant(gripper_mass * 1e-2));
  x << "\"/>\n";
  if (boxes.size() > 2) {
    box_geom("palm", (boxes[2].second - boxes[2].first) / 2, (boxes[2].second + boxes[2].first) / 2,
             x);
  }
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d half = (boxes[i].second - boxes[i].first) / 2;
    const std::string name = "finger" + std::to_string(i);
    x << "<body name=\"" << name << "\" pos=\"";
    Put(x, Eigen::Vector3d((boxes[i].second + boxes[i].first) / 2));
    x << "\">\n<joint name=\"" << name << "_slide\" type=\"slide\" axis=\""
      << (i == 0 ? "1 0 0" : "-1 0 0") << "\" limited=\"true\" range=\"0 ";
    Put(x, o.max_width / 2);
    x << "\" damping=\"";
    Put(x, grip / options_.closing_speed);
    x << "\"/>\n<inertial pos=\"0 0 0\" mass=\"";
    Put(x, finger_mass);
    x << "\" diaginertia=\"";
    const Eigen::Vector3d s2 = (2.0 * half).cwiseAbs2();
    Put(x, Eigen::Vector3d(finger_mass / 12 *
                           Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y())));
    x << "\"/>\n";
    box_geom(name + "_box", half, Eigen::Vector3d::Zero(), x);
    x << "</body>\n";
  }
  // The fingers are coupled, as a parallel jaw's are (one closes as far as the other): a load
  // along the axis is resisted by the coupling, not by one finger's force alone.
  x << "</body>\n</worldbody>\n<equality><joint joint1=\"finger0_slide\" "
       "joint2=\"finger1_slide\" polycoef=\"0 1 0 0 0\" solref=\"0.004 1\"/></equality>\n"
       "</mujoco>\n";
  return x.str();
}

SimulationResult PhysicsScene::Simulate(const GraspToSimulate& grasp) const {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(grasp.contacts.size());
  if (n < 1) throw InputError("simulate: a grasp needs at least one contact");
  const bool jaw = grasp.jaw.has_value();
  if (jaw && n != 2) throw InputError("simulate: a jaw's grasp needs two contacts");
  SimulationResult result;
  tls_warnings = 0;
  const std::string xml = ModelXml(grasp);
  result.prisms = static_cast<int>(
      (jaw ? JawReachableFaces(*grasp.jaw, grasp.contacts) : ReachableFaces(grasp.contacts))
          .size());
  result.mass = mass_.mass;
  result.jaw = jaw;
  result.fingertip_radius = jaw ? 0.0 : radius_;
  const double weight = mass_.mass * 9.81;
  result.grip = options_.grip > 0.0 ? options_.grip : options_.grip_weights * weight / n;
  const double total_grip = result.grip * n;

  FreeModel model;
  model.m = LoadModel(xml);
  mjModel* m = model.m;
  model.base = mj_makeData(m);
  model.work = mj_makeData(m);
  mjData* d = model.base;

  const int object = mj_name2id(m, mjOBJ_BODY, "object");
  const int qadr = m->jnt_qposadr[m->body_jntadr[object]];
  std::vector<int> finger_dof(n), finger_geom(n), finger_body(n);
  // Each finger's slide in the world, positive pressing on the object.
  std::vector<Eigen::Vector3d> finger_axis(n);
  for (int i = 0; i < n; ++i) {
    const std::string s = std::to_string(i);
    const std::string slide = jaw ? "finger" + s + "_slide" : "slide" + s;
    const std::string geom = jaw ? "finger" + s + "_box" : "tip" + s;
    finger_dof[i] = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, slide.c_str())];
    finger_geom[i] = mj_name2id(m, mjOBJ_GEOM, geom.c_str());
    finger_body[i] = mj_name2id(m, mjOBJ_BODY, ("finger" + s).c_str());
    const Eigen::Vector3d x_axis =
        jaw ? Eigen::Vector3d(grasp.jaw->pose.block<3, 1>(0, 0)) : Eigen::Vector3d::Zero();
    finger_axis[i] = jaw ? (i == 0 ? x_axis : Eigen::Vector3d(-x_axis)) : -grasp.contacts[i].n_out;
  }
  // The jaw's gripper: its slide back along the approach (the lift), set to a prescribed
  // height and speed before every step (at rest at 0 but in the lift and the shake).
  const int gripper = jaw ? mj_name2id(m, mjOBJ_BODY, "gripper") : -1;
  const int lift_dof = jaw ? m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "lift")] : -1;
  const int lift_qpos = jaw ? m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "lift")] : -1;
  const Eigen::Vector3d lift_axis =
      jaw ? Eigen::Vector3d(-grasp.jaw->pose.block<3, 1>(0, 2)) : Eigen::Vector3d::UnitZ();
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
  const double jaw_grip =
      options_.grip > 0.0 ? options_.grip : options_.grip_weights * mass_.mass * 9.81 / n;
  // The forces of gravity g with the gripper at height z, speed v and acceleration a along
  // lift_axis (the jaw's; 0 for fingertips): the fingers' weight and inertia along their slides
  // compensated (2.2 has no gravcomp attribute), the jaw's fingers pressed by the grip.
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  auto drive = [&](mjData* data, double z, double v, double a) {
    const Eigen::Vector3d frame_acceleration = a * lift_axis - gravity;
    for (int i = 0; i < n; ++i) {
      data->qfrc_applied[finger_dof[i]] =
          (jaw ? jaw_grip : 0.0) +
          m->body_mass[finger_body[i]] * frame_acceleration.dot(finger_axis[i]);
    }
    if (jaw) {
      data->qpos[lift_qpos] = z;
      data->qvel[lift_dof] = v;
      data->qfrc_applied[lift_dof] = m->body_subtreemass[gripper] * (a - gravity.dot(lift_axis));
    }
  };
  auto set_gravity = [&](mjData* data, const Eigen::Vector3d& g) {
    for (int k = 0; k < 3; ++k) m->opt.gravity[k] = g(k);
    gravity = g;
    drive(data, 0.0, 0.0, 0.0);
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
      if (jaw) drive(data, 0.0, 0.0, 0.0);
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
  // The jaw's fingers close from open first, at most at closing_speed.
  const double settle_seconds =
      options_.settle_seconds + (jaw ? grasp.jaw->jaw.max_width / 2 / options_.closing_speed : 0.0);
  const bool settled = run(d, steps_of(settle_seconds), pos0, quat0, nullptr, true);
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
      return finish(
          SimulationOutcome::kContact,
          (jaw ? "finger " : "fingertip ") + std::to_string(i) + " does not touch the object");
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

  // The jaw's lift and shake, from the settled state, as a gripper that came from above: gravity
  // along the approach, the lift back against it. Held while the object stays within the
  // thresholds of where it was in the gripper (which moves, without turning).
  std::string lost;
  if (jaw) {
    constexpr double kPi = 3.14159265358979323846;
    mjData* w = mj_copyData(model.work, m, d);
    set_gravity(w, -9.81 * lift_axis);
    const double h = options_.lift, lift_time = options_.lift_seconds;
    const double A = options_.shake_amplitude;
    const double omega = 2.0 * kPi * options_.shake_frequency;
    const int lift_steps = steps_of(lift_time);
    const int shake_steps = steps_of(options_.shake_cycles / options_.shake_frequency);
    auto held_for = [&](int steps, const std::function<Eigen::Vector3d(double)>& profile) {
      for (int s = 0; s < steps; ++s) {
        const Eigen::Vector3d zva = profile(s * options_.timestep);
        drive(w, zva(0), zva(1), zva(2));
        mj_step(m, w);
        const double z = profile((s + 1) * options_.timestep)(0);
        const double* pos = w->qpos + qadr;
        const Eigen::Vector3d moved =
            Eigen::Vector3d(pos[0] - pos_ref[0], pos[1] - pos_ref[1], pos[2] - pos_ref[2]) -
            z * lift_axis;
        if (!(moved.norm() < move_limit) ||
            !(TurnAngle(w->qpos + qadr + 3, quat_ref) < options_.turn_threshold)) {
          return false;
        }
      }
      return true;
    };
    // Half a cosine up by h in lift_time, then h + A (1 - cos(omega t)).
    result.lift_held = held_for(lift_steps, [&](double t) {
      const double k = kPi / lift_time, u = std::min(t, lift_time);
      return Eigen::Vector3d(h * (1.0 - std::cos(k * u)) / 2, h * k * std::sin(k * u) / 2,
                             h * k * k * std::cos(k * u) / 2);
    });
    if (result.lift_held) {
      result.shake_held = held_for(shake_steps, [&](double t) {
        return Eigen::Vector3d(h + A * (1.0 - std::cos(omega * t)), A * omega * std::sin(omega * t),
                               A * omega * omega * std::cos(omega * t));
      });
    }
    lost = !result.lift_held ? "lift" : !result.shake_held ? "shake" : "";
    set_gravity(model.work, Eigen::Vector3d::Zero());
    for (int k = 0; k < 3; ++k) m->opt.gravity[k] = 0.0;
  }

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
  if (lost == "lift") {
    return finish(SimulationOutcome::kLift, "the object moved in the gripper during the lift");
  }
  if (lost == "shake") {
    return finish(SimulationOutcome::kShake, "the object moved in the gripper during the shake");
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
