// Numeric range: Q, the mesh's derived quantities and a plan over the whole finite range of
// double, and the size bounds that keep an evaluation in bounded memory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "test_meshes.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/quality/fast_quality.h"
#include "trigrasp/quality/qhull_quality.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/quality/quality_gradient.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A random grasp of `contacts` contacts on the unit sphere (force closure likely for 4 or more)
// or, with offset, a set of random wrenches shifted away from the origin (outside the hull).
Wrenches RandomSet(Rng& rng, int kind) {
  if (kind == 2) {
    Wrenches W(6, 20);
    for (int i = 0; i < W.cols(); ++i)
      for (int k = 0; k < 6; ++k) W(k, i) = StandardNormal(rng) + (k == 0 ? 3.0 : 0.0);
    return W;
  }
  std::vector<Contact> contacts(kind == 0 ? 4 : 3);
  for (Contact& c : contacts) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p(k) = StandardNormal(rng);
    c.p = p.normalized();
    c.n_out = c.p;
  }
  GraspModel model;
  model.mu = 0.3 + 0.5 * Uniform01(rng);
  return ContactWrenches(contacts, model);
}

// Q(s W) = s Q(W) from 1e-150 to 1e150: exactly for powers of two, to rounding for powers of
// ten, for interior (force closure), boundary-near and exterior sets, for both evaluators and
// both metrics. Before the input was scaled, 1e154 and beyond squared out of range and gave
// 0 ("lower-dimensional").
TEST(NumericRange, QualityIsScaleEquivariantOverTheFiniteRange) {
  Rng rng(20261217);
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Wrenches W = RandomSet(rng, trial % 3);
    for (const Metric metric : {Metric::kL1, Metric::kLinf}) {
      for (const Evaluator evaluator : {Evaluator::kFast, Evaluator::kQhull}) {
        if (evaluator == Evaluator::kQhull && (metric == Metric::kLinf || trial % 4 != 0)) continue;
        QualityOptions options;
        options.metric = metric;
        options.evaluator = evaluator;
        options.group_size = trial % 3 == 2 ? 20 : 8;
        const QualityResult base = EvaluateQuality(W, options);
        ASSERT_TRUE(std::isfinite(base.q));
        ASSERT_NE(base.q, 0.0);
        for (int e = -498; e <= 498; e += 83) {  // 2^-498 ~ 1e-150
          const QualityResult r = EvaluateQuality(W * std::ldexp(1.0, e), options);
          EXPECT_EQ(r.q, std::ldexp(base.q, e)) << "trial " << trial << " 2^" << e;
          EXPECT_EQ(r.force_closure, base.force_closure);
        }
        for (int e = -150; e <= 150; e += 25) {
          const double s = std::pow(10.0, e);
          const QualityResult r = EvaluateQuality(W * s, options);
          EXPECT_NEAR(r.q / s, base.q, 1e-12 * std::abs(base.q)) << "trial " << trial << " 1e" << e;
          EXPECT_EQ(r.force_closure, base.force_closure);
          if (base.has_facet) {
            ASSERT_TRUE(r.has_facet);
            EXPECT_NEAR(r.facet_offset / s, base.facet_offset, 1e-12 * std::abs(base.facet_offset));
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 200);
  // The ends of the range: the largest finite entries and subnormal ones.
  const Wrenches W = RandomSet(rng, 0);
  const QualityResult base = FastQuality(W);
  const double top = 1.7e308 / W.cwiseAbs().maxCoeff();
  EXPECT_NEAR(FastQuality(W * top).q / top, base.q, 1e-12 * std::abs(base.q));
  EXPECT_EQ(FastQuality(W * std::ldexp(1.0, -1040)).q, std::ldexp(base.q, -1040));
  EXPECT_EQ(QhullQuality(W * std::ldexp(1.0, 1000)).q, std::ldexp(QhullQuality(W).q, 1000));
}

// dQ/dW is homogeneous of degree 0: the same gradient at any scale.
TEST(NumericRange, QualityGradientIsScaleFree) {
  Rng rng(7);
  const Wrenches W = RandomSet(rng, 0);
  const QualityResult base = EvaluateQuality(W);
  ASSERT_TRUE(base.has_facet);
  const QualityGradient g = QualityGradientOf(W, base);
  ASSERT_TRUE(g.valid) << g.why;
  for (const int e : {-500, -100, 100, 500}) {
    const Wrenches S = W * std::ldexp(1.0, e);
    const QualityGradient gs = QualityGradientOf(S, EvaluateQuality(S));
    ASSERT_TRUE(gs.valid) << "2^" << e << ": " << gs.why;
    EXPECT_EQ(gs.dq_dw, g.dq_dw) << "2^" << e;
  }
}

// Sizes that would take gigabytes are refused with the bound in the message.
TEST(NumericRange, EvaluationSizesAreBounded) {
  Wrenches W = Wrenches::Random(6, kMaxWrenches + 1);
  EXPECT_THAT([&] { EvaluateQuality(W); },
              ThrowsMessage<InputError>(
                  "at most 4096 wrenches (e.g. 512 contacts of 8 cone edges), got 4097"));
  W = Wrenches::Random(6, 513);
  QualityOptions qhull;
  qhull.evaluator = Evaluator::kQhull;
  EXPECT_THAT([&] { EvaluateQuality(W, qhull); },
              ThrowsMessage<InputError>(
                  "the qhull reference takes at most max_hull_points = 512 wrenches, got 513"));
  EXPECT_THAT([&] { QhullQuality(W); }, ThrowsMessage<InputError>(HasSubstr("got 513")));
  GraspModel model;
  model.cone_edges = 1000000;
  EXPECT_THAT([&] { ContactWrenches({Contact{}}, model); },
              ThrowsMessage<InputError>("cone_edges must be in [3, 256], got 1000000"));
  model.cone_edges = 8;
  model.mu = 1e300;
  EXPECT_THAT([&] { ContactWrenches({Contact{}}, model); },
              ThrowsMessage<InputError>("mu must be in [0, 100], got 1.0000000000000001e+300"));
}

// The mesh scaled by s: every derived length scales by s, areas by s^2, volumes by s^3, exactly
// for a power of two, while they stay in range; beyond it they are infinite or zero (not NaN),
// and a plan on the scaled mesh is the plan on the original, scaled.
TEST(NumericRange, MeshAndPlanAreScaleFree) {
  const TriangleMesh base = testing_meshes::Cube();
  const MeshSurface base_surface(base);
  PlannerOptions options;
  options.K = 20;
  options.restarts = 2;
  options.seed = 5;
  const PlanResult base_plan = PlanGrasp(base_surface, MeshGraspModel(base, 0.5, 8), options);
  ASSERT_TRUE(base_plan.force_closure);
  for (const int e : {-1000, -600, -400, -100, 100, 400, 600, 1000}) {
    const TriangleMesh mesh(base.vertices() * std::ldexp(1.0, e), base.faces());
    EXPECT_EQ(mesh.num_faces(), base.num_faces()) << "2^" << e;
    EXPECT_EQ(mesh.center_of_mass(), base.center_of_mass() * std::ldexp(1.0, e)) << "2^" << e;
    EXPECT_EQ(mesh.max_radius(), std::ldexp(base.max_radius(), e));
    EXPECT_EQ(mesh.face_normals(), base.face_normals());
    EXPECT_EQ(mesh.area_cdf(), base.area_cdf());
    EXPECT_EQ(mesh.area(), std::ldexp(base.area(), 2 * e));  // inf or 0 beyond the range
    ASSERT_TRUE(mesh.volume().has_value());
    EXPECT_EQ(*mesh.volume(), std::ldexp(*base.volume(), 3 * e));
    const MeshSurface surface(mesh);
    const PlanResult plan = PlanGrasp(surface, MeshGraspModel(mesh, 0.5, 8), options);
    EXPECT_EQ(plan.q, base_plan.q) << "2^" << e;
    EXPECT_EQ(plan.evaluations, base_plan.evaluations);
    ASSERT_EQ(plan.contacts.size(), base_plan.contacts.size());
    for (std::size_t i = 0; i < plan.contacts.size(); ++i)
      EXPECT_EQ(ContactAt(mesh, plan.contacts[i]).p,
                ContactAt(base, base_plan.contacts[i]).p * std::ldexp(1.0, e));
  }
  // Powers of ten: the same Q to rounding, from 1e-300 to 1e300.
  for (int e = -300; e <= 300; e += 50) {
    const TriangleMesh mesh(base.vertices() * std::pow(10.0, e), base.faces());
    const MeshSurface surface(mesh);
    const PlanResult plan = PlanGrasp(surface, MeshGraspModel(mesh, 0.5, 8), options);
    EXPECT_NEAR(plan.q, base_plan.q, 1e-9) << "1e" << e;
  }
  // An extent beyond double's range is refused in words.
  Eigen::MatrixX3d V = base.vertices();
  V.col(0) *= 1.7e308 / V.col(0).cwiseAbs().maxCoeff();
  EXPECT_THAT([&] { TriangleMesh(V, base.faces()); },
              ThrowsMessage<InputError>(HasSubstr("the mesh is larger than double's range")));
}

}  // namespace
}  // namespace trigrasp
