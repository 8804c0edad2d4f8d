#pragma once

// The physics of `trigrasp simulate` (target trigrasp_app_simulate, which links MuJoCo and CGAL;
// neither shows here): the object as a free body with the mass properties of its closed mesh and
// one thin convex prism per triangle as its collision shape, held by fingertip spheres on
// world-fixed springs along the contact normals or by a parallel jaw (its two finger boxes and
// its palm, the fingers closing with a force), and the settle, gravity and wrench tests of a
// grasp, with a lift and a shake for the jaw (docs/design.md, "Grasps in physics").

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/jaw.h"

namespace trigrasp::app {

// Mass, centre of mass and inertia about it of the solid a closed, outward-oriented mesh bounds,
// at a uniform density: the sum over the faces of the signed tetrahedra they span with a point.
struct MassProperties {
  double volume = 0.0;
  double mass = 0.0;
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass, world axes
};
MassProperties PolyhedronMassProperties(const TriangleMesh& mesh, double density);

// Per face the depth of its prism: the nominal depth, and under `wall_fraction` times the
// thickness below the face (the distance along -n to the next part of the surface, found by rays
// from the face's centroid and its three inset vertices, CGAL's AABB tree).
Eigen::VectorXd PrismDepths(const TriangleMesh& mesh, double nominal_depth, double wall_fraction);

// How far the prism's inner triangle is drawn towards the face's centroid: its vertices lie
// below points of the face's interior, whose rays measured the wall. Small, because the prisms
// around a vertex leave grooves between them as wide as their taper, and a fingertip planned at
// a vertex sank between more strongly tapered ones.
inline constexpr double kPrismInset = 0.05;

// The six vertices of face f's prism (rows): the face's three, then the inner triangle's, moved
// by depth along -n from the face's vertices drawn kPrismInset towards its centroid.
Eigen::Matrix<double, 6, 3> PrismVertices(const TriangleMesh& mesh, int f, double depth);

// The settings of a simulation, in metres, kilograms, newtons and seconds.
struct PhysicsOptions {
  double density = 500.0;  // kg/m^3; used when mass <= 0
  double mass = 0.0;       // kg; > 0 overrides the density
  double grip = 0.0;       // N per finger; <= 0: grip_weights times the weight over the fingers
  double grip_weights = 5.0;
  double fingertip_radius = 0.0;  // m; <= 0: min(5 mm, 0.1 x the largest radius)
  double preload = 1e-3;          // m: each spring's rest point below the surface
  double timestep = 1e-3;
  double settle_seconds = 0.3;
  double gravity_seconds = 0.5;
  double ramp_seconds = 0.1;  // a wrench probe's ramp, then its hold
  double hold_seconds = 0.2;
  double move_threshold = 0.05;  // x the largest radius: the centre of mass moved less
  double turn_threshold = 0.1;   // rad: the object turned less
  int directions = 24;           // random wrench directions, besides Q's facet direction
  int bisections = 8;            // halvings of the load's bracket (in log scale)
  double min_load = 1e-3;        // the bracket, as multiples of the total grip
  double max_load = 2.0;
  double min_q_sim = 0.01;           // the wrench test passes when q_sim is at least this
  double penetration_warning = 0.5;  // x the prism depth
  double wall_fraction = 0.45;
  std::uint64_t seed = 1;
  // The jaw's tests after gravity (a grasp with a JawToSimulate), as for a gripper that came
  // from above: gravity along the approach throughout, the gripper lifts by `lift` back along
  // the approach in lift_seconds (half a cosine: at rest at both ends), then moves up and down
  // by shake_amplitude about a point shake_amplitude above the lifted height (starting at the
  // lifted height, at rest), shake_cycles times at shake_frequency.
  double lift = 0.1;              // m
  double lift_seconds = 0.5;      // s
  double shake_amplitude = 0.02;  // m
  double shake_frequency = 3.0;   // Hz
  int shake_cycles = 3;
  // The jaw's fingers close at most this fast (their joints' damping: grip / closing_speed), and
  // the close lasts max_width / 2 / closing_speed more than the settle.
  double closing_speed = 0.1;  // m/s
};

// How a record's grasp is held in the simulation: kAuto takes the jaw for a record of plan-jaw
// (one with a pose and the jaw's settings) and fingertips for the others.
enum class GripperChoice { kAuto, kFingertips, kJaw };
const char* GripperChoiceName(GripperChoice choice);  // "auto", "fingertips", "jaw"
// Throws InputError "unknown gripper 'x' (expected auto, fingertips or jaw)".
GripperChoice ParseGripperChoice(const std::string& name);

// A parallel jaw at its planned pose (plan-jaw's record): the gripper frame (origin midway
// between the contacts, x the closing axis from contact 0 to contact 1, z the approach) in the
// mesh's frame, and the fingers' and palm's dimensions (JawBoxes). Its fingers start open, as
// the planner checked their room, and close along x.
struct JawToSimulate {
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  JawOptions jaw;
};

// One grasp to test: the contacts (world points on the mesh, outward normals), the friction,
// soft contacts' torsional friction gamma (a length; 0 for hard contacts), the torque scale rho
// of Q's wrenches and Q's facet direction (the 6-vector u of the nearest facet; zero when there
// is none).
struct GraspToSimulate {
  std::vector<Contact> contacts;
  double mu = 0.5;
  double torsion = 0.0;
  double torque_scale = 1.0;
  Eigen::Matrix<double, 6, 1> facet_normal = Eigen::Matrix<double, 6, 1>::Zero();
  // Held by a jaw (two contacts) instead of fingertips.
  std::optional<JawToSimulate> jaw;
};

// How a grasp's simulation ended.
enum class SimulationOutcome {
  kHeld,     // every test passed
  kContact,  // a fingertip did not touch the object after the settle
  kSettle,   // the object moved during the settle
  kGravity,  // it fell under gravity along one of the six directions
  kWrench,   // it resisted less than min_q_sim along some wrench direction
  kLift,     // the jaw's: it moved in the gripper while the gripper lifted
  kShake,    // the jaw's: it moved in the gripper while the gripper shook
};
const char* SimulationOutcomeName(SimulationOutcome outcome);  // "held", "contact", ...

struct FingerContactError {
  bool touching = false;
  double distance = 0.0;      // m, planned contact to the simulated one
  double normal_angle = 0.0;  // rad, between the planned and the simulated normal
};

struct SimulationResult {
  SimulationOutcome outcome = SimulationOutcome::kHeld;
  std::string message;  // what failed, in words
  bool held = false;
  std::vector<FingerContactError> fingers;
  std::vector<std::string> gravity_held;                // of "+x", "-x", "+y", "-y", "+z", "-z"
  std::vector<Eigen::Matrix<double, 6, 1>> directions;  // unit (force, torque / rho)
  std::vector<double> loads;  // per direction the largest load held / the total grip
  double q_sim = 0.0;         // the minimum of loads
  double q_sim_facet = 0.0;   // along Q's facet direction (the last direction; NaN without one)
  double penetration = 0.0;   // deepest penetration during the settle and gravity / prism depth
  bool penetration_warning = false;
  int prisms = 0;     // prisms in the model (those of faces a fingertip can reach)
  double mass = 0.0;  // kg
  double grip = 0.0;  // N per finger
  double fingertip_radius = 0.0;
  int physics_warnings = 0;  // MuJoCo's warnings (contact buffers full, instability)
  bool jaw = false;          // held by the jaw (else by fingertips)
  bool lift_held = false;    // the jaw's lift and shake, each false when not reached
  bool shake_held = false;
  double seconds = 0.0;
};

// A geom of a model as MuJoCo places it in the world: its centre, its rotation (the columns
// its axes) and its size (a box's half sides, a sphere's radius first).
struct GeomPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();
};

// A mesh ready for grasp tests: its mass properties and prism depths, computed once. Any threads
// may Simulate at once. Throws InputError for a mesh without a volume (not closed) or invalid
// options.
class PhysicsScene {
 public:
  PhysicsScene(const TriangleMesh& mesh, const PhysicsOptions& options);
  ~PhysicsScene();

  SimulationResult Simulate(const GraspToSimulate& grasp) const;

  const MassProperties& mass_properties() const { return mass_; }
  const Eigen::VectorXd& prism_depths() const { return depths_; }
  double fingertip_radius() const { return radius_; }
  // The faces whose prisms a test includes: those within reach of a fingertip before any test
  // is decided (simulate_physics.cpp says how, and docs/design.md).
  std::vector<int> ReachableFaces(const std::vector<Contact>& contacts) const;
  // The faces whose prisms a jaw's test includes: those within reach of its boxes, each finger's
  // swept from open to its contact (contacts[0] finger 0's, at -x).
  std::vector<int> JawReachableFaces(const JawToSimulate& jaw,
                                     const std::vector<Contact>& contacts) const;
  // The MJCF text of the grasp's model.
  std::string ModelXml(const GraspToSimulate& grasp) const;
  // Where MuJoCo places each named geom of the grasp's model in its initial state (after
  // mj_forward). Throws InputError for a name the model has not.
  std::vector<GeomPose> GeomPoses(const GraspToSimulate& grasp,
                                  const std::vector<std::string>& names) const;

 private:
  const TriangleMesh& mesh_;
  PhysicsOptions options_;
  MassProperties mass_;
  Eigen::VectorXd depths_;
  double radius_ = 0.0;
  double rho_ = 0.0;  // the largest radius
  double nominal_depth_ = 0.0;

  std::string JawModelXml(const GraspToSimulate& grasp) const;
  void AppendPrismAssets(std::ostream& x, const std::vector<int>& faces) const;
  void AppendObject(std::ostream& x, const std::vector<int>& faces) const;
};

// The jaw's bodies in its model (PhysicsScene::ModelXml): "gripper" (a slide along world z, the
// palm's geom "palm"), its children "finger0" (at -x) and "finger1", each with the geom
// "finger0_box" / "finger1_box" and the slide "finger0_slide" / "finger1_slide" (0 open,
// positive closing); the object's body "object".

// "mujoco 2.2.2" of the library linked.
std::string PhysicsVersion();

}  // namespace trigrasp::app
