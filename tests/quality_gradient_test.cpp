// QualityGradientOf and ContactPositionGradient against central differences of the exact Q.
#include "trigrasp/quality/quality_gradient.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "test_meshes.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

using testing_meshes::Cube;
using testing_meshes::UvSphere;

struct Grasp {
  std::vector<Contact> contacts;
};

Grasp RandomGrasp(const TriangleMesh& mesh, Rng& rng, int n) {
  std::uniform_int_distribution<int> face(0, mesh.num_faces() - 1);
  std::uniform_real_distribution<double> unit(0.05, 0.9);
  Grasp g;
  for (int i = 0; i < n; ++i) {
    SurfacePoint p;
    p.face = face(rng);
    p.alpha1 = unit(rng);
    p.alpha2 = unit(rng) * (1.0 - p.alpha1) * 0.95;
    g.contacts.push_back(ContactAt(mesh, p));
  }
  return g;
}

double Q(const std::vector<Contact>& contacts, const GraspModel& model,
         const QualityOptions& options) {
  return EvaluateQuality(ContactWrenches(contacts, model), options).q;
}

// The directional derivative along random tangent moves of every contact, analytic against
// central differences, on random grasps of the cube and a sphere, in and out of force closure.
void ExpectGradientMatchesDifferences(Metric metric, int cone_edges, double mu) {
  int checked = 0, inside = 0, outside = 0;
  for (const TriangleMesh& mesh : {Cube(), UvSphere(12, 6)}) {
    GraspModel model = MeshGraspModel(mesh, mu, cone_edges);
    QualityOptions options;
    options.metric = metric;
    options.group_size = cone_edges;
    Rng rng(11);
    std::normal_distribution<double> normal;
    for (int trial = 0; trial < 60; ++trial) {
      const Grasp g = RandomGrasp(mesh, rng, 4);
      const Wrenches W = ContactWrenches(g.contacts, model);
      const QualityResult r = EvaluateQuality(W, options);
      const QualityGradient grad = QualityGradientOf(W, r, options);
      ASSERT_TRUE(grad.valid) << grad.why;
      const std::vector<Eigen::Vector3d> dp =
          ContactPositionGradient(W, grad.dq_dw, cone_edges, model.torque_scale);
      std::vector<Eigen::Vector3d> t(4);
      double analytic = 0.0;
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d n = g.contacts[i].n_out;
        Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
        t[i] = (v - v.dot(n) * n).normalized();
        analytic += dp[i].dot(t[i]);
      }
      const double h = 1e-6;
      auto moved = [&](double s) {
        std::vector<Contact> c = g.contacts;
        for (int i = 0; i < 4; ++i) c[i].p += s * t[i];
        return Q(c, model, options);
      };
      const double plus = (moved(h) - r.q) / h, minus = (r.q - moved(-h)) / h;
      // Where two facets are equally near the one-sided slopes differ: Q is not differentiable
      // there and any facet's gradient is a valid subgradient; such grasps are skipped.
      if (std::abs(plus - minus) > 1e-4 * (1.0 + std::abs(plus))) continue;
      EXPECT_NEAR(analytic, 0.5 * (plus + minus), 1e-5 * (1.0 + std::abs(analytic)))
          << "trial " << trial << " q " << r.q;
      ++checked;
      (r.q > 0 ? inside : outside) += 1;
    }
  }
  EXPECT_GE(checked, 90);
  EXPECT_GT(inside, 10);
  EXPECT_GT(outside, 10);
}

TEST(QualityGradient, L1MatchesCentralDifferences) {
  ExpectGradientMatchesDifferences(Metric::kL1, 8, 0.5);
}

TEST(QualityGradient, LinfMatchesCentralDifferences) {
  ExpectGradientMatchesDifferences(Metric::kLinf, 4, 1.0);
}

// The weights are a convex combination that reproduces the nearest point Q u: the gradient's
// columns sum to u (L1) or to n u (L-infinity, one combination per contact), and the weighted
// wrenches sum to the nearest point.
TEST(QualityGradient, ColumnsSumToTheFacetNormalPerGroup) {
  const TriangleMesh mesh = Cube();
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Grasp g = RandomGrasp(mesh, rng, 4);
    const Wrenches W = ContactWrenches(g.contacts, model);
    for (const Metric metric : {Metric::kL1, Metric::kLinf}) {
      QualityOptions options;
      options.metric = metric;
      const QualityResult r = EvaluateQuality(W, options);
      const QualityGradient grad = QualityGradientOf(W, r, options);
      ASSERT_TRUE(grad.valid) << grad.why;
      const double groups = metric == Metric::kL1 ? 1.0 : 4.0;
      EXPECT_NEAR((grad.dq_dw.rowwise().sum() - groups * r.facet_normal).norm(), 0.0, 1e-9);
      Wrench point = Wrench::Zero();
      for (int k = 0; k < W.cols(); ++k) {
        point += grad.dq_dw.col(k).dot(r.facet_normal) * W.col(k);
      }
      EXPECT_NEAR((point - r.facet_offset * r.facet_normal).norm(), 0.0, 1e-7);
    }
  }
}

// A result proved below a cutoff has no exact facet.
TEST(QualityGradient, WithoutAFacetItSaysWhy) {
  const TriangleMesh mesh = Cube();
  Rng rng(2);
  const Grasp grasp = RandomGrasp(mesh, rng, 4);
  const Wrenches W = ContactWrenches(grasp.contacts, MeshGraspModel(mesh, 0.5, 8));
  QualityOptions options;
  options.cutoff = 10.0;
  const QualityResult r = EvaluateQuality(W, options);
  ASSERT_TRUE(r.below_cutoff);
  const QualityGradient g = QualityGradientOf(W, r, options);
  EXPECT_FALSE(g.valid);
  EXPECT_EQ(g.why, "the result has no facet (lower-dimensional hull or below the cutoff)");
  EXPECT_THROW(ContactPositionGradient(W, W, 3, 1.0), InputError);
}

}  // namespace
}  // namespace trigrasp
