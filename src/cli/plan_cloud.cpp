// `trigrasp plan-cloud`: Algorithm 1 on a point cloud with estimated normals, judged on the true
// surface when a mesh is known.
#ifdef TRIGRASP_HAVE_CLOUD

#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/command.h"
#include "cli/episodes.h"
#include "cli/mesh_input.h"
#include "cli/plan_common.h"
#include "pointcloud_pcl/cloud_normals.h"
#include "pointcloud_pcl/cloud_surface.h"
#include "pointcloud_pcl/point_cloud.h"
#include "pointcloud_pcl/true_contacts.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/planner/planner.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kHelp = R"(usage: trigrasp plan-cloud (CLOUD | --from-mesh MESH) [OPTIONS]

Plans an n-finger grasp on a point cloud: Algorithm 1 unchanged, with contacts at cloud points
and, in place of Algorithm 2's six moves in a triangle, the cloud points nearest to six targets
60 degrees apart in the tangent plane at distance r = S * step_radius * D (D the cloud's
bounding-box diagonal), among the neighbours within r (PCL kd-tree). Normals are estimated with
PCL (a plane fit to k nearest neighbours or to a radius) and oriented outward by propagation
along a minimum spanning tree of the neighbour graph from the highest point (Hoppe et al. 1992).

CLOUD is a PCD or PLY file (x, y, z). --from-mesh samples the cloud from a mesh instead, one
cloud per episode (drawn from the episode's seed). When a mesh is known (--from-mesh, or --mesh
for a file cloud), each contact is also moved to the nearest mesh point with the mesh's normal
and Q is evaluated there: q_true, beside the planner's own q_belief; normal_error compares the
estimated normals with the mesh's.

Torques are taken about the mesh's centre of mass, scaled by --torque-scale, when a mesh is
known (so q_belief and q_true differ only by contacts and normals); without a mesh, or with
--cloud-torque, about the centroid of the points, rho the largest distance from it to a point.

Writes the JSON of `trigrasp plan` with contacts [{point, p, n, true}] and points_visited, plus
q_belief, q_true, force_closure_true and normal_error {mean_deg, max_deg, flipped_fraction}.

cloud options:
  --from-mesh MESH     sample the cloud from MESH (area-uniform)
  --points N           points sampled (default 10000)
  --noise SIGMA        Gaussian noise per coordinate, SIGMA times the mesh's bounding-box
                       diagonal (default 0)
  --mesh MESH          the true surface of a file cloud (for q_true and normal_error)
  --k K                neighbours per normal (default 16)
  --radius R           every point within R per normal, instead of --k
  --orient-k K         neighbours per point in the orientation graph (default 12)
  --step-radius F      candidate radius per unit S, as a fraction of D (default 0.1)
  --cloud-torque       torques about the points' centroid even when a mesh is known
)";

// The episode's cloud comes from its own stream of the seed; the planner uses streams 0..R.
constexpr std::uint64_t kCloudStream = 0xC10D;

std::vector<double> Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

struct CloudSetup {
  std::string cloud_path;  // empty with --from-mesh
  std::optional<MeshInput> mesh;
  bool sampled = false;
  int points = 10000;
  double noise = 0.0;
  cloud::NormalOptions normals;
  cloud::CloudSurfaceOptions surface;
  bool cloud_torque = false;
};

// One cloud with its normals and surface, and what the mesh says about it.
struct PreparedCloud {
  std::unique_ptr<cloud::CloudSurface> surface;
  std::optional<cloud::NormalError> normal_error;
};

PreparedCloud Prepare(const CloudSetup& cs, const Eigen::MatrixX3d& P,
                      const Eigen::MatrixX3d* true_normals) {
  const std::string where = cs.sampled ? cs.mesh->path + " (sampled cloud)" : cs.cloud_path;
  try {
    PreparedCloud out;
    Eigen::MatrixX3d N = cloud::EstimateNormals(P, cs.normals);
    if (true_normals != nullptr) {
      out.normal_error = cloud::CompareNormals(N, *true_normals);
    } else if (cs.mesh) {
      Eigen::MatrixX3d T(P.rows(), 3);
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const SurfacePoint s = ClosestPoint(cs.mesh->mesh, P.row(i).transpose());
        T.row(i) = cs.mesh->mesh.face_normals().row(s.face);
      }
      out.normal_error = cloud::CompareNormals(N, T);
    }
    out.surface = std::make_unique<cloud::CloudSurface>(P, std::move(N), cs.surface);
    return out;
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

nlohmann::json Record(const CloudSetup& cs, const PlanSetup& setup, const PlannerOptions& o,
                      const PreparedCloud& pc, const GraspModel& model, const PlanResult& r) {
  const cloud::CloudSurface& surface = *pc.surface;
  nlohmann::json j;
  j["planner"] = "plan-cloud";
  j["cloud"] = cs.sampled ? nlohmann::json(nullptr) : nlohmann::json(cs.cloud_path);
  j["mesh"] = cs.mesh ? nlohmann::json(cs.mesh->path) : nlohmann::json(nullptr);
  j["points"] = surface.num_elements();
  j["q"] = r.q;
  j["force_closure"] = r.force_closure;
  j["q_belief"] = r.q;

  std::vector<Contact> contacts;
  for (const SurfacePoint& s : r.contacts) contacts.push_back(surface.ContactAt(s));
  nlohmann::json cj = nlohmann::json::array();
  std::vector<Contact> truth;
  if (cs.mesh) truth = cloud::TrueContacts(cs.mesh->mesh, contacts);
  for (size_t i = 0; i < contacts.size(); ++i) {
    nlohmann::json c = {
        {"point", r.contacts[i].face}, {"p", Vec(contacts[i].p)}, {"n", Vec(contacts[i].n_out)}};
    if (cs.mesh) {
      c["true"] = MeshContactJson(*cs.mesh, ClosestPoint(cs.mesh->mesh, contacts[i].p));
    }
    cj.push_back(c);
  }
  j["contacts"] = cj;
  if (cs.mesh) {
    const GraspModel true_model = MakeGraspModel(cs.mesh->mesh, setup);
    QualityOptions qo;
    qo.metric = o.metric;
    qo.evaluator = o.evaluator;
    qo.group_size = setup.cone_edges;
    const QualityResult t = EvaluateQuality(ContactWrenches(truth, true_model), qo);
    j["q_true"] = t.q;
    j["force_closure_true"] = t.force_closure;
  } else {
    j["q_true"] = nullptr;
    j["force_closure_true"] = nullptr;
  }
  if (pc.normal_error) {
    j["normal_error"] = {{"mean_deg", pc.normal_error->mean_deg},
                         {"max_deg", pc.normal_error->max_deg},
                         {"flipped_fraction", pc.normal_error->flipped_fraction}};
  } else {
    j["normal_error"] = nullptr;
  }
  j["evaluations"] = r.evaluations;
  j["full_evaluations"] = r.full_evaluations;
  j["pruned_evaluations"] = r.pruned_evaluations;
  j["points_visited"] = r.triangles_visited;
  j["points_visited_all"] = r.triangles_visited_all;
  j["seconds"] = r.seconds;
  j["seed"] = o.seed;
  nlohmann::json settings = SettingsJson(setup, o);
  settings["points"] = cs.sampled ? cs.points : surface.num_elements();
  settings["noise"] = cs.noise;
  settings["k"] = cs.normals.radius > 0.0 ? nlohmann::json(nullptr) : nlohmann::json(cs.normals.k);
  settings["radius"] =
      cs.normals.radius > 0.0 ? nlohmann::json(cs.normals.radius) : nlohmann::json(nullptr);
  settings["orient_k"] = cs.normals.orient_k;
  settings["step_radius"] = cs.surface.step_radius;
  settings["torque_origin"] = cs.mesh && !cs.cloud_torque ? "mesh" : "cloud";
  settings["torque"] = {{"origin", Vec(model.torque_origin)}, {"scale", model.torque_scale}};
  j["settings"] = settings;
  j["threshold"] = r.threshold;
  j["best_restart"] = r.best_restart;
  if (r.best_restart >= 0) {
    const RestartResult& best = r.restarts[static_cast<size_t>(r.best_restart)];
    j["start_q"] = best.start_q;
    nlohmann::json restarts = nlohmann::json::array();
    for (const RestartResult& x : r.restarts) {
      restarts.push_back({{"q", x.q},
                          {"start_q", x.start_q},
                          {"draws", x.draws},
                          {"rounds", x.rounds},
                          {"evaluations", x.evaluations},
                          {"points_visited", x.triangles_visited}});
    }
    j["restarts"] = restarts;
    if (setup.trace) {
      nlohmann::json paths = nlohmann::json::array();
      for (const auto& path : best.paths) {
        nlohmann::json positions = nlohmann::json::array(), ids = nlohmann::json::array();
        for (const SurfacePoint& s : path) {
          positions.push_back(Vec(surface.ContactAt(s).p));
          ids.push_back(s.face);
        }
        paths.push_back({{"positions", positions}, {"points", ids}});
      }
      j["paths"] = paths;
    }
  }
  if (!r.message.empty()) j["message"] = r.message;
  if (o.record_curve) j["curve"] = r.curve;
  return j;
}

int RunPlanCloud(const std::vector<std::string>& argv) {
  std::set<std::string> value_flags = PlanValueFlags();
  value_flags.insert({"--from-mesh", "--points", "--noise", "--mesh", "--k", "--radius",
                      "--orient-k", "--step-radius"});
  std::set<std::string> switches = PlanSwitches();
  switches.insert("--cloud-torque");
  const Args args(argv, value_flags, switches);
  if (args.help()) {
    std::cout << kHelp << "\n" << PlanOptionsHelp(false);
    return 0;
  }
  CloudSetup cs;
  const bool from_mesh = args.Has("--from-mesh");
  if (from_mesh == (args.positionals().size() == 1) || args.positionals().size() > 1) {
    throw InputError(
        "expected one CLOUD argument or --from-mesh MESH (see trigrasp plan-cloud --help)");
  }
  if (from_mesh && args.Has("--mesh")) {
    throw InputError("--mesh: only for a CLOUD file; --from-mesh already gives the mesh");
  }
  if (!from_mesh) {
    for (const char* flag : {"--points", "--noise"}) {
      if (args.Has(flag)) throw InputError(std::string(flag) + ": only with --from-mesh");
    }
  }
  if (args.Has("--k") && args.Has("--radius")) {
    throw InputError("--k and --radius: give one neighbourhood, not both");
  }
  cs.sampled = from_mesh;
  cs.points = args.Int("--points", cs.points);
  if (cs.points < 1)
    throw InputError("--points: must be at least 1, got '" + *args.Value("--points") + "'");
  cs.noise = args.Double("--noise", cs.noise);
  if (!(cs.noise >= 0.0))
    throw InputError("--noise: must be non-negative, got '" + *args.Value("--noise") + "'");
  cs.normals.k = args.Int("--k", cs.normals.k);
  cs.normals.radius = args.Double("--radius", cs.normals.radius);
  if (args.Has("--radius") && !(cs.normals.radius > 0.0)) {
    throw InputError("--radius: must be positive, got '" + *args.Value("--radius") + "'");
  }
  cs.normals.orient_k = args.Int("--orient-k", cs.normals.orient_k);
  cs.surface.step_radius = args.Double("--step-radius", cs.surface.step_radius);
  cs.cloud_torque = args.Has("--cloud-torque");
  std::string error;
  if (!cs.normals.IsValid(&error) || !cs.surface.IsValid(&error)) throw InputError(error);

  const PlanSetup setup = ParsePlanSetup(args);
  if (from_mesh) {
    cs.mesh = LoadMeshInput(*args.Value("--from-mesh"));
  } else {
    cs.cloud_path = args.positionals()[0];
    if (args.Has("--mesh")) cs.mesh = LoadMeshInput(*args.Value("--mesh"));
  }

  // A file cloud is read and prepared once; a sampled one is drawn per episode.
  std::optional<PreparedCloud> file_cloud;
  std::optional<GraspModel> file_model;
  auto model_for = [&](const Eigen::MatrixX3d& P) {
    return cs.mesh && !cs.cloud_torque ? MakeGraspModel(cs.mesh->mesh, setup)
                                       : MakeGraspModel(P, setup);
  };
  if (!from_mesh) {
    const Eigen::MatrixX3d P = cloud::LoadPointCloud(cs.cloud_path);
    file_cloud = Prepare(cs, P, nullptr);
    file_model = model_for(P);
  }

  auto run = [&](std::uint64_t seed, const PlannerOptions& options) {
    PlannerOptions o = options;
    o.seed = seed;
    if (file_cloud) {
      const PlanResult r = PlanGrasp(*file_cloud->surface, *file_model, o);
      return Record(cs, setup, o, *file_cloud, *file_model, r);
    }
    Rng rng = StreamRng(seed, kCloudStream);
    const cloud::SampledCloud sampled =
        cloud::SampleCloud(cs.mesh->mesh, {cs.points, cs.noise}, rng);
    const PreparedCloud pc = Prepare(cs, sampled.points, &sampled.true_normals);
    const GraspModel model = model_for(sampled.points);
    const PlanResult r = PlanGrasp(*pc.surface, model, o);
    return Record(cs, setup, o, pc, model, r);
  };

  if (setup.episodes > 0) {
    PlannerOptions per_episode = setup.options;
    per_episode.threads = 1;  // the batch spreads episodes over the threads instead
    EpisodeBatch batch;
    batch.out_path = args.String("--out", "");
    batch.episodes = setup.episodes;
    batch.first_seed = setup.options.seed;
    batch.threads = setup.options.threads;
    batch.label = "plan-cloud " + (from_mesh ? cs.mesh->path : cs.cloud_path);
    return RunEpisodes(batch, [&](std::uint64_t seed) { return run(seed, per_episode); });
  }
  const nlohmann::json record = run(setup.options.seed, setup.options);
  WriteOutput(args.String("--out", ""), record.dump(2) + "\n");
  std::string line = Summary(record);
  if (!record["q_true"].is_null())
    line += ", q_true " + std::to_string(record["q_true"].get<double>());
  std::cerr << line << "\n";
  return 0;
}

}  // namespace

TRIGRASP_COMMAND(plan_cloud, "plan-cloud",
                 "plan a grasp on a point cloud (PCL normals), judged on the true mesh",
                 RunPlanCloud);

}  // namespace trigrasp::cli

#endif  // TRIGRASP_HAVE_CLOUD
