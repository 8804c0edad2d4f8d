// `trigrasp simulate`'s physics: the mass properties against analytic values and an independent
// integration, the prisms inside the mesh, and grasps of the cube that must and must not hold.
#include "app/simulate_physics.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "app/simulate.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp::app {
namespace {

const std::string kMeshes = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/";

// A box of sides a, b, c, rotated by R and moved by t: 8 vertices, 12 outward triangles.
TriangleMesh Box(const Eigen::Vector3d& sides, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::MatrixX3d V(8, 3);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1 ? 0.5 : -0.5) * sides.x(), (i & 2 ? 0.5 : -0.5) * sides.y(),
                                 (i & 4 ? 0.5 : -0.5) * sides.z());
    V.row(i) = (R * corner + t).transpose();
  }
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1,
      3, 5, 3, 7, 5;
  return TriangleMesh(V, F);
}

// The volume integrals of 1, x and x x^T by the divergence theorem, each a surface integral of a
// polynomial (x, x^2 / 2, x_i^2 x_j / 2 ...) over the triangles with a quadrature exact for cubics:
// an integration that shares nothing with the tetrahedra.
MassProperties DivergenceTheorem(const TriangleMesh& mesh, double density) {
  // Strang and Fix's rule of degree 3: the centroid (-27/48) and three points (25/48).
  const double kW[4] = {-27.0 / 48.0, 25.0 / 48.0, 25.0 / 48.0, 25.0 / 48.0};
  const double kB[4][3] = {
      {1.0 / 3, 1.0 / 3, 1.0 / 3}, {0.6, 0.2, 0.2}, {0.2, 0.6, 0.2}, {0.2, 0.2, 0.6}};
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.vertices().row(mesh.faces()(f, 0)).transpose();
    const Eigen::Vector3d b = mesh.vertices().row(mesh.faces()(f, 1)).transpose();
    const Eigen::Vector3d c = mesh.vertices().row(mesh.faces()(f, 2)).transpose();
    const Eigen::Vector3d area_normal = 0.5 * (b - a).cross(c - a);  // n dA over the triangle
    for (int q = 0; q < 4; ++q) {
      const Eigen::Vector3d x = kB[q][0] * a + kB[q][1] * b + kB[q][2] * c;
      volume += kW[q] * x.x() * area_normal.x();  // div (x, 0, 0) = 1
      for (int i = 0; i < 3; ++i) {
        first(i) += kW[q] * 0.5 * x(i) * x(i) * area_normal(i);  // div (x_i^2 / 2 e_i) = x_i
        for (int j = 0; j < 3; ++j) {
          // x_i^2 = div (x_i^3 / 3 e_i); for i != j, x_i x_j = div (x_i x_j x_k e_k), k the third.
          if (i == j) {
            second(i, i) += kW[q] * x(i) * x(i) * x(i) / 3.0 * area_normal(i);
          } else {
            const int k = 3 - i - j;
            second(i, j) += kW[q] * x(i) * x(j) * x(k) * area_normal(k);
          }
        }
      }
    }
  }
  MassProperties p;
  p.volume = volume;
  p.mass = density * volume;
  p.center_of_mass = first / volume;
  const Eigen::Matrix3d central =
      density * (second - volume * p.center_of_mass * p.center_of_mass.transpose());
  p.inertia = central.trace() * Eigen::Matrix3d::Identity() - central;
  return p;
}

TEST(SimulateMass, TheCubeMeshHasTheAnalyticCubesMassAndInertia) {
  const TriangleMesh cube = LoadMesh(kMeshes + "cube.off");
  const double side = 0.05, density = 500.0;
  const MassProperties p = PolyhedronMassProperties(cube, density);
  const double mass = density * side * side * side;
  EXPECT_NEAR(p.mass, mass, 1e-9 * mass);
  EXPECT_NEAR(p.center_of_mass.norm(), 0.0, 1e-9 * side);
  const Eigen::Matrix3d expected = mass * side * side / 6.0 * Eigen::Matrix3d::Identity();
  EXPECT_LE((p.inertia - expected).norm(), 1e-9 * expected.norm()) << p.inertia;
}

TEST(SimulateMass, ARotatedMovedBoxHasTheFullAnalyticInertia) {
  const Eigen::Vector3d sides(0.02, 0.03, 0.05), t(0.3, -0.2, 0.1);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const double density = 800.0;
  const MassProperties p = PolyhedronMassProperties(Box(sides, R, t), density);
  const double mass = density * sides.prod();
  const Eigen::Vector3d s2 = sides.cwiseProduct(sides);
  const Eigen::Matrix3d body =
      (mass / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()))
          .asDiagonal();
  const Eigen::Matrix3d expected = R * body * R.transpose();
  EXPECT_NEAR(p.mass, mass, 1e-9 * mass);
  EXPECT_LE((p.center_of_mass - t).norm(), 1e-9 * t.norm());
  EXPECT_LE((p.inertia - expected).norm(), 1e-9 * expected.norm()) << p.inertia << "\n" << expected;
  // Not diagonal in the world's axes: the products of inertia count.
  EXPECT_GT(std::abs(expected(0, 1)), 1e-3 * expected.norm());
}

TEST(SimulateMass, TheSphereMeshAgreesWithTheDivergenceTheorem) {
  for (const char* name : {"sphere.off", "c_shape.off", "joystick.off"}) {
    const TriangleMesh mesh = LoadMesh(kMeshes + name);
    const MassProperties p = PolyhedronMassProperties(mesh, 500.0);
    const MassProperties q = DivergenceTheorem(mesh, 500.0);
    EXPECT_NEAR(p.mass, q.mass, 1e-9 * q.mass) << name;
    EXPECT_NEAR(p.volume, *mesh.volume(), 1e-9 * q.volume) << name;
    EXPECT_LE((p.center_of_mass - q.center_of_mass).norm(), 1e-9 * mesh.max_radius()) << name;
    EXPECT_LE((p.inertia - q.inertia).norm(), 1e-9 * q.inertia.norm()) << name;
  }
  // And the polyhedron is close to the sphere it approximates (radius from its volume).
  const TriangleMesh sphere = LoadMesh(kMeshes + "sphere.off");
  const MassProperties p = PolyhedronMassProperties(sphere, 1.0);
  const double r = std::cbrt(3.0 * p.volume / (4.0 * M_PI));
  EXPECT_NEAR(p.inertia(0, 0), 0.4 * p.mass * r * r, 0.02 * p.inertia(0, 0));
}

// The generalised winding number of a closed mesh at x: 1 inside, 0 outside, 1/2 on the surface
// (the solid angles of the triangles, van Oosterom and Strackee).
double WindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& x) {
  double sum = 0.0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.vertices().row(mesh.faces()(f, 0)).transpose() - x;
    const Eigen::Vector3d b = mesh.vertices().row(mesh.faces()(f, 1)).transpose() - x;
    const Eigen::Vector3d c = mesh.vertices().row(mesh.faces()(f, 2)).transpose() - x;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * M_PI);
}

TEST(SimulatePrisms, EveryPrismVertexIsOnOrInsideTheSurface) {
  std::vector<std::pair<std::string, TriangleMesh>> meshes;
  for (const char* name : {"cube.off", "sphere.off", "c_shape.off", "joystick.off"}) {
    meshes.emplace_back(name, LoadMesh(kMeshes + name));
  }
  // A plate with 1 mm walls, thinner than the nominal 2.5 mm depth: its prisms must be shallower.
  meshes.emplace_back("plate", Box(Eigen::Vector3d(0.1, 0.08, 0.001), Eigen::Matrix3d::Identity(),
                                   Eigen::Vector3d::Zero()));
  for (const auto& [name, mesh] : meshes) {
    const double nominal = std::clamp(0.05 * mesh.max_radius(), 1e-3, 5e-3);
    const Eigen::VectorXd depth = PrismDepths(mesh, nominal, 0.45);
    int inner = 0;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      ASSERT_GT(depth(f), 0.0) << name << " face " << f;
      ASSERT_LE(depth(f), nominal) << name;
      const Eigen::Matrix<double, 6, 3> v = PrismVertices(mesh, f, depth(f));
      for (int k = 0; k < 6; ++k) {
        if (k < 3) {  // the face's own vertices, on the surface
          EXPECT_EQ(v.row(k), mesh.vertices().row(mesh.faces()(f, k))) << name;
        } else {
          EXPECT_GT(WindingNumber(mesh, v.row(k).transpose()), 0.99)
              << name << " face " << f << " inner vertex " << k;
          ++inner;
        }
      }
    }
    EXPECT_EQ(inner, 3 * mesh.num_faces());
    if (name == "plate") {  // the two large faces, 1 mm apart (the edges' faces have room)
      for (int f = 0; f < mesh.num_faces(); ++f) {
        if (std::abs(mesh.face_normals()(f, 2)) > 0.5) {
          EXPECT_NEAR(depth(f), 0.45 * 0.001, 1e-9);
        }
      }
    }
  }
}

// ---- Grasps of the 5 cm cube (faces at +-0.025 m).

PhysicsOptions Fast() {
  PhysicsOptions o;
  o.directions = 8;
  o.bisections = 5;
  return o;
}

GraspToSimulate CubeGrasp(const std::vector<Contact>& contacts, bool soft,
                          const TriangleMesh& cube) {
  GraspModelOptions options;
  options.contact = soft ? ContactType::kSoft : ContactType::kHard;
  const GraspModel model = MakeGraspModel(cube, options);
  GraspToSimulate g;
  g.contacts = contacts;
  g.mu = model.mu;
  g.torsion = soft ? model.torsion : 0.0;
  g.torque_scale = model.torque_scale;
  return g;
}

const std::vector<Contact> kOpposite = {{Eigen::Vector3d(0.025, 0, 0), Eigen::Vector3d::UnitX()},
                                        {Eigen::Vector3d(-0.025, 0, 0), -Eigen::Vector3d::UnitX()}};

TEST(SimulateCube, TwoHardOpposedContactsFailTheWrenchTestThoughGravityHolds) {
  const TriangleMesh cube = LoadMesh(kMeshes + "cube.off");
  const PhysicsScene scene(cube, Fast());
  GraspToSimulate g = CubeGrasp(kOpposite, false, cube);
  // The torque about the fingers' axis, which no point contact resists: the last direction.
  g.facet_normal << 0, 0, 0, 1, 0, 0;
  const SimulationResult r = scene.Simulate(g);
  EXPECT_EQ(r.gravity_held.size(), 6u) << r.message;  // gravity alone is no test
  EXPECT_FALSE(r.held);
  EXPECT_EQ(r.outcome, SimulationOutcome::kWrench) << r.message;
  EXPECT_LT(r.q_sim, 0.01);
  EXPECT_LT(r.q_sim_facet, 0.01);
  for (const FingerContactError& f : r.fingers) {
    EXPECT_TRUE(f.touching);
    EXPECT_LT(f.distance, 1e-4);
    EXPECT_LT(f.normal_angle, 0.02);
  }
}

TEST(SimulateCube, TwoSoftOpposedContactsPassIt) {
  const TriangleMesh cube = LoadMesh(kMeshes + "cube.off");
  const PhysicsScene scene(cube, Fast());
  GraspToSimulate g = CubeGrasp(kOpposite, true, cube);
  g.facet_normal << 0, 0, 0, 1, 0, 0;
  const SimulationResult r = scene.Simulate(g);
  EXPECT_TRUE(r.held) << r.message;
  EXPECT_EQ(r.gravity_held.size(), 6u);
  EXPECT_GE(r.q_sim, 0.01);
  // Two contacts of torsion gamma = 0.05 rho resist a torque of 2 gamma N about their axis, N the
  // grip per finger: 0.05 of the total grip times rho. The bisection lands within its bracket.
  EXPECT_NEAR(r.q_sim_facet, 0.05, 0.02);
}

TEST(SimulateCube, AFourFingerForceClosureGraspHoldsUnderAllSixGravityDirections) {
  const TriangleMesh cube = LoadMesh(kMeshes + "cube.off");
  const std::vector<Contact> contacts = {
      {Eigen::Vector3d(0.025, 0.01, 0.008), Eigen::Vector3d::UnitX()},
      {Eigen::Vector3d(-0.025, -0.01, 0.008), -Eigen::Vector3d::UnitX()},
      {Eigen::Vector3d(0.01, 0.025, -0.008), Eigen::Vector3d::UnitY()},
      {Eigen::Vector3d(-0.01, -0.025, -0.008), -Eigen::Vector3d::UnitY()}};
  GraspToSimulate g = CubeGrasp(contacts, false, cube);
  const QualityResult q = GraspQuality(contacts, MakeGraspModel(cube, GraspModelOptions()),
                                       Metric::kL1, Evaluator::kQhull);
  ASSERT_TRUE(q.force_closure);
  g.facet_normal = q.facet_normal;
  const PhysicsScene scene(cube, Fast());
  const SimulationResult r = scene.Simulate(g);
  EXPECT_TRUE(r.held) << r.message;
  EXPECT_EQ(r.gravity_held, (std::vector<std::string>{"+x", "-x", "+y", "-y", "+z", "-z"}));
  EXPECT_GE(r.q_sim, 0.01);
  // Along Q's own facet the simulated resistance is Q's order (the model's prediction).
  EXPECT_GT(r.q_sim_facet, 0.5 * q.q);
  EXPECT_LT(r.q_sim_facet, 2.0 * q.q);
  EXPECT_FALSE(r.penetration_warning);
}

TEST(SimulateCube, FourContactsOnOneFaceNeverHold) {
  const TriangleMesh cube = LoadMesh(kMeshes + "cube.off");
  const PhysicsScene scene(cube, Fast());
  for (bool soft : {false, true}) {
    std::vector<Contact> contacts;
    for (double x : {-0.01, 0.01}) {
      for (double y : {-0.01, 0.012}) {
        contacts.push_back({Eigen::Vector3d(x, y, 0.025), Eigen::Vector3d::UnitZ()});
      }
    }
    const SimulationResult r = scene.Simulate(CubeGrasp(contacts, soft, cube));
    EXPECT_FALSE(r.held);
    EXPECT_NE(r.outcome, SimulationOutcome::kHeld) << r.message;
  }
}

TEST(SimulateCube, TheSameSeedGivesTheSameResultAndAnotherSeedOtherDirections) {
  const TriangleMesh cube = LoadMesh(kMeshes + "cube.off");
  PhysicsOptions o = Fast();
  o.directions = 3;
  o.seed = 7;
  const PhysicsScene a(cube, o), b(cube, o);
  o.seed = 8;
  const PhysicsScene c(cube, o);
  const GraspToSimulate g = CubeGrasp(kOpposite, true, cube);
  const SimulationResult ra = a.Simulate(g), rb = b.Simulate(g), rc = c.Simulate(g);
  ASSERT_EQ(ra.directions.size(), 3u);
  EXPECT_EQ(ra.loads, rb.loads);
  EXPECT_EQ(ra.penetration, rb.penetration);
  for (size_t k = 0; k < ra.directions.size(); ++k) {
    EXPECT_EQ(ra.directions[k], rb.directions[k]);
    EXPECT_NE(ra.directions[k], rc.directions[k]);
  }
}

// The command's run: the records of a JSON Lines file, the same on one thread and on two.
TEST(SimulateRun, RecordsDoNotDependOnTheThreads) {
  const std::string dir = ::testing::TempDir() + "/simulate_run_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string results = dir + "/grasps.jsonl";
  {
    std::ofstream out(results);
    for (double z : {0.0, 0.005, -0.007}) {
      nlohmann::json r = {{"planner", "plan"},
                          {"seed", 1},
                          {"settings", {{"contact", "soft"}, {"torsion", "0.05rho"}}}};
      r["contacts"] = {{{"p", {0.025, 0.0, z}}, {"n", {1, 0, 0}}},
                       {{"p", {-0.025, 0.0, z}}, {"n", {-1, 0, 0}}}};
      out << r.dump() << "\n";
    }
  }
  SimulateSetup setup;
  setup.physics = Fast();
  setup.physics.directions = 2;
  setup.threads = 1;
  const SimulateOutput one = RunSimulate(kMeshes + "cube.off", results, setup);
  setup.threads = 2;
  const SimulateOutput two = RunSimulate(kMeshes + "cube.off", results, setup);
  ASSERT_EQ(one.records.size(), 3u);
  EXPECT_FALSE(one.single);
  for (size_t i = 0; i < 3; ++i) {
    nlohmann::json a = one.records[i], b = two.records[i];
    a.erase("seconds");
    b.erase("seconds");
    EXPECT_EQ(a, b);
    EXPECT_EQ(a["grasp"], i);
    EXPECT_EQ(a["contact"], "soft");
    EXPECT_EQ(a["directions"].size(), 3u);  // two random ones and Q's facet direction
  }
  std::filesystem::remove_all(dir);
}

TEST(SimulateRun, AnOpenMeshOrABadRecordIsAnInputError) {
  const std::string dir = ::testing::TempDir() + "/simulate_bad_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string bad = dir + "/bad.json";
  std::ofstream(bad) << R"({"contacts": [{"p": [0.025, 0, 0], "n": [2, 0, 0]}]})";
  SimulateSetup setup;
  try {
    RunSimulate(kMeshes + "cube.off", bad, setup);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), bad + ": contact 0 \"n\" is not a unit vector");
  }
  setup.physics.timestep = 0.0;
  try {
    RunSimulate(kMeshes + "cube.off", bad, setup);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "timestep must be > 0, got 0");
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace trigrasp::app
