// Robust quality (app/robust.h): the batched scores equal a brute-force Monte Carlo of the same
// draws, computed here from the draws alone (closest points and closing lines by brute force over
// the triangles, Q by the qhull reference, the statistics by hand); the draws are a function of
// the seed and the stream.
#include "app/robust.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Geometry>

#include "tests/test_meshes.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::app {
namespace {

using testing_meshes::Cube;
using testing_meshes::UvSphere;

Eigen::Vector3d FaceNormal(const TriangleMesh& mesh, int f) {
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a).normalized();
}

// The nearest point of the surface by trying every face. A point nearest to an edge is as near
// to both its faces, up to rounding, with two normals: the squared distance and the lowest face
// on a tie decide, as ClosestPoint defines.
Contact Nearest(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  Contact out;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d q = ProjectToFace(mesh, f, p).Position(mesh);
    if ((q - p).squaredNorm() < best) best = (q - p).squaredNorm(), out = {q, FaceNormal(mesh, f)};
  }
  return out;
}

// Where the segment from `from` to `to` meets face f (Moller-Trumbore), as its parameter.
std::optional<double> Meets(const TriangleMesh& mesh, int f, const Eigen::Vector3d& from,
                            const Eigen::Vector3d& to) {
  const auto& V = mesh.vertices();
  const auto& F = mesh.faces();
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  const Eigen::Vector3d d = to - from, e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-14) return std::nullopt;
  const Eigen::Vector3d s = from - a;
  const double u = s.dot(h) / det;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det, t = e2.dot(q) / det;
  if (u < -1e-12 || v < -1e-12 || u + v > 1 + 1e-12 || t < 0 || t > 1) return std::nullopt;
  return t;
}

// The brute-force Monte Carlo: each draw's contacts from the draw alone, Q by qhull, and the
// statistics.
RobustScores BruteForce(const TriangleMesh& mesh, double max_width,
                        const std::vector<Contact>& contacts, const GraspModel& model,
                        const std::vector<RobustDraw>& draws, bool jaw) {
  const Eigen::Vector3d c = mesh.center_of_mass();
  std::vector<double> q;
  for (const RobustDraw& d : draws) {
    std::vector<Contact> moved;
    if (jaw) {
      const Eigen::Vector3d x = (contacts[1].p - contacts[0].p).normalized();
      const Eigen::Vector3d e = d.offsets[0] - d.offsets[0].dot(x) * x;
      const Eigen::Vector3d mid =
          d.rotation * ((contacts[0].p + contacts[1].p) / 2 - c) + c + d.translation + e;
      const Eigen::Vector3d u = d.rotation * x;
      const Eigen::Vector3d from = mid - max_width / 2 * u, to = mid + max_width / 2 * u;
      double lo = 2, hi = -1;
      int lo_f = -1, hi_f = -1;
      for (int f = 0; f < mesh.num_faces(); ++f) {
        if (const auto t = Meets(mesh, f, from, to)) {
          if (*t < lo) lo = *t, lo_f = f;
          if (*t > hi) hi = *t, hi_f = f;
        }
      }
      if (lo_f < 0 || !(hi > lo)) {
        q.push_back(0.0);
        continue;
      }
      moved = {{from + lo * (to - from), FaceNormal(mesh, lo_f)},
               {from + hi * (to - from), FaceNormal(mesh, hi_f)}};
    } else {
      for (std::size_t i = 0; i < contacts.size(); ++i) {
        const Eigen::Vector3d& n = contacts[i].n_out;
        const Eigen::Vector3d e = d.offsets[i] - d.offsets[i].dot(n) * n;
        moved.push_back(Nearest(mesh, d.rotation * (contacts[i].p - c) + c + d.translation + e));
      }
    }
    GraspModel m = model;
    m.mu = d.mu;
    QualityOptions options;
    options.evaluator = Evaluator::kQhull;
    options.group_size = m.wrenches_per_contact();
    q.push_back(EvaluateQuality(ContactWrenches(moved, m), options).q);
  }
  RobustScores s;
  double sum = 0;
  for (const double v : q) sum += v, s.pfc += v > 0 ? 1.0 / q.size() : 0.0;
  s.q_mean = sum / q.size();
  std::vector<double> sorted = q;
  std::sort(sorted.begin(), sorted.end());
  const double at = 0.05 * (sorted.size() - 1);
  const int k = static_cast<int>(at);
  s.q_p05 = sorted[k] + (at - k) * (sorted[std::min<int>(k + 1, sorted.size() - 1)] - sorted[k]);
  return s;
}

RobustOptions Perturbations(long samples) {
  RobustOptions o;
  o.samples = samples;
  o.contact_std = 0.05;  // the meshes are of radius 1
  o.translation_std = 0.05;
  o.rotation_std = 0.1;
  o.mu_std = 0.1;
  return o;
}

TEST(RobustTest, FourFingersOnASphereEqualTheBruteForceMonteCarlo) {
  const TriangleMesh mesh = UvSphere(16, 10);
  GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  std::vector<Contact> contacts;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1, 0, 0.1), Eigen::Vector3d(-1, 0.1, 0),
                                   Eigen::Vector3d(0, 1, -0.1), Eigen::Vector3d(0.1, -1, 0.2)}) {
    contacts.push_back(Nearest(mesh, p));
  }
  const RobustOptions o = Perturbations(40);
  const std::vector<RobustDraw> draws = DrawPerturbations(o, 4, model.mu, 7, kRobustStream);
  ASSERT_EQ(draws.size(), 40u);
  const RobustScores fast =
      RobustQuality(mesh, nullptr, contacts, model, Metric::kL1, Evaluator::kFast, draws);
  const RobustScores brute = BruteForce(mesh, 0, contacts, model, draws, false);
  EXPECT_NEAR(fast.pfc, brute.pfc, 1e-12);
  EXPECT_NEAR(fast.q_mean, brute.q_mean, 1e-9);
  EXPECT_NEAR(fast.q_p05, brute.q_p05, 1e-9);
  // Some draws leave force closure and some keep it: the scores are not trivially 0 or 1.
  EXPECT_GT(fast.pfc, 0.0);
  EXPECT_LT(fast.q_p05, fast.q_mean);
}

TEST(RobustTest, AJawOnACubeEqualsTheBruteForceMonteCarlo) {
  const TriangleMesh mesh = Cube();
  GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  model.contact = ContactType::kSoft;
  model.torsion = 0.05 * model.torque_scale;
  JawOptions jaw;
  jaw.max_width = 3.0;
  jaw.finger_depth = 0.5;
  jaw.finger_width = 0.5;
  jaw.finger_thickness = 0.2;
  const JawScene scene(mesh, jaw);
  const std::vector<Contact> contacts = {{Eigen::Vector3d(-1, 0.2, 0.1), -Eigen::Vector3d::UnitX()},
                                         {Eigen::Vector3d(1, 0.2, 0.1), Eigen::Vector3d::UnitX()}};
  RobustOptions o = Perturbations(60);
  o.rotation_std = 0.3;  // enough to tilt the jaw out of its friction cones at times
  const std::vector<RobustDraw> draws = DrawPerturbations(o, 2, model.mu, 3, kRobustStream + 5);
  const RobustScores fast =
      RobustQuality(mesh, &scene, contacts, model, Metric::kL1, Evaluator::kFast, draws);
  const RobustScores brute = BruteForce(mesh, jaw.max_width, contacts, model, draws, true);
  EXPECT_NEAR(fast.pfc, brute.pfc, 1e-12);
  EXPECT_NEAR(fast.q_mean, brute.q_mean, 1e-9);
  EXPECT_NEAR(fast.q_p05, brute.q_p05, 1e-9);
  EXPECT_GT(fast.pfc, 0.0);
  EXPECT_LT(fast.pfc, 1.0);
}

TEST(RobustTest, TheDrawsAreTheSeedsAndStreams) {
  const RobustOptions o = Perturbations(5);
  const auto a = DrawPerturbations(o, 3, 0.5, 11, 2), b = DrawPerturbations(o, 3, 0.5, 11, 2);
  const auto c = DrawPerturbations(o, 3, 0.5, 11, 3);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(a[i].rotation, b[i].rotation);
    EXPECT_EQ(a[i].translation, b[i].translation);
    EXPECT_EQ(a[i].offsets, b[i].offsets);
    EXPECT_EQ(a[i].mu, b[i].mu);
    EXPECT_NE(a[i].translation, c[i].translation);
    EXPECT_NEAR((a[i].rotation.transpose() * a[i].rotation - Eigen::Matrix3d::Identity()).norm(),
                0.0, 1e-12);
    EXPECT_GE(a[i].mu, 0.0);
  }
  // Without perturbations every draw is the grasp itself.
  RobustOptions none;
  none.samples = 3;
  none.contact_std = none.translation_std = none.rotation_std = none.mu_std = 0.0;
  for (const RobustDraw& d : DrawPerturbations(none, 2, 0.5, 1, 1)) {
    EXPECT_EQ(d.rotation, Eigen::Matrix3d::Identity());
    EXPECT_EQ(d.translation, Eigen::Vector3d::Zero());
    EXPECT_EQ(d.mu, 0.5);
  }
}

TEST(RobustTest, ScoresOfASampleAreItsShareMeanAndNumpysPercentile) {
  std::vector<double> q;
  for (int i = 20; i >= 1; --i) q.push_back(i - 5.0);  // -4 .. 15
  const RobustScores s = ScoresOf(q);
  EXPECT_DOUBLE_EQ(s.pfc, 15.0 / 20.0);
  EXPECT_DOUBLE_EQ(s.q_mean, 5.5);
  EXPECT_DOUBLE_EQ(s.q_p05, -4.0 + 0.95);  // numpy.percentile(q, 5)
}

TEST(RobustTest, OptionsOutOfRangeAreNamed) {
  RobustOptions o;
  std::string why;
  o.contact_std = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "contact_std must be finite and >= 0, got -1");
  o = RobustOptions();
  o.samples = -2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "samples must be in [0, 100000], got -2");
}

}  // namespace
}  // namespace trigrasp::app
