#pragma once

// Robust grasp quality as Dex-Net defines it: the probability of force closure and the mean and
// 5th percentile of Q over random perturbations of the contacts, the friction coefficient and the
// object's pose (docs/design.md, "Robust quality").
//
// A draw perturbs a grasp as follows (c the mesh's centre of mass):
//  - the pose: the gripper relative to the object turned by R = exp([r]) with r ~ N(0,
//    rotation_std^2 I) (radians) about c and moved by t ~ N(0, translation_std^2 I);
//  - the contacts: each moved by e_i ~ N(0, contact_std^2 I) projected onto the plane square to
//    its normal (a jaw: onto the plane square to its closing axis, one offset for the jaw);
//  - friction: mu' = max(0, mu + mu_std z), z ~ N(0, 1).
// The perturbed contacts of n fingers are the surface points nearest to R (p_i - c) + c + t + e_i;
// those of a jaw are where it closes (JawScene::ClosingContacts) from the moved midpoint along
// the turned axis. A draw in which the jaw meets the surface in fewer than two points counts as
// not in force closure with Q = 0.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "app/options.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/grasp/metric.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/jaw.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::app {

struct RobustOptions {
  long samples = 0;                // draws per grasp; 0: no robust scores
  double contact_std = 0.0025;     // metres (mesh units) along the surface
  double mu_std = 0.1;             // of the friction coefficient
  double translation_std = 0.005;  // metres (mesh units)
  double rotation_std = 0.05;      // radians

  // False, and says why in *error (naming the field), when an option is out of range.
  bool IsValid(std::string* error) const;
};

// The section of the robust options in --help and the docstrings.
inline constexpr const char* kRobustSection = "Robust quality";

// robust (--robust SAMPLES), contact_std, mu_std, translation_std, rotation_std.
OptionGroup<RobustOptions> RobustGroup();

// The seed of a batch's robust draws (`trigrasp quality --seed S`, Python's quality(seed=S)),
// default 1; `help` says which stream a grasp takes.
Option RobustSeedOption(const std::string& help);

// The stream of a seed that a grasp's robust draws take: a planning episode's (plan, plan-jaw)
// this one of its seed, line N of a quality batch this + N of --seed, and a label's candidate k
// this + k of the run's seed.
inline constexpr std::uint64_t kRobustStream = std::uint64_t{1} << 41;

// The "robust" object of a record: {"samples", "pfc", "q_mean", "q_p05"}.
struct RobustScores;
nlohmann::json RobustJson(long samples, const RobustScores& scores);

// One draw's perturbation.
struct RobustDraw {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> offsets;  // one per contact (before the projection)
  double mu = 0.0;
};

// The `options.samples` draws of stream `stream` of `seed` for a grasp of `contacts` contacts
// under friction mu: the same for the same arguments on any thread.
std::vector<RobustDraw> DrawPerturbations(const RobustOptions& options, int contacts, double mu,
                                          std::uint64_t seed, std::uint64_t stream);

// The contacts of a grasp perturbed by a draw (see above): `scene` for a jaw (two contacts), null
// for n fingers, whose moved points go to the mesh's nearest (`nearest`, the tree of the mesh,
// when given; ClosestPoint's same answers otherwise). Empty when the jaw meets the surface in
// fewer than two points.
std::vector<Contact> PerturbedContacts(const TriangleMesh& mesh, const JawScene* scene,
                                       const std::vector<Contact>& contacts, const RobustDraw& draw,
                                       const ClosestPoints* nearest = nullptr);

struct RobustScores {
  double pfc = 0.0;     // the share of draws in force closure
  double q_mean = 0.0;  // the mean of Q over the draws
  double q_p05 = 0.0;   // the 5th percentile of Q (linear between order statistics, as numpy's)
};

// The scores of a sample of Q values (not empty).
RobustScores ScoresOf(std::vector<double> q);

// The robust scores of a grasp: Q of each draw's perturbed contacts under `model` with the
// draw's mu, by `evaluator` (the fast one by default: one wrench matrix reused for the draws).
RobustScores RobustQuality(const TriangleMesh& mesh, const JawScene* scene,
                           const std::vector<Contact>& contacts, const GraspModel& model,
                           Metric metric, Evaluator evaluator, const std::vector<RobustDraw>& draws,
                           const ClosestPoints* nearest = nullptr);

}  // namespace trigrasp::app
