// `trigrasp plan-cloud` (the executable trigrasp-plan-cloud, which `trigrasp plan-cloud` runs):
// Algorithm 1 on a point cloud with estimated normals, judged on the true surface when a mesh is
// known.
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "cli/mesh_input.h"
#include "cli/plan_common.h"
#include "cli/plan_json.h"
#include "cloud/cloud_normals.h"
#include "cloud/cloud_surface.h"
#include "cloud/point_cloud.h"
#include "cloud/true_contacts.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/planner/planner.h"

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

)";

// The episode's cloud comes from its own stream of the seed; the planner uses streams 0..R.
constexpr std::uint64_t kCloudStream = 0xC10D;

struct CloudSetup {
  std::string cloud_path;  // empty with --from-mesh
  std::string from_mesh;   // --from-mesh
  std::string mesh_path;   // --mesh
  std::optional<MeshInput> mesh;
  bool sampled = false;
  cloud::CloudSampling sampling;
  cloud::NormalOptions normals;
  cloud::CloudSurfaceOptions surface;
  bool cloud_torque = false;
};

// The flags of the cloud's own options.
std::vector<Flag> CloudFlags(CloudSetup* setup) {
  CloudSetup& c = *setup;
  std::vector<Flag> flags = {
      {"--from-mesh",
       "MESH",
       {},
       "sample the cloud from MESH (area-uniform)",
       [&c](const Args& a, const std::string& f) { c.from_mesh = a.String(f, ""); }},
      {"--points",
       "N",
       {"points"},
       "with --from-mesh: points sampled, at least 1 (default 10000)",
       [&c](const Args& a, const std::string& f) {
         c.sampling.points = a.Int(f, c.sampling.points);
       }},
      {"--noise",
       "SIGMA",
       {"noise"},
       "with --from-mesh: Gaussian noise per coordinate, SIGMA in [0, 10] times the mesh's "
       "bounding-box diagonal (default 0)",
       [&c](const Args& a, const std::string& f) {
         c.sampling.noise = a.Double(f, c.sampling.noise);
       }},
      {"--mesh",
       "MESH",
       {},
       "the true surface of a file cloud (for q_true and normal_error)",
       [&c](const Args& a, const std::string& f) { c.mesh_path = a.String(f, ""); }},
      {"--k",
       "K",
       {"k"},
       "neighbours per normal, at least 3 (default 16)",
       [&c](const Args& a, const std::string& f) { c.normals.k = a.Int(f, c.normals.k); }},
      {"--radius",
       "R",
       {"radius"},
       "every point within R (> 0, mesh units) per normal, instead of --k",
       [&c](const Args& a, const std::string& f) {
         c.normals.radius = a.Double(f, c.normals.radius);
       }},
      {"--orient-k",
       "K",
       {"orient_k"},
       "neighbours per point in the orientation graph, at least 1 (default 12)",
       [&c](const Args& a, const std::string& f) {
         c.normals.orient_k = a.Int(f, c.normals.orient_k);
       }},
      {"--step-radius",
       "F",
       {"step_radius"},
       "candidate radius per unit S, as a fraction of D, > 0 (default 0.1)",
       [&c](const Args& a, const std::string& f) {
         c.surface.step_radius = a.Double(f, c.surface.step_radius);
       }},
      {"--cloud-torque",
       "",
       {},
       "torques about the points' centroid even when a mesh is known",
       [&c](const Args&, const std::string&) { c.cloud_torque = true; }},
  };
  return InSection("The cloud", std::move(flags));
}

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
                      const PreparedCloud& pc, const GraspModel& model, const CloudPlanResult& r) {
  const cloud::CloudSurface& surface = *pc.surface;
  nlohmann::json j;
  j["planner"] = "plan-cloud";
  j["cloud"] = cs.sampled ? nlohmann::json(nullptr) : nlohmann::json(cs.cloud_path);
  j["mesh"] = cs.mesh ? nlohmann::json(cs.mesh->path) : nlohmann::json(nullptr);
  if (cs.mesh) j["mesh_hash"] = cs.mesh->hash;  // what `view` checks
  j["points"] = surface.num_elements();
  j["q"] = r.q;
  j["force_closure"] = r.force_closure;
  j["q_belief"] = r.q;

  std::vector<Contact> contacts;
  for (const CloudPoint& s : r.contacts) contacts.push_back(surface.ContactAt(s));
  nlohmann::json cj = nlohmann::json::array();
  std::vector<Contact> truth;
  if (cs.mesh) truth = cloud::TrueContacts(cs.mesh->mesh, contacts);
  for (size_t i = 0; i < contacts.size(); ++i) {
    nlohmann::json c = {{"point", r.contacts[i].index},
                        {"p", Vec3Json(contacts[i].p)},
                        {"n", Vec3Json(contacts[i].n_out)}};
    if (cs.mesh) c["true"] = MeshContactJson(*cs.mesh, ClosestPoint(cs.mesh->mesh, contacts[i].p));
    cj.push_back(c);
  }
  j["contacts"] = cj;
  if (cs.mesh) {
    const GraspModel true_model = MakeGraspModel(cs.mesh->mesh, setup);
    const QualityResult t = GraspQuality(truth, true_model, o.metric, o.evaluator);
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
  j["termination"] = PlanTerminationName(r.termination);
  j["evaluations"] = r.evaluations;
  j["full_evaluations"] = r.full_evaluations;
  j["pruned_evaluations"] = r.pruned_evaluations;
  j["points_visited"] = r.triangles_visited;
  j["points_visited_all"] = r.triangles_visited_all;
  j["seconds"] = r.seconds;
  j["seed"] = o.seed;
  nlohmann::json settings = SettingsJson(setup, o);
  settings["points"] = cs.sampled ? cs.sampling.points : surface.num_elements();
  settings["noise"] = cs.sampling.noise;
  settings["k"] = cs.normals.radius > 0.0 ? nlohmann::json(nullptr) : nlohmann::json(cs.normals.k);
  settings["radius"] =
      cs.normals.radius > 0.0 ? nlohmann::json(cs.normals.radius) : nlohmann::json(nullptr);
  settings["orient_k"] = cs.normals.orient_k;
  settings["step_radius"] = cs.surface.step_radius;
  settings["torque_origin"] = cs.mesh && !cs.cloud_torque ? "mesh" : "cloud";
  settings["torque"] = {{"origin", Vec3Json(model.torque_origin)}, {"scale", model.torque_scale}};
  j["settings"] = settings;
  j["threshold"] = r.threshold;
  j["best_restart"] = r.best_restart;
  if (r.best_restart >= 0) {
    const auto& best = r.restarts[static_cast<size_t>(r.best_restart)];
    j["start_q"] = best.start_q;
    j["restarts"] = RestartsJson(r.restarts, "points_visited");
    if (setup.trace) {
      j["paths"] = PathsJson<CloudPoint>(
          best, [&](const CloudPoint& s) { return surface.ContactAt(s).p; }, "points");
    }
  }
  if (!r.message.empty()) j["message"] = r.message;
  if (o.record_curve) j["curve"] = r.curve;
  return j;
}

int RunPlanCloud(const std::vector<std::string>& argv) {
  PlanSetup setup;
  CloudSetup cs;
  // The cloud's own flags first, in --help too.
  FlagTable flags(CloudFlags(&cs));
  flags.Add(PlanFlags(&setup, PlanCommand::kCloud));
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kHelp << flags.Help() << kPlanHelpFooter;
    return 0;
  }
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
  ValidatePlanSetup(setup, flags);
  std::string error;
  flags.Require(cs.sampling.IsValid(&error), error);
  flags.Require(cs.normals.IsValid(&error), error);
  flags.Require(cs.surface.IsValid(&error), error);

  return flags.Run([&] {
    if (from_mesh) {
      cs.mesh = LoadMeshInput(cs.from_mesh);
    } else {
      cs.cloud_path = args.positionals()[0];
      if (!cs.mesh_path.empty()) cs.mesh = LoadMeshInput(cs.mesh_path);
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

    auto episode = [&](std::uint64_t seed, int threads) {
      PlannerOptions o = setup.options;
      o.seed = seed;
      o.threads = threads;
      if (file_cloud) {
        const CloudPlanResult r = PlanGrasp(*file_cloud->surface, *file_model, o);
        return Record(cs, setup, o, *file_cloud, *file_model, r);
      }
      Rng rng = StreamRng(seed, kCloudStream);
      const cloud::SampledCloud sampled = cloud::SampleCloud(cs.mesh->mesh, cs.sampling, rng);
      const PreparedCloud pc = Prepare(cs, sampled.points, &sampled.true_normals);
      const GraspModel model = model_for(sampled.points);
      const CloudPlanResult r = PlanGrasp(*pc.surface, model, o);
      return Record(cs, setup, o, pc, model, r);
    };
    auto summary = [](const nlohmann::json& record) {
      std::string line = Summary(record);
      if (!record["q_true"].is_null()) {
        line += ", q_true " + std::to_string(record["q_true"].get<double>());
      }
      return line;
    };
    std::vector<std::string> inputs;
    if (!cs.cloud_path.empty()) inputs.push_back(cs.cloud_path);
    if (cs.mesh) inputs.push_back(cs.mesh->path);
    return RunPlanEpisodes(setup, "plan-cloud " + (from_mesh ? cs.mesh->path : cs.cloud_path),
                           inputs, episode, summary);
  });
}

}  // namespace
}  // namespace trigrasp::cli

int main(int argc, char** argv) {
  return trigrasp::cli::RunCommandMain(trigrasp::cli::RunPlanCloud, argc, argv);
}
