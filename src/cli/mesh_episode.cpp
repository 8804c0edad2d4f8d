#include "cli/mesh_episode.h"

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
  if (sample_) {
    const SampleResult result = SampleGrasps(surface_, model_, o, setup_.evaluations);
    if (brief) *brief = result.BriefReport();
    return SampleResultJson(result, input_, setup_, o);
  }
  const PlanResult result = PlanGrasp(surface_, model_, o);
  if (brief) *brief = result.BriefReport();
  return PlanResultJson(result, input_, geometry_, setup_, o, planner_);
}

}  // namespace trigrasp::cli
