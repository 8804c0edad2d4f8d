// Many labelled grasps of one object (label_grasps.h).
#include "app/label_grasps.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include <Eigen/Geometry>

#include "app/label.h"
#include "trigrasp/check.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/worker_pool.h"
#include "trigrasp/random.h"

namespace trigrasp::app {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The streams of the seed that the sampler's draws take (the planner's episodes take the seeds
// S, S+1, ...; the robust draws kRobustStream + k), far apart so that they never meet.
constexpr std::uint64_t kSamplerStreams = std::uint64_t{1} << 40;
// Sampler draws per round, as a multiple of the grasps asked for, and the rounds at most.
constexpr long kDrawsPerGrasp = 2;
constexpr int kMaxRounds = 5;
// Attempts of one sampler draw to find a closing line within the opening range.
constexpr int kDrawAttempts = 10;
// Planner episodes: one per this many grasps asked for (at least one).
constexpr long kGraspsPerEpisode = 100;

struct Candidate {
  std::vector<SurfacePoint> locations;
  GraspSource source = GraspSource::kAntipodal;
  std::uint64_t stream = 0;
  std::optional<JawPose> pose;  // the jaw's, chosen when drawn
};

// A direction about the unit vector n: its angle to n has cosine uniform in [cos_lo, 1] (uniform
// over that cap of the sphere).
Eigen::Vector3d InCap(const Eigen::Vector3d& n, double cos_lo, Rng& rng) {
  const double cos_t = 1.0 - Uniform01(rng) * (1.0 - cos_lo);
  const double phi = 2 * M_PI * Uniform01(rng);
  Eigen::Index least;
  n.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::Unit(least)).normalized();
  const Eigen::Vector3d e2 = n.cross(e1);
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  return cos_t * n + sin_t * (std::cos(phi) * e1 + std::sin(phi) * e2);
}

// One sampler draw. The jaw: a uniform point of the surface and a closing direction in the
// friction cone about its inward normal (antipodal) or in the half space of it (random), the
// contacts where that line meets the surface first and last, redrawn until their distance is in
// the opening range; its approach at a uniform angle about the axis, and for an antipodal draw
// whose gripper meets the object there, the nearest approach with room (JawScene::Pose) when
// there is one. n fingers: n uniform points of the surface.
Candidate Draw(const MeshSurface& surface, const JawScene* scene, int fingers, double mu,
               std::uint64_t seed, std::uint64_t stream) {
  Rng rng = StreamRng(seed, kSamplerStreams + stream);
  Candidate c;
  c.stream = stream;
  if (scene == nullptr) {
    c.source = GraspSource::kRandom;
    for (int i = 0; i < fingers; ++i) c.locations.push_back(surface.RandomLocation(rng));
    return c;
  }
  const bool antipodal = stream % 2 == 0;
  c.source = antipodal ? GraspSource::kAntipodal : GraspSource::kRandom;
  const double cos_lo = antipodal ? 1.0 / std::sqrt(1.0 + mu * mu) : 0.0;
  const JawOptions& o = scene->options();
  for (int attempt = 0; attempt < kDrawAttempts; ++attempt) {
    const Contact at = surface.ContactAt(surface.RandomLocation(rng));
    const Eigen::Vector3d d = InCap(-at.n_out, cos_lo, rng);
    const double angle = 2 * M_PI * Uniform01(rng);
    const auto pair = scene->LineContacts(at.p, d);
    if (!pair) continue;
    const Eigen::Vector3d a = surface.ContactAt(pair->first).p;
    const Eigen::Vector3d b = surface.ContactAt(pair->second).p;
    const double width = (b - a).norm();
    if (!(width > 0.0) || width < o.min_width || width > o.max_width) continue;
    c.locations = {pair->first, pair->second};
    c.pose = scene->PoseAt(a, b, angle);
    if (antipodal && scene->FingersCollide(*c.pose)) {
      if (auto free = scene->Pose(a, b)) c.pose = free;
    }
    return c;
  }
  return c;  // no grasp: empty
}

// The model's variant with this contact type (the torsion of the run's options, or their default
// when the run's contacts are hard).
GraspModel ModelWith(const TriangleMesh& mesh, GraspModelOptions options, ContactType type) {
  options.contact = type;
  return MakeGraspModel(mesh, options);
}

}  // namespace

RunParts PartsOf(const LabelSetup& setup) {
  const std::string& p = setup.data.planner;
  if (p == "plan-jaw") return {true, &setup.jaw.model, &setup.jaw.planner, &setup.jaw.output};
  if (p == "sample")
    return {false, &setup.sample.model, &setup.sample.planner, &setup.sample.output};
  return {false, &setup.plan.model, &setup.plan.planner, &setup.plan.output};
}

long DefaultGrasps(const std::string& planner) { return planner == "plan-jaw" ? 200 : 100; }

int PlannerEpisodes(const DataSetOptions& data) {
  const long wanted = data.grasps > 0 ? data.grasps : DefaultGrasps(data.planner);
  return static_cast<int>(std::max(1L, (wanted + kGraspsPerEpisode - 1) / kGraspsPerEpisode));
}

void CheckObjectBounds(const LabelSetup& setup) {
  const PlannerOptions& p = *PartsOf(setup).planner;
  if (p.max_evaluations <= 0) return;
  const long episodes = PlannerEpisodes(setup.data);
  const long least = episodes * (static_cast<long>(p.K) + p.restarts);
  if (p.max_evaluations >= least) return;
  throw OptionError("max_evaluations",
                    "the bound is per object, shared among its " + std::to_string(episodes) +
                        " planner episode" + (episodes == 1 ? "" : "s") +
                        " (one per 100 grasps), each at least K + restarts = " +
                        std::to_string(p.K + p.restarts) + ": at least " + std::to_string(least) +
                        ", got " + std::to_string(p.max_evaluations));
}

double JawPoseDistance(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b, double rho) {
  const Eigen::Matrix3d Ra = a.topLeftCorner<3, 3>(), Rb = b.topLeftCorner<3, 3>();
  auto angle = [](const Eigen::Matrix3d& R) {
    return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
  };
  const Eigen::Matrix3d flip = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  const double theta = std::min(angle(Ra.transpose() * Rb), angle(Ra.transpose() * Rb * flip));
  return (a.topRightCorner<3, 1>() - b.topRightCorner<3, 1>()).norm() + rho * theta;
}

double ContactDistance(const std::vector<Contact>& a, const std::vector<Contact>& b) {
  TRIGRASP_CHECK(a.size() == b.size(), "grasps of one size");
  std::vector<int> order(a.size());
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      worst = std::max(worst, (a[i].p - b[order[i]].p).norm());
    }
    best = std::min(best, worst);
  } while (a.size() <= 6 && std::next_permutation(order.begin(), order.end()));
  return best;
}

ObjectGraspLabels LabelObjectGrasps(const MeshInput& input, const LabelSetup& setup, int threads,
                                    const std::atomic<bool>& stop) {
  const DataSetOptions& data = setup.data;
  const RunParts run = PartsOf(setup);
  const TriangleMesh& mesh = input.mesh;
  const long wanted = data.grasps > 0 ? data.grasps : DefaultGrasps(data.planner);
  const std::uint64_t seed = run.planner->seed;
  const int fingers = run.jaw ? 2 : run.planner->fingers;
  const Metric metric = run.model->metric;
  const Evaluator evaluator = run.planner->evaluator;

  const GraspModel model = MakeGraspModel(mesh, *run.model);
  const GraspModel hard = ModelWith(mesh, *run.model, ContactType::kHard);
  const GraspModel soft = ModelWith(mesh, *run.model, ContactType::kSoft);
  const MeshSurface surface(mesh);
  std::optional<JawScene> scene;
  if (run.jaw) scene.emplace(mesh, setup.jaw.jaw);
  const JawScene* jaw_scene = scene ? &*scene : nullptr;
  // n fingers' perturbed contacts go to the nearest mesh points: a tree, asked many times.
  std::optional<ClosestPoints> nearest;
  if (!run.jaw && data.robust.samples > 0) nearest.emplace(mesh);

  ObjectGraspLabels out;
  out.contacts = fingers;
  out.distance_scale = model.torque_scale;
  out.min_distance = data.min_distance * model.torque_scale;

  // The object's bounds (CheckObjectBounds): its deadline, the episodes' (half way to it, so
  // that their candidates can be scored in the other half), and the episodes' shares.
  using Clock = std::chrono::steady_clock;
  std::optional<Clock::time_point> deadline, episodes_deadline;
  if (run.planner->time_limit > 0.0) {
    const Clock::time_point start = Clock::now();
    auto after = [&](double seconds) {
      return start +
             std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    };
    deadline = after(run.planner->time_limit);
    episodes_deadline = after(run.planner->time_limit / 2);
  }
  std::atomic<bool> timed_out{false};
  auto past = [&] {
    if (!deadline || Clock::now() < *deadline) return false;
    timed_out.store(true);
    return true;
  };

  // The planner's episodes: seeds S, S+1, ..., each on one thread.
  out.planner_episodes = PlannerEpisodes(data);
  const long episodes = out.planner_episodes;
  std::vector<std::vector<Candidate>> from_episodes(out.planner_episodes);
  std::vector<long> episode_evaluations(out.planner_episodes, 0);
  std::vector<PlanTermination> episode_ends(out.planner_episodes, PlanTermination::kCompleted);
  ParallelFor(out.planner_episodes, threads, [&](int e) {
    if (stop.load()) return;
    PlannerOptions o = EpisodeOptions(*run.planner, *run.model, *run.output, seed + e, 1);
    o.record_curve = false;
    const long bound = run.planner->max_evaluations;
    if (bound > 0) o.max_evaluations = bound / episodes + (e < bound % episodes ? 1 : 0);
    if (episodes_deadline) {
      o.time_limit = std::chrono::duration<double>(*episodes_deadline - Clock::now()).count();
      if (!(o.time_limit > 0.0)) {
        timed_out.store(true);
        return;
      }
    }
    std::vector<Candidate>& mine = from_episodes[e];
    auto add = [&](const std::vector<SurfacePoint>& locations, GraspSource source) {
      if (locations.size() != static_cast<std::size_t>(fingers)) return;
      Candidate c;
      c.locations = locations;
      c.source = source;
      if (jaw_scene) {
        c.pose = jaw_scene->Pose(locations[0].Position(mesh), locations[1].Position(mesh));
        if (!c.pose) return;  // the walk's pairs are admitted; a start's may not be
      }
      mine.push_back(std::move(c));
    };
    if (run.jaw) {
      o.fingers = 2;
      const JawPlanResult r = PlanJawGrasp(mesh, model, setup.jaw.jaw, o);
      episode_evaluations[e] = r.plan.evaluations;
      episode_ends[e] = r.plan.termination;
      for (const auto& restart : r.plan.restarts) {
        add(restart.start, GraspSource::kPlannerStart);
        add(restart.contacts, GraspSource::kPlannerEnd);
      }
    } else if (data.planner == "sample") {
      const SampleResult r = SampleGrasps(surface, model, o, setup.sample.sample.evaluations);
      episode_evaluations[e] = r.evaluations;
      add(r.contacts, GraspSource::kPlannerEnd);
    } else {
      const PlanResult r = PlanGrasp(surface, model, o);
      episode_evaluations[e] = r.evaluations;
      episode_ends[e] = r.termination;
      for (const auto& restart : r.restarts) {
        add(restart.start, GraspSource::kPlannerStart);
        add(restart.contacts, GraspSource::kPlannerEnd);
      }
    }
  });
  std::vector<Candidate> candidates;
  for (auto& list : from_episodes) {
    for (auto& c : list) candidates.push_back(std::move(c));
  }
  for (std::size_t i = 0; i < candidates.size(); ++i) candidates[i].stream = i;
  for (int e = 0; e < out.planner_episodes; ++e) {
    out.evaluations += episode_evaluations[e];
    if (episode_ends[e] == PlanTermination::kTimeLimit) timed_out.store(true);
    if (episode_ends[e] == PlanTermination::kEvaluationLimit) out.termination = "evaluation_limit";
  }

  // A grasp's robust scores, from the stream of its candidate number.
  auto robust = [&](GraspLabel* g) {
    const std::vector<RobustDraw> d =
        DrawPerturbations(data.robust, fingers, model.mu, seed, kRobustStream + g->stream);
    const RobustScores s = RobustQuality(mesh, jaw_scene, g->contacts, model, metric, evaluator, d,
                                         nearest ? &*nearest : nullptr);
    g->pfc = s.pfc, g->q_mean = s.q_mean, g->q_p05 = s.q_p05;
  };
  // The scores of the candidates, in their order (none for one the evaluator refuses).
  std::vector<std::optional<GraspLabel>> scored;
  std::uint64_t next_draw = 0;
  const long target_negatives = std::lround(data.negatives * wanted);
  const long target_positives = wanted - target_negatives;
  long last_positives = -1, last_negatives = -1;
  for (int round = 0;; ++round) {
    if (stop.load()) return {};
    // This round's sampler draws, after the candidates so far; a candidate's stream is its place
    // in the list. None past the deadline: the choice is then made from what was scored.
    const long draws = past() ? 0 : kDrawsPerGrasp * wanted;
    std::vector<Candidate> drawn(draws);
    ParallelFor(static_cast<int>(draws), threads, [&](int i) {
      if (stop.load()) return;
      drawn[i] = Draw(surface, jaw_scene, fingers, model.mu, seed, next_draw + i);
    });
    next_draw += draws;
    for (auto& c : drawn) {
      if (c.locations.empty()) continue;
      c.stream = candidates.size();
      candidates.push_back(std::move(c));
    }
    const std::size_t from = scored.size();
    scored.resize(candidates.size());
    ParallelFor(static_cast<int>(candidates.size() - from), threads, [&](int k) {
      if (stop.load() || past()) return;
      const Candidate& c = candidates[from + k];
      GraspLabel g;
      g.locations = c.locations;
      g.source = c.source;
      g.stream = c.stream;
      for (const SurfacePoint& p : c.locations) g.contacts.push_back(ContactAt(mesh, p));
      try {
        g.q = GraspQuality(g.contacts, hard, metric, evaluator).q;
        g.q_soft = GraspQuality(g.contacts, soft, metric, evaluator).q;
        g.min_mu = MinimumFriction(g.contacts, model, metric, evaluator);
      } catch (const InputError&) {
        return;  // a grasp the evaluator refuses (e.g. too many wrenches) is not labelled
      }
      g.q_model = model.contact == ContactType::kSoft ? g.q_soft : g.q;
      g.force_closure = g.q_model > 0.0;
      if (jaw_scene) {
        g.jaw = true;
        g.pose = *c.pose;
        g.collision_free = jaw_scene->LineClear(g.contacts[0].p, g.contacts[1].p) &&
                           !jaw_scene->FingersCollide(g.pose);
      }
      // The robust draws decide only whether a grasp in force closure and free is a positive;
      // a negative's are drawn once it is chosen (from its own stream: the same scores).
      g.pfc = g.q_mean = g.q_p05 = kNaN;
      if (data.robust.samples > 0 && g.force_closure && g.collision_free) robust(&g);
      g.positive = g.force_closure && g.collision_free &&
                   (data.robust.samples == 0 || g.pfc >= data.min_pfc);
      scored[from + k] = std::move(g);
    });
    if (stop.load()) return {};

    // The choice: positives by falling Q (then candidate order) up to their share, then
    // negatives in candidate order up to the rest, then more positives; each skipped when closer
    // than min_distance to one chosen.
    std::vector<int> positives, negatives;
    for (int i = 0; i < static_cast<int>(scored.size()); ++i) {
      if (scored[i]) (scored[i]->positive ? positives : negatives).push_back(i);
    }
    std::stable_sort(positives.begin(), positives.end(),
                     [&](int a, int b) { return scored[a]->q_model > scored[b]->q_model; });
    std::vector<int> chosen;
    long duplicates = 0;
    auto too_close = [&](int i) {
      for (const int j : chosen) {
        const GraspLabel &a = *scored[i], &b = *scored[j];
        const double d = run.jaw ? JawPoseDistance(a.pose.pose, b.pose.pose, out.distance_scale)
                                 : ContactDistance(a.contacts, b.contacts);
        if (d < out.min_distance) return true;
      }
      return false;
    };
    std::size_t p = 0, n = 0;
    long chosen_positives = 0, chosen_negatives = 0;
    auto take = [&](const std::vector<int>& list, std::size_t* at, long limit, long* count) {
      while (*at < list.size() && static_cast<long>(chosen.size()) < wanted && *count < limit) {
        const int i = list[(*at)++];
        if (too_close(i)) {
          ++duplicates;
        } else {
          chosen.push_back(i);
          ++*count;
        }
      }
    };
    take(positives, &p, target_positives, &chosen_positives);
    take(negatives, &n, wanted, &chosen_negatives);
    take(positives, &p, wanted, &chosen_positives);
    // Done when both shares are met, when a round added to neither, or after kMaxRounds.
    const bool full = chosen_positives >= target_positives && chosen_negatives >= target_negatives;
    const bool stalled = chosen_positives == last_positives && chosen_negatives == last_negatives;
    last_positives = chosen_positives, last_negatives = chosen_negatives;
    if (full || stalled || round + 1 >= kMaxRounds || timed_out.load()) {
      if (timed_out.load()) out.termination = "time_limit";
      std::stable_sort(chosen.begin(), chosen.end(), [&](int a, int b) {
        if (scored[a]->positive != scored[b]->positive) return scored[a]->positive;
        return scored[a]->positive && scored[a]->q_model > scored[b]->q_model;
      });
      for (const int i : chosen) out.grasps.push_back(*scored[i]);
      ParallelFor(static_cast<int>(out.grasps.size()), threads, [&](int k) {
        if (data.robust.samples > 0 && std::isnan(out.grasps[k].pfc)) robust(&out.grasps[k]);
      });
      out.candidates = static_cast<long>(
          std::count_if(scored.begin(), scored.end(), [](const auto& g) { return g.has_value(); }));
      out.duplicates = duplicates;
      return out;
    }
  }
}

}  // namespace trigrasp::app
