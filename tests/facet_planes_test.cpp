// The planes the polish follows (facet_planes.h): the foot of a point set's affine hull by its
// optimality conditions, and the bound the planes give on Q against qhull's exact Q.
#include "trigrasp/planner/internal/facet_planes.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "test_meshes.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/quality/quality_gradient.h"
#include "trigrasp/random.h"

namespace trigrasp::internal {
namespace {

using testing_meshes::Cube;
using testing_meshes::UvSphere;

// The foot x = sum_j w_j P_j with sum_j w_j = 1 is the nearest point of the affine hull exactly
// when x is orthogonal to every P_j - P_0: checked on random point sets of 1 to 7 points, each the
// sum of one or two random columns.
TEST(NearestOnAffineHull, IsAnAffineCombinationOrthogonalToTheFlat) {
  Rng rng(5);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> column(0, 15);
  for (int trial = 0; trial < 200; ++trial) {
    Wrenches W(6, 16);
    for (int c = 0; c < 16; ++c) {
      for (int r = 0; r < 6; ++r) W(r, c) = normal(rng);
    }
    const int k = 1 + trial % 7;
    HullPoints points(k);
    Eigen::Matrix<double, 6, Eigen::Dynamic> P(6, k);
    for (int j = 0; j < k; ++j) {
      points[j].push_back(column(rng));
      if (trial % 2 == 1) points[j].push_back(column(rng));
      P.col(j).setZero();
      for (const int c : points[j]) P.col(j) += W.col(c);
    }
    const AffineFoot foot = NearestOnAffineHull(W, points);
    ASSERT_EQ(foot.weights.size(), k);
    EXPECT_NEAR(foot.weights.sum(), 1.0, 1e-12);
    EXPECT_LE((P * foot.weights - foot.point).norm(), 1e-10);
    for (int j = 1; j < k; ++j) {
      EXPECT_NEAR((P.col(j) - P.col(0)).dot(foot.point), 0.0, 1e-9) << "trial " << trial;
    }
    if (k == 1) {
      EXPECT_EQ(foot.point, P.col(0));
    }
  }
}

// Points on a hyperplane u . w = b, six or more spanning it (a facet with more points than six, as
// the polish meets at grasps where the hull's points are not in general position): the foot is
// the hyperplane's own nearest point b u, for any count, in fixed-size storage (up to 33 points)
// and beyond it.
TEST(NearestOnAffineHull, OfPointsOnAHyperplaneIsItsFoot) {
  Rng rng(11);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> column(0, 47);
  for (const int k : {6, 7, 11, 17, 33, 34, 40}) {
    for (int trial = 0; trial < 10; ++trial) {
      Wrench u;
      for (int r = 0; r < 6; ++r) u(r) = normal(rng);
      u.normalize();
      const double b = 0.5 + std::abs(normal(rng));
      Wrenches W(6, 48);
      for (int c = 0; c < 48; ++c) {
        Wrench w;
        for (int r = 0; r < 6; ++r) w(r) = normal(rng);
        W.col(c) = w - (u.dot(w) - b) * u;  // onto the hyperplane
      }
      HullPoints points(k);
      Eigen::Matrix<double, 6, Eigen::Dynamic> P(6, k);
      for (int j = 0; j < k; ++j) {
        points[j] = {j < 6 ? j : column(rng)};  // the first six distinct: they span it
        P.col(j) = W.col(points[j][0]);
      }
      const AffineFoot foot = NearestOnAffineHull(W, points);
      ASSERT_EQ(foot.weights.size(), k);
      EXPECT_NEAR(foot.weights.sum(), 1.0, 1e-12);
      EXPECT_LE((P * foot.weights - foot.point).norm(), 1e-10);
      EXPECT_LE((foot.point - b * u).norm(), 1e-10) << k << " points, trial " << trial;
    }
  }
}

// On random 4-contact grasps of a cube and a sphere, under both metrics: the bound from any planes
// (the supporting points of random directions, the nearest facets of nearby grasps, as the polish
// follows them) is never below qhull's Q, and the plane through the nearest facet's own points
// gives Q itself.
void ExpectPlanesBoundQ(Metric metric, int cone_edges, int trials) {
  int inside = 0, bounded = 0;
  for (const TriangleMesh& mesh : {Cube(), UvSphere(12, 6)}) {
    const GraspModel model = MeshGraspModel(mesh, 1.0, cone_edges);
    QualityOptions fast;
    fast.metric = metric;
    fast.group_size = cone_edges;
    QualityOptions reference = fast;
    reference.evaluator = Evaluator::kQhull;
    Rng rng(17);
    std::uniform_int_distribution<int> face(0, mesh.num_faces() - 1);
    std::uniform_real_distribution<double> unit(0.05, 0.9);
    std::normal_distribution<double> normal;
    auto contacts_of = [&](const std::vector<SurfacePoint>& points) {
      std::vector<Contact> contacts;
      for (const SurfacePoint& p : points) contacts.push_back(ContactAt(mesh, p));
      return ContactWrenches(contacts, model);
    };
    for (int trial = 0; trial < trials; ++trial) {
      std::vector<SurfacePoint> grasp(4), nearby(4);
      for (int i = 0; i < 4; ++i) {
        grasp[i].face = face(rng);
        grasp[i].alpha1 = unit(rng);
        grasp[i].alpha2 = unit(rng) * (1.0 - grasp[i].alpha1) * 0.95;
        nearby[i] = grasp[i];
        nearby[i].alpha1 *= 0.97;
        nearby[i].alpha2 *= 1.02;
      }
      const Wrenches W = contacts_of(grasp);
      const Wrenches V = contacts_of(nearby);
      const double q = EvaluateQuality(W, reference).q;
      const double scale = W.colwise().norm().maxCoeff();
      std::vector<HullPoints> planes;
      for (int d = 0; d < 8; ++d) {
        Wrench u;
        for (int r = 0; r < 6; ++r) u(r) = normal(rng);
        planes.push_back(SupportingPoints(W, u.normalized(), fast));
      }
      const QualityResult near_result = EvaluateQuality(V, fast);
      const QualityGradient near_facet = QualityGradientOf(V, near_result, fast);
      if (near_facet.valid) planes.push_back(near_facet.facet_points);
      const double bound = PlanesBound(W, planes, metric, cone_edges);
      ASSERT_TRUE(std::isfinite(bound));
      EXPECT_GE(bound, q - 1e-9 * scale) << "trial " << trial;
      ++bounded;
      const QualityResult result = EvaluateQuality(W, fast);
      const QualityGradient own = QualityGradientOf(W, result, fast);
      if (q > 1e-6 * scale && own.valid) {
        EXPECT_NEAR(PlanesBound(W, {own.facet_points}, metric, cone_edges), q, 1e-9 * scale)
            << "trial " << trial;
        ++inside;
      }
    }
  }
  EXPECT_EQ(bounded, 2 * trials);
  EXPECT_GE(inside, 20);  // enough grasps in force closure for the equality to mean something
}

TEST(PlanesBound, BoundsQAndMeetsItAtTheNearestFacetL1) { ExpectPlanesBoundQ(Metric::kL1, 8, 40); }

TEST(PlanesBound, BoundsQAndMeetsItAtTheNearestFacetLinf) {
  ExpectPlanesBoundQ(Metric::kLinf, 3, 80);
}

// No plane, or only planes through the origin: nothing is known.
TEST(PlanesBound, IsInfiniteWithoutAPlaneOffTheOrigin) {
  Wrenches W = Wrenches::Zero(6, 8);
  W(0, 0) = 1.0;
  W(0, 1) = -1.0;
  EXPECT_TRUE(std::isinf(PlanesBound(W, {}, Metric::kL1, 8)));
  // The segment from column 0 to column 1 passes through the origin.
  EXPECT_TRUE(std::isinf(PlanesBound(W, {{{0}, {1}}}, Metric::kL1, 8)));
  EXPECT_DOUBLE_EQ(PlanesBound(W, {{{0}}}, Metric::kL1, 8), 1.0);
}

}  // namespace
}  // namespace trigrasp::internal
