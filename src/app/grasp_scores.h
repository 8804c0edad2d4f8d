#pragma once

// The options of scoring many grasps at once: Q or the smallest friction of grasps given by their
// faces and barycentric coordinates on one mesh (the Python module's quality and min_mu), and Q
// of wrench sets (quality_of_wrenches). The grasp model's options are the planning commands', so
// that a planned grasp scores its q.

#include <string>

#include "app/options.h"
#include "app/robust.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::app {

// The section of the evaluation's options.
inline constexpr const char* kEvaluationSection = "The evaluation";

struct ScoreSetup {
  GraspModelOptions model;
  Evaluator evaluator = Evaluator::kFast;
  int threads = 0;         // 0: all cores; the values do not depend on it
  RobustOptions robust;    // with samples: each grasp's robust scores too
  std::uint64_t seed = 1;  // of the robust draws: grasp b (from 0) takes stream kRobustStream +
                           // b + 1, as line b + 1 of `trigrasp quality --robust --seed`
};

// The grasp model, then the evaluator and the threads; with `robust`, the robust options and
// their seed (RobustGroup, RobustSeedOption). With `mu` false, without mu (min_mu seeks it).
OptionTable ScoreTable(ScoreSetup* setup, bool mu = true, bool robust = true);

struct WrenchScoreSetup {
  QualityOptions quality;  // metric, evaluator, group_size
  int threads = 0;
};

// metric and group_size (the grasp model), evaluator and threads.
OptionTable WrenchScoreTable(WrenchScoreSetup* setup);

}  // namespace trigrasp::app
