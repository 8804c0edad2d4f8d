#include "trigrasp/grasp/contact_wrenches.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "test_meshes.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/friction_cone.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// The box [0, 2k] x [0, k] x [0, k], faces counter-clockwise seen from outside.
TriangleMesh Box(double k) {
  Eigen::MatrixX3d V(8, 3);
  V << 0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0, 0, 0, 1, 2, 0, 1, 2, 1, 1, 0, 1, 1;
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0,
      4, 7, 0, 7, 3;
  return TriangleMesh(k * V, F);
}

TEST(ContactWrenches, ColumnsAreConeEdgesAndTheirScaledTorques) {
  Rng rng(1);
  GraspModel model;
  model.mu = 0.4;
  model.cone_edges = 5;
  model.torque_origin = Eigen::Vector3d(0.1, -0.2, 0.3);
  model.torque_scale = 2.5;
  std::vector<Contact> contacts(3);
  for (Contact& c : contacts) {
    c.p = Eigen::Vector3d(StandardNormal(rng), StandardNormal(rng), StandardNormal(rng));
    c.n_out =
        Eigen::Vector3d(StandardNormal(rng), StandardNormal(rng), StandardNormal(rng)).normalized();
  }
  const Wrenches W = ContactWrenches(contacts, model);
  ASSERT_EQ(W.cols(), 15);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Matrix3Xd d = FrictionCone(-contacts[i].n_out, model.mu, model.cone_edges);
    Wrenches one;
    ContactWrenchesOf(contacts[i], model, &one);
    EXPECT_EQ(one, W.middleCols(5 * i, 5));
    for (int j = 0; j < 5; ++j) {
      EXPECT_LT((W.col(5 * i + j).head<3>() - d.col(j)).norm(), 1e-15);
      const Eigen::Vector3d torque =
          (contacts[i].p - model.torque_origin).cross(d.col(j)) / model.torque_scale;
      EXPECT_LT((W.col(5 * i + j).tail<3>() - torque).norm(), 1e-14);
      // The force pushes into the object: against the outward normal, normal component 1.
      EXPECT_NEAR(W.col(5 * i + j).head<3>().dot(contacts[i].n_out), -1.0, 1e-14);
    }
  }
}

TEST(ContactWrenches, ExplicitExample) {
  // p = (0, 0, 1) on top of a unit sphere, n_out = e_z, n_in = -e_z. TangentFrame(-e_z): the
  // least aligned axis is e_x, t1 = -e_z x e_x = -e_y, t2 = n_in x t1 = -e_z x -e_y = -e_x.
  Contact c;
  c.p = Eigen::Vector3d(0, 0, 1);
  c.n_out = Eigen::Vector3d::UnitZ();
  GraspModel model;
  model.mu = 0.5;
  model.cone_edges = 4;
  model.torque_scale = 2.0;
  const Wrenches W = ContactWrenches({c}, model);
  Eigen::Matrix<double, 6, 4> expected;
  // d_0 = (0, -0.5, -1), torque p x d / 2 = (0.25, 0, 0) ... and so on around the cone.
  expected << 0, -0.5, 0, 0.5,  //
      -0.5, 0, 0.5, 0,          //
      -1, -1, -1, -1,           //
      0.25, 0, -0.25, 0,        //
      0, -0.25, 0, 0.25,        //
      0, 0, 0, 0;
  EXPECT_LT((W - expected).norm(), 1e-15) << W;
}

TEST(ContactWrenches, RejectsBadModelsAndContacts) {
  GraspModel model;
  std::string why;
  EXPECT_TRUE(model.IsValid(&why));
  model.torque_scale = 0.0;
  EXPECT_FALSE(model.IsValid(&why));
  EXPECT_EQ(why, "torque_scale must be finite and > 0, got 0");
  EXPECT_THAT([&] { ContactWrenches({Contact{}}, model); },
              ThrowsMessage<InputError>(HasSubstr("torque_scale must be finite and > 0, got 0")));
  model = GraspModel{};
  model.cone_edges = 2;
  EXPECT_FALSE(model.IsValid(&why));
  EXPECT_EQ(why, "cone_edges must be in [3, 256], got 2");
  model = GraspModel{};
  model.torque_origin.x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(model.IsValid(&why));
  EXPECT_EQ(why, "torque_origin must be finite, got [inf, 0, 0]");

  std::vector<Contact> contacts(2);
  contacts[1].n_out = Eigen::Vector3d(0, 0.5, 0);
  EXPECT_THAT([&] { ContactWrenches(contacts, GraspModel{}); },
              ThrowsMessage<InputError>(
                  HasSubstr("contact 1: contact normal must have unit length, got [0, 0.5, 0]")));
  contacts[1].n_out = Eigen::Vector3d::UnitX();
  contacts[0].p.y() = std::nan("");
  EXPECT_THAT([&] { ContactWrenches(contacts, GraspModel{}); },
              ThrowsMessage<InputError>(HasSubstr("contact 0: contact point must be finite")));
}

TEST(MeshGraspModel, TakesTheCentreOfMassAndLargestRadius) {
  const TriangleMesh box = Box(1.0);
  const GraspModel model = MeshGraspModel(box, 0.3, 7);
  EXPECT_EQ(model.mu, 0.3);
  EXPECT_EQ(model.cone_edges, 7);
  EXPECT_LT((model.torque_origin - Eigen::Vector3d(1, 0.5, 0.5)).norm(), 1e-12);
  EXPECT_NEAR(model.torque_scale, std::sqrt(1.5), 1e-12);
}

TEST(ContactAt, PositionAndOutwardFaceNormal) {
  const TriangleMesh box = Box(1.0);
  SurfacePoint point;
  point.face = 2;  // top face (4, 5, 6): v1 = (0,0,1), v2 = (2,0,1), v3 = (2,1,1)
  point.alpha1 = 0.25;
  point.alpha2 = 0.5;
  const Contact c = ContactAt(box, point);
  EXPECT_LT((c.p - Eigen::Vector3d(1.5, 0.5, 1.0)).norm(), 1e-15);
  EXPECT_LT((c.n_out - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  point.face = 12;
  EXPECT_THROW(ContactAt(box, point), InputError);
}

TEST(ContactWrenches, QualityDoesNotChangeWhenTheObjectIsScaled) {
  // c and rho from the mesh: contacts at the same surface points of a scaled box give the same
  // wrenches, hence the same Q.
  const std::vector<std::pair<int, Eigen::Vector2d>> points = {
      {0, {0.2, 0.3}}, {3, {0.25, 0.25}}, {8, {0.3, 0.3}}, {11, {0.1, 0.6}}};
  QualityOptions options;
  options.evaluator = Evaluator::kQhull;
  double q1 = 0.0;
  for (double k : {1.0, 1e-3, 37.0}) {
    const TriangleMesh box = Box(k);
    std::vector<Contact> contacts;
    for (const auto& [face, bary] : points) {
      SurfacePoint p;
      p.face = face;
      p.alpha1 = bary[0];
      p.alpha2 = bary[1];
      contacts.push_back(ContactAt(box, p));
    }
    const double q =
        EvaluateQuality(ContactWrenches(contacts, MeshGraspModel(box, 0.6, 8)), options).q;
    if (k == 1.0) q1 = q;
    EXPECT_NEAR(q, q1, 1e-9) << "scale " << k;
  }
  EXPECT_NE(q1, 0.0);
}

TEST(TorqueOrigin, NamesTheFourPointsOfAMesh) {
  // The box [1, 3] x [-2, 0] x [0, 1]: its bounding box is itself, and its centroid its centre.
  const TriangleMesh cube = testing_meshes::Cube();
  Eigen::MatrixX3d V = cube.vertices();
  V = (V.array() + 1.0).matrix() * 0.5;  // [0, 1]^3
  V.col(0) = V.col(0) * 2.0 + Eigen::VectorXd::Constant(V.rows(), 1.0);
  V.col(1) = V.col(1) * 2.0 - Eigen::VectorXd::Constant(V.rows(), 2.0);
  const TriangleMesh box(V, cube.faces());
  EXPECT_TRUE(TorqueOriginOf(box, TorqueOrigin::kMeshOrigin).isZero());
  EXPECT_EQ(TorqueOriginOf(box, TorqueOrigin::kBoundingBoxMin), Eigen::Vector3d(1, -2, 0));
  EXPECT_EQ(TorqueOriginOf(box, TorqueOrigin::kBoundingBoxCentre), Eigen::Vector3d(2, -1, 0.5));
  EXPECT_TRUE(TorqueOriginOf(box, TorqueOrigin::kCentreOfMass)
                  .isApprox(Eigen::Vector3d(2, -1, 0.5), 1e-12));
  for (const TorqueOrigin o : {TorqueOrigin::kCentreOfMass, TorqueOrigin::kMeshOrigin,
                               TorqueOrigin::kBoundingBoxMin, TorqueOrigin::kBoundingBoxCentre}) {
    EXPECT_EQ(ParseTorqueOrigin(TorqueOriginName(o)), o);
  }
  EXPECT_THAT([] { ParseTorqueOrigin("centre"); },
              ThrowsMessage<InputError>(
                  "unknown torque origin 'centre' (expected com, mesh-origin, bbox-min or "
                  "bbox-centre)"));
}

}  // namespace
}  // namespace trigrasp
