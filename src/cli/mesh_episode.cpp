#include "cli/mesh_episode.h"

#include <cmath>
#include <vector>

#include "trigrasp/grasp_quality.h"

namespace trigrasp::cli {

MeshEpisodes::MeshEpisodes(const MeshInput& input, const PlanSetup& setup, bool sample)
    : input_(input),
      setup_(setup),
      sample_(sample),
      planner_(sample ? "sample" : "plan"),
      surface_(input.mesh),
      model_(MakeGraspModel(input.mesh, setup)),
      geometry_(input.mesh) {}

nlohmann::json MeshEpisodes::Run(std::uint64_t seed, int threads, std::string* brief) const {
  PlannerOptions o = setup_.options;
  o.seed = seed;
  o.threads = threads;
  nlohmann::json record;
  std::vector<SurfacePoint> grasp;
  if (sample_) {
    SampleResult result = SampleGrasps(surface_, model_, o, setup_.evaluations);
    if (brief) *brief = result.BriefReport();
    record = SampleResultJson(result, input_, setup_, o);
    grasp = std::move(result.contacts);
  } else {
    PlanResult result = PlanGrasp(surface_, model_, o);
    if (brief) *brief = result.BriefReport();
    record = PlanResultJson(result, input_, geometry_, setup_, o, planner_);
    grasp = std::move(result.contacts);
  }
  if (setup_.min_mu) {
    std::vector<Contact> contacts;
    for (const SurfacePoint& p : grasp) contacts.push_back(surface_.ContactAt(p));
    const double mu = MinimumFriction(contacts, model_, o.metric, o.evaluator);
    record["min_mu"] = std::isfinite(mu) ? nlohmann::json(mu) : nlohmann::json(nullptr);
  }
  return record;
}

}  // namespace trigrasp::cli
