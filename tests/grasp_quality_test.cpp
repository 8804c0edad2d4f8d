#include "trigrasp/grasp_quality.h"

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "trigrasp/mesh/sample_surface.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

// Four contacts on the cube, one on each of four side faces, pushing inward.
std::vector<Contact> SideContacts() {
  return {{Eigen::Vector3d(1, 0.2, 0.1), Eigen::Vector3d(1, 0, 0)},
          {Eigen::Vector3d(-1, -0.1, 0.3), Eigen::Vector3d(-1, 0, 0)},
          {Eigen::Vector3d(0.3, 1, -0.2), Eigen::Vector3d(0, 1, 0)},
          {Eigen::Vector3d(-0.2, -1, 0.1), Eigen::Vector3d(0, -1, 0)}};
}

TEST(GraspQualityOptions, OneGroupOfConeEdgesPerContact) {
  GraspModel model;
  model.cone_edges = 6;
  const QualityOptions o = GraspQualityOptions(model, Metric::kLinf, Evaluator::kQhull);
  EXPECT_EQ(o.metric, Metric::kLinf);
  EXPECT_EQ(o.evaluator, Evaluator::kQhull);
  EXPECT_EQ(o.group_size, 6);
  EXPECT_EQ(o.max_linf_points, QualityOptions().max_linf_points);
}

// The same Q as building the wrenches and evaluating them by hand, for both metrics: with the
// wrong group size, L-infinity would combine edges of different contacts.
TEST(GraspQuality, IsEvaluateQualityOfTheContactWrenches) {
  const GraspModel model = MeshGraspModel(testing_meshes::Cube(), 0.5, 5);
  for (Metric metric : {Metric::kL1, Metric::kLinf}) {
    QualityOptions by_hand;
    by_hand.metric = metric;
    by_hand.group_size = 5;
    const double want = EvaluateQuality(ContactWrenches(SideContacts(), model), by_hand).q;
    EXPECT_EQ(GraspQuality(SideContacts(), model, metric, Evaluator::kFast).q, want);
    EXPECT_GT(want, 0.0);
  }
}

}  // namespace
}  // namespace trigrasp
