#pragma once

// Many labelled grasps of one object (`trigrasp label`): candidates from the planner's restarts
// (their starts and their walked and polished ends) and from a sampler, each scored (hard and soft
// Q, force closure, min_mu, robust scores, and for the jaw its pose and the whole gripper's
// collision), then deduplicated and chosen, positives and negatives in a set proportion.
// docs/formats.md ("Label folders") states the rules.

#include <atomic>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "app/mesh_input.h"
#include "app/planning_options.h"
#include "app/robust.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/planner/jaw.h"

namespace trigrasp::app {

struct DataSetOptions;
struct LabelSetup;

// Where a candidate came from.
enum class GraspSource : std::uint8_t {
  kPlannerStart = 0,  // a restart's start (a random grasp past Thr)
  kPlannerEnd = 1,    // a restart's end (its walk, polished when the planner polishes)
  kAntipodal = 2,     // the sampler: a closing line in the friction cone (jaw), or n points
  kRandom = 3,        // the sampler: a closing line in the half space of the inward normal (jaw)
};

// One labelled grasp.
struct GraspLabel {
  std::vector<SurfacePoint> locations;
  std::vector<Contact> contacts;  // p and the outward normal of each location
  GraspSource source = GraspSource::kAntipodal;
  std::uint64_t stream = 0;    // the candidate's number: its draws' stream
  double q = 0.0;              // Q with hard contacts
  double q_soft = 0.0;         // Q with soft contacts
  double q_model = 0.0;        // Q under the run's model (its contact type)
  bool force_closure = false;  // q_model > 0
  double min_mu = 0.0;         // under the run's model; +inf: no mu up to 10 closes it
  double pfc = 0.0, q_mean = 0.0, q_p05 = 0.0;  // NaN without robust draws
  bool jaw = false;
  JawPose pose;                // the jaw's
  bool collision_free = true;  // the jaw: its line of action is clear and its gripper meets nothing
  bool positive = false;
  // label --simulate: whether it was checked in physics, held, and q_sim (NaN when none).
  bool simulated = false;
  bool held = false;
  double q_sim = std::numeric_limits<double>::quiet_NaN();
};

struct ObjectGraspLabels {
  std::vector<GraspLabel> grasps;  // the chosen ones: positives first (by falling q_model)
  long candidates = 0;             // scored
  long duplicates = 0;             // of which dropped as too close to a chosen one
  int planner_episodes = 0;
  long evaluations = 0;  // Q evaluations of the planner's episodes (their `evaluations`)
  // How the object's labelling ended: "completed"; "evaluation_limit" when the object's
  // --max-evaluations ended some restart of an episode; "time_limit" when its --time-limit ended
  // an episode or the scoring (the grasps are those chosen from what was scored by then).
  std::string termination = "completed";
  int contacts = 0;             // n
  double distance_scale = 0.0;  // rho: the rotation's length in the pose distance
  double min_distance = 0.0;    // in mesh units
};

// What one run needs of its set-up, whichever planner it names (setup.data.planner).
struct RunParts {
  bool jaw = false;
  const GraspModelOptions* model = nullptr;
  const PlannerOptions* planner = nullptr;
  const OutputOptions* output = nullptr;
};
RunParts PartsOf(const LabelSetup& setup);

// The grasps of a run when --grasps is not given: 200 for the jaw, 100 for n fingers.
long DefaultGrasps(const std::string& planner);

// The planner episodes of each object: one per 100 grasps asked for (at least one).
int PlannerEpisodes(const DataSetOptions& data);

// The bounds apply per object: PlannerOptions::max_evaluations is shared equally among the
// object's planner episodes (the first ones the remainder), and PlannerOptions::time_limit is a
// deadline for the object's whole labelling from its start (after its mesh is read): the episodes
// have its first half (an episode has what is left of that half as its time limit, and one not
// begun by then is not run); after the deadline no round of sampler draws begins and no candidate
// is scored (the robust scores of the chosen negatives are still drawn). Throws
// OptionError naming max_evaluations when the bound leaves some episode less than K + restarts.
void CheckObjectBounds(const LabelSetup& setup);

// The pose distance of two jaw grasps: |t1 - t2| + rho * angle(R1, R2), the angle the smaller of
// the two for R2 and R2 turned half a turn about the approach (the fingers swapped).
double JawPoseDistance(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b, double rho);

// The contact distance of two grasps of n fingers: the largest distance of a contact to its
// partner, under the pairing that makes it smallest (every pairing for n <= 6, else in order).
double ContactDistance(const std::vector<Contact>& a, const std::vector<Contact>& b);

// Labels one object under `setup` on `threads` threads: the same for any number of threads (but
// where a time limit stops it).
// Returns with `stop` turned true (empty grasps) as soon as it sees it. Throws InputError or
// OptionError for a mesh or options the planner refuses.
ObjectGraspLabels LabelObjectGrasps(const MeshInput& input, const LabelSetup& setup, int threads,
                                    const std::atomic<bool>& stop);

// label --simulate: each grasp of *labels checked in physics as `trigrasp simulate` checks its
// record with the default options (label_physics.cpp), on `threads` threads: simulated, held
// and q_sim set. Needs LabelCanSimulate().
void SimulateLabels(const MeshInput& input, const LabelSetup& setup, int threads,
                    ObjectGraspLabels* labels);

}  // namespace trigrasp::app
