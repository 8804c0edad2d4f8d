#include "cli/jaw_episode.h"

#include <cmath>
#include <vector>

#include "trigrasp/grasp_quality.h"
#include "trigrasp/planner/jaw.h"

namespace trigrasp::cli {

JawEpisodes::JawEpisodes(const MeshInput& input, const PlanSetup& setup)
    : input_(input),
      setup_(setup),
      model_(MakeGraspModel(input.mesh, setup)),
      geometry_(input.mesh) {}

nlohmann::json JawEpisodes::Run(std::uint64_t seed, int threads, std::string* brief) const {
  PlannerOptions o = setup_.options;
  o.fingers = 2;
  o.seed = seed;
  o.threads = threads;
  const JawPlanResult result = PlanJawGrasp(input_.mesh, model_, setup_.jaw, o);
  if (brief) *brief = result.BriefReport();
  nlohmann::json j = PlanResultJson(result.plan, input_, geometry_, setup_, o, "plan-jaw");
  const JawOptions& jaw = setup_.jaw;
  j["settings"]["jaw"] = {{"max_width", jaw.max_width},
                          {"min_width", jaw.min_width},
                          {"finger_depth", jaw.finger_depth},
                          {"finger_width", jaw.finger_width},
                          {"finger_thickness", jaw.finger_thickness},
                          {"approaches", jaw.approaches}};
  if (result.pose) {
    const JawPose& p = *result.pose;
    j["width"] = p.width;
    j["approach"] = Vec3Json(p.approach);
    j["approach_index"] = p.approach_index;
    nlohmann::json pose = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) {
      pose.push_back({p.pose(r, 0), p.pose(r, 1), p.pose(r, 2), p.pose(r, 3)});
    }
    j["pose"] = pose;
  } else {
    j["width"] = j["approach"] = j["approach_index"] = j["pose"] = nullptr;
  }
  if (setup_.min_mu) {
    double mu = std::nan("");
    if (!result.plan.contacts.empty()) {
      std::vector<Contact> contacts;
      for (const SurfacePoint& p : result.plan.contacts) {
        contacts.push_back(ContactAt(input_.mesh, p));
      }
      mu = MinimumFriction(contacts, model_, o.metric, o.evaluator);
    }
    j["min_mu"] = std::isfinite(mu) ? nlohmann::json(mu) : nlohmann::json(nullptr);
  }
  return j;
}

}  // namespace trigrasp::cli
