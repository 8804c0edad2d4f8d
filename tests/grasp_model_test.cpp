#include "trigrasp/grasp/grasp_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "test_meshes.h"
#include "trigrasp/error.h"

namespace trigrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

// A box [0, 4] x [0, 2] x [0, 1] shifted by (1, 2, 3): its centre of mass is not the origin, its
// vertices are not all equally far from it, so each torque convention gives its own c and rho.
TriangleMesh ShiftedBox() {
  TriangleMesh cube = testing_meshes::Cube();  // [-1, 1]^3
  Eigen::MatrixX3d V = cube.vertices();
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    V.row(i) = Eigen::RowVector3d((V(i, 0) + 1) * 2, V(i, 1) + 1, (V(i, 2) + 1) / 2) +
               Eigen::RowVector3d(1, 2, 3);
  }
  return TriangleMesh(V, cube.faces());
}

TEST(GraspModelOptions, TheDefaultsAreTheMeshModel) {
  const TriangleMesh mesh = ShiftedBox();
  const GraspModel model = MakeGraspModel(mesh, GraspModelOptions());
  const GraspModel expected = MeshGraspModel(mesh, 0.5, 8);
  EXPECT_EQ(model.mu, 0.5);
  EXPECT_EQ(model.cone_edges, 8);
  EXPECT_EQ(model.torque_origin, expected.torque_origin);
  EXPECT_EQ(model.torque_origin, Eigen::Vector3d(3, 3, 3.5));  // the box's centre
  EXPECT_EQ(model.torque_scale, expected.torque_scale);
  EXPECT_DOUBLE_EQ(model.torque_scale, std::sqrt(4 + 1 + 0.25));  // to a corner
  EXPECT_EQ(model.contact, ContactType::kHard);
  EXPECT_EQ(model.torsion, 0.0);
}

TEST(GraspModelOptions, EachTorqueConventionGivesItsCentreAndScale) {
  const TriangleMesh mesh = ShiftedBox();
  GraspModelOptions o;
  o.torque_origin = TorqueOrigin::kBoundingBoxMin;
  o.torque_scale = ParseTorqueScale("unit");
  GraspModel model = MakeGraspModel(mesh, o);
  EXPECT_EQ(model.torque_origin, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(model.torque_scale, 1.0);
  // Every vertex of a box is a corner: the mean radius is the largest.
  o.torque_scale = ParseTorqueScale("mean_radius");
  EXPECT_DOUBLE_EQ(MakeGraspModel(mesh, o).torque_scale, std::sqrt(5.25));
  o.torque_scale = ParseTorqueScale("0.7");
  o.torque_origin = TorqueOrigin::kMeshOrigin;
  model = MakeGraspModel(mesh, o);
  EXPECT_EQ(model.torque_scale, 0.7);
  EXPECT_EQ(model.torque_origin, Eigen::Vector3d::Zero());
}

TEST(GraspModelOptions, ASoftContactsTorsionIsALengthOrAMultipleOfRho) {
  const TriangleMesh mesh = ShiftedBox();
  GraspModelOptions o;
  o.contact = ContactType::kSoft;
  GraspModel model = MakeGraspModel(mesh, o);
  EXPECT_EQ(model.contact, ContactType::kSoft);
  EXPECT_DOUBLE_EQ(model.torsion, 0.05 * std::sqrt(5.25));  // the default: 5% of rho
  o.torsion = ParseTorsion("0.25");
  EXPECT_EQ(MakeGraspModel(mesh, o).torsion, 0.25);
  o.torsion = ParseTorsion("2rho");
  o.torque_scale = ParseTorqueScale("unit");
  EXPECT_EQ(MakeGraspModel(mesh, o).torsion, 2.0);
  // A hard contact has none, whatever torsion says.
  o.contact = ContactType::kHard;
  EXPECT_EQ(MakeGraspModel(mesh, o).torsion, 0.0);
}

TEST(GraspModelOptions, NamesReadBackToTheSameOptions) {
  for (const char* text : {"max_radius", "mean_radius", "unit", "0.7", "200", "2.5", "0.001",
                           "1e-09", "2.5e+20", "0.30000000000000004"}) {
    EXPECT_EQ(TorqueScaleName(ParseTorqueScale(text)), text);
  }
  EXPECT_EQ(ParseTorqueScale("2e2").length, 200.0);
  EXPECT_EQ(TorqueScaleName(ParseTorqueScale("2e2")), "200");
  for (const char* text : {"0.05rho", "0.004", "1e-09rho", "3"}) {
    EXPECT_EQ(TorsionName(ParseTorsion(text)), text);
  }
  EXPECT_EQ(TorsionName(Torsion()), "0.05rho");
  EXPECT_THAT(
      [] { ParseTorqueScale("big"); },
      ThrowsMessage<InputError>("expected max_radius, mean_radius, unit or a number, got 'big'"));
  EXPECT_THAT(
      [] { ParseTorqueScale(""); },
      ThrowsMessage<InputError>("expected max_radius, mean_radius, unit or a number, got ''"));
  for (const char* bad : {"abc", "rho", "1e400", "0.1 rho", "nanrho", ""}) {
    EXPECT_THAT(
        [&] { ParseTorsion(bad); },
        ThrowsMessage<InputError>("expected a length or a multiple of rho like 0.05rho, got '" +
                                  std::string(bad) + "'"))
        << bad;
  }
}

TEST(GraspModelOptions, IsValidNamesTheFieldInTheModelsWords) {
  std::string error;
  EXPECT_TRUE(GraspModelOptions().IsValid(&error));
  GraspModelOptions o;
  o.mu = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "mu must be in [0, 100], got -1");
  o = GraspModelOptions();
  o.cone_edges = 2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "cone_edges must be in [3, 256], got 2");
  o = GraspModelOptions();
  o.torque_scale = ParseTorqueScale("-1");
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "torque_scale must be finite and > 0, got -1");
  o.torque_scale = ParseTorqueScale("inf");
  EXPECT_FALSE(o.IsValid(&error));
  // MakeGraspModel refuses what IsValid refuses.
  EXPECT_THAT([&] { MakeGraspModel(ShiftedBox(), o); },
              ThrowsMessage<InputError>("torque_scale must be finite and > 0, got inf"));
}

// What depends on the object is refused where the model is made, naming the option.
TEST(GraspModelOptions, TheObjectBoundsRhoAndGamma) {
  const TriangleMesh mesh = ShiftedBox();  // largest radius sqrt(5.25) = 2.29...
  GraspModelOptions o;
  o.torque_scale = ParseTorqueScale("1e-7");
  try {
    MakeGraspModel(mesh, o);
    ADD_FAILURE() << "a torque scale of 1e-7 on an object of radius 2.3 was accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "torque_scale");
    EXPECT_THAT(e.what(), StartsWith("rho = 9.9999999999999995e-08 must be within 1e-6 to 1e6 "
                                     "times the object's largest radius 2.2912878474779199"));
  }
  o.torque_scale = ParseTorqueScale("1e-6");  // 2.3e-6 is the least: still refused
  EXPECT_THROW(MakeGraspModel(mesh, o), OptionError);
  o.torque_scale = ParseTorqueScale("3e-6");
  EXPECT_NO_THROW(MakeGraspModel(mesh, o));
  o = GraspModelOptions();
  o.contact = ContactType::kSoft;
  for (const char* torsion : {"-1", "0", "2e6rho"}) {
    o.torsion = ParseTorsion(torsion);
    try {
      MakeGraspModel(mesh, o);
      ADD_FAILURE() << "torsion " << torsion << " was accepted";
    } catch (const OptionError& e) {
      EXPECT_EQ(e.option(), "torsion");
      EXPECT_THAT(e.what(), HasSubstr("torsion must be > 0 and at most 1000000 times the torque "
                                      "scale 2.2912878474779199"));
    }
  }
  o.torsion = ParseTorsion("1e6rho");
  EXPECT_NO_THROW(MakeGraspModel(mesh, o));
}

TEST(GraspModelOptions, OnPointsTheCentroidAndTheirRadii) {
  Eigen::MatrixX3d P(4, 3);
  P << 0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 4;  // centroid (0.5, 0.5, 1)
  GraspModelOptions o;
  o.torque_origin = TorqueOrigin::kMeshOrigin;  // a cloud has no other origin than its centroid
  GraspModel model = MakeGraspModel(P, o);
  EXPECT_EQ(model.torque_origin, Eigen::Vector3d(0.5, 0.5, 1));
  EXPECT_DOUBLE_EQ(model.torque_scale, std::sqrt(0.25 + 0.25 + 9));
  o.torque_scale = ParseTorqueScale("mean_radius");
  const double mean = (std::sqrt(0.25 + 0.25 + 1) + std::sqrt(2.25 + 0.25 + 1) +
                       std::sqrt(0.25 + 2.25 + 1) + std::sqrt(0.25 + 0.25 + 9)) /
                      4;
  EXPECT_DOUBLE_EQ(MakeGraspModel(P, o).torque_scale, mean);
  model = MakeGraspModel(Eigen::MatrixX3d(0, 3), GraspModelOptions());
  EXPECT_EQ(model.torque_origin, Eigen::Vector3d::Zero());
  EXPECT_EQ(model.torque_scale, 1.0);
}

}  // namespace
}  // namespace trigrasp
