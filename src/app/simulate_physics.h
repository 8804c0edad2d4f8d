#pragma once

// The physics of `trigrasp simulate` (target trigrasp_app_simulate, which links MuJoCo and CGAL;
// neither shows here): the object as a free body with the mass properties of its closed mesh and
// one thin convex prism per triangle as its collision shape, fingertip spheres on world-fixed
// springs along the contact normals, and the settle, gravity and wrench tests of a grasp
// (docs/design.md, "Grasps in physics").

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/triangle_mesh.h"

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
};

// How a grasp's simulation ended.
enum class SimulationOutcome {
  kHeld,     // every test passed
  kContact,  // a fingertip did not touch the object after the settle
  kSettle,   // the object moved during the settle
  kGravity,  // it fell under gravity along one of the six directions
  kWrench,   // it resisted less than min_q_sim along some wrench direction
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
  double seconds = 0.0;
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
  // The MJCF text of the grasp's model.
  std::string ModelXml(const GraspToSimulate& grasp) const;

 private:
  const TriangleMesh& mesh_;
  PhysicsOptions options_;
  MassProperties mass_;
  Eigen::VectorXd depths_;
  double radius_ = 0.0;
  double rho_ = 0.0;  // the largest radius
  double nominal_depth_ = 0.0;
};

// "mujoco 2.2.2" of the library linked.
std::string PhysicsVersion();

}  // namespace trigrasp::app
