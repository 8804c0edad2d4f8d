// label --simulate (label.h): every labelled grasp as a record `trigrasp simulate` reads, checked
// in physics with its default options. Built into trigrasp_app_label when MuJoCo is found
// (TRIGRASP_LABEL_SIMULATE), else LabelCanSimulate is false and --simulate is refused.
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/label.h"
#include "app/label_grasps.h"
#include "app/records.h"
#include "trigrasp/check.h"

#if TRIGRASP_LABEL_SIMULATE
#include "app/simulate.h"
#endif

namespace trigrasp::app {

bool LabelCanSimulate() { return TRIGRASP_LABEL_SIMULATE != 0; }

namespace {

// A grasp as the record simulate reads: its contacts, the run's grasp model and, for the jaw, its
// pose and the jaw's boxes.
nlohmann::json GraspRecord(const GraspLabel& g, const LabelSetup& setup) {
  const RunParts run = PartsOf(setup);
  nlohmann::json r;
  r["planner"] = setup.data.planner;
  r["contacts"] = nlohmann::json::array();
  for (const Contact& c : g.contacts) {
    r["contacts"].push_back({{"p", Vec3Json(c.p)}, {"n", Vec3Json(c.n_out)}});
  }
  r["settings"] = SettingsJson(*run.model, *run.planner, OutputOptions());
  if (run.jaw) {
    r["settings"]["jaw"] = JawSettingsJson(setup.jaw.jaw);
    nlohmann::json pose = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
      pose.push_back(nlohmann::json::array());
      for (int k = 0; k < 4; ++k) pose[i].push_back(g.pose.pose(i, k));
    }
    r["pose"] = pose;
    r["width"] = g.pose.width;
  }
  return r;
}

}  // namespace

void SimulateLabels(const MeshInput& input, const LabelSetup& setup, int threads,
                    ObjectGraspLabels* labels) {
#if TRIGRASP_LABEL_SIMULATE
  std::vector<nlohmann::json> records;
  for (const GraspLabel& g : labels->grasps) records.push_back(GraspRecord(g, setup));
  if (records.empty()) return;
  SimulateSetup simulate;
  simulate.threads = threads;
  const std::vector<nlohmann::json> out =
      SimulateRecords(input, records, input.path + " (its labels)", false, simulate);
  TRIGRASP_CHECK(out.size() == labels->grasps.size(), "one simulate record per grasp");
  for (std::size_t i = 0; i < out.size(); ++i) {
    GraspLabel& g = labels->grasps[i];
    g.simulated = true;
    g.held = out[i].value("held", false);
    g.q_sim = out[i].contains("q_sim") && out[i]["q_sim"].is_number()
                  ? out[i]["q_sim"].get<double>()
                  : std::numeric_limits<double>::quiet_NaN();
  }
#else
  (void)input, (void)setup, (void)threads, (void)labels;
  TRIGRASP_CHECK(false, "label --simulate in a build without physics");
#endif
}

}  // namespace trigrasp::app
