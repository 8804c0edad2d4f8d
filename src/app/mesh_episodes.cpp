#include "app/mesh_episodes.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "app/robust.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/grasp_quality.h"

namespace trigrasp::app {

namespace {

// Adds the record's "robust" scores of the grasp found, when robust draws are asked for.
void AddRobust(const TriangleMesh& mesh, const JawScene* scene,
               const std::vector<Contact>& contacts, const GraspModel& model,
               const PlannerOptions& o, const RobustOptions& robust, nlohmann::json* record,
               const ClosestPoints* nearest = nullptr) {
  if (robust.samples <= 0 || contacts.empty()) return;
  const std::vector<RobustDraw> draws =
      DrawPerturbations(robust, static_cast<int>(contacts.size()), model.mu, o.seed, kRobustStream);
  (*record)["settings"]["robust"] = {{"samples", robust.samples},
                                     {"contact_std", robust.contact_std},
                                     {"mu_std", robust.mu_std},
                                     {"translation_std", robust.translation_std},
                                     {"rotation_std", robust.rotation_std}};
  (*record)["robust"] = RobustJson(
      robust.samples,
      RobustQuality(mesh, scene, contacts, model, o.metric, o.evaluator, draws, nearest));
}

}  // namespace

PlanEpisodes::PlanEpisodes(const MeshInput& input, const PlanSetup& setup)
    : input_(input),
      setup_(setup),
      surface_(input.mesh),
      model_(MakeGraspModel(input.mesh, setup.model)),
      angles_(input.mesh),
      warning_(UnitMismatch(input, setup.planner.max_span, 0.0)) {
  if (setup.robust.samples > 0) nearest_ = std::make_unique<ClosestPoints>(input.mesh);
}

Episode PlanEpisodes::Run(std::uint64_t seed, int threads) const {
  const PlannerOptions o =
      EpisodeOptions(setup_.planner, setup_.model, setup_.output, seed, threads);
  PlanResult result = PlanGrasp(surface_, model_, o);
  Episode episode;
  episode.brief = result.BriefReport();
  episode.record = PlanRecord(result, input_, angles_, setup_.model, o, setup_.output, "plan");
  std::vector<Contact> contacts;
  for (const SurfacePoint& p : result.contacts) contacts.push_back(surface_.ContactAt(p));
  if (setup_.output.min_mu) {
    episode.record["min_mu"] = MinMuJson(MinimumFriction(contacts, model_, o.metric, o.evaluator));
  }
  AddRobust(input_.mesh, nullptr, contacts, model_, o, setup_.robust, &episode.record,
            nearest_.get());
  if (!warning_.empty()) episode.record["units_warning"] = warning_;
  episode.contacts = std::move(result.contacts);
  return episode;
}

SampleEpisodes::SampleEpisodes(const MeshInput& input, const SampleSetup& setup)
    : input_(input),
      setup_(setup),
      surface_(input.mesh),
      model_(MakeGraspModel(input.mesh, setup.model)),
      warning_(UnitMismatch(input, setup.planner.max_span, 0.0)) {}

Episode SampleEpisodes::Run(std::uint64_t seed, int threads) const {
  const PlannerOptions o =
      EpisodeOptions(setup_.planner, setup_.model, setup_.output, seed, threads);
  SampleResult result = SampleGrasps(surface_, model_, o, setup_.sample.evaluations);
  Episode episode;
  episode.brief = result.BriefReport();
  episode.record = SampleRecord(result, input_, setup_.model, o, setup_.sample, setup_.output);
  if (setup_.output.min_mu) {
    std::vector<Contact> contacts;
    for (const SurfacePoint& p : result.contacts) contacts.push_back(surface_.ContactAt(p));
    episode.record["min_mu"] = MinMuJson(MinimumFriction(contacts, model_, o.metric, o.evaluator));
  }
  if (!warning_.empty()) episode.record["units_warning"] = warning_;
  episode.contacts = std::move(result.contacts);
  return episode;
}

JawEpisodes::JawEpisodes(const MeshInput& input, const JawSetup& setup)
    : input_(input),
      setup_(setup),
      model_(MakeGraspModel(input.mesh, setup.model)),
      angles_(input.mesh),
      warning_(UnitMismatch(
          input, setup.jaw.max_width,
          std::min({setup.jaw.finger_depth, setup.jaw.finger_width, setup.jaw.finger_thickness}))) {
  if (setup.robust.samples > 0) scene_ = std::make_unique<JawScene>(input.mesh, setup.jaw);
}

Episode JawEpisodes::Run(std::uint64_t seed, int threads) const {
  PlannerOptions o = EpisodeOptions(setup_.planner, setup_.model, setup_.output, seed, threads);
  o.fingers = 2;
  JawPlanResult result = PlanJawGrasp(input_.mesh, model_, setup_.jaw, o);
  Episode episode;
  episode.brief = result.BriefReport();
  episode.record = JawRecord(result, input_, angles_, setup_, o);
  if (setup_.output.min_mu) {
    double mu = std::nan("");
    if (!result.plan.contacts.empty()) {
      std::vector<Contact> contacts;
      for (const SurfacePoint& p : result.plan.contacts) {
        contacts.push_back(ContactAt(input_.mesh, p));
      }
      mu = MinimumFriction(contacts, model_, o.metric, o.evaluator);
    }
    episode.record["min_mu"] = MinMuJson(mu);
  }
  std::vector<Contact> contacts;
  for (const SurfacePoint& p : result.plan.contacts) contacts.push_back(ContactAt(input_.mesh, p));
  AddRobust(input_.mesh, scene_.get(), contacts, model_, o, setup_.robust, &episode.record);
  if (!warning_.empty()) episode.record["units_warning"] = warning_;
  episode.contacts = std::move(result.plan.contacts);
  return episode;
}

}  // namespace trigrasp::app
