// `trigrasp smooth`: the smooth-surface baseline (contacts held on analytic patches, Ipopt).
#ifdef TRIGRASP_HAVE_SMOOTH

#include <cstdint>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/command.h"
#include "cli/episodes.h"
#include "cli/plan_common.h"
#include "smooth_ipopt/patch.h"
#include "smooth_ipopt/smooth_planner.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/surface_point.h"

namespace trigrasp::cli {
namespace {

using smooth::PatchContact;
using smooth::PatchSet;

constexpr const char* kUsage =
    "usage: trigrasp smooth MESH [--patches FILE] [--assign p1,p2,...] [--max-iter N] [--tol X]\n"
    "         [the options of trigrasp plan]\n\n"
    "The smooth-surface baseline: each contact stays on one analytic patch (plane polygon,\n"
    "cylinder, sphere, Bezier patch) and Ipopt maximises Q over the patch parameters. Without\n"
    "--assign, restart r starts from the walker's restart start (the random grasp that passed\n"
    "Thr in `trigrasp plan` with the same options and seed), each contact projected onto its\n"
    "face's patch; with --assign, from random points of the given patches (one id per finger).\n"
    "--patches defaults to NAME.patches.json beside MESH. Writes the grasp as JSON (the fields\n"
    "of `plan`, each contact with patch and initial_patch, and Ipopt's status and iterations per\n"
    "restart); --trace adds every contact's position at each Ipopt iterate of every restart.\n"
    "With --episodes N, seeds S .. S+N-1 go to the JSON Lines file --out (resumable). The\n"
    "walker's options (K, restarts, convergence, step, torque scale, ...) are those of `plan`,\n"
    "so an episode pairs with `trigrasp plan` of the same options and seed; \"walker\" in the\n"
    "record gives that episode's q, seconds, evaluations and best_restart.\n\n"
    "smooth options:\n"
    "  --patches FILE       the patch file (default: NAME.patches.json beside MESH)\n"
    "  --assign p1,p2,...   start each finger on this patch (one id per finger)\n"
    "  --max-iter N         Ipopt iterations per restart (default 100)\n"
    "  --tol X              Ipopt's tol (default 1e-6; acceptable_tol is 100 times it)\n\n";

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The mesh face of the contact's patch nearest to its point, with its coordinates.
SurfacePoint NearestFaceOnPatch(const TriangleMesh& mesh, int patch, const Eigen::Vector3d& p) {
  SurfacePoint best;
  double best_d = std::numeric_limits<double>::infinity();
  const std::vector<int>& ids = mesh.patch_ids();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (!ids.empty() && ids[f] != patch) continue;
    const SurfacePoint s = ProjectToFace(mesh, f, p);
    const double d = (s.Position(mesh) - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = s;
    }
  }
  return best;
}

nlohmann::json ContactJson(const TriangleMesh& mesh, const PatchSet& patches, const PatchContact& c,
                           const PatchContact& initial) {
  const Contact contact = smooth::PatchContactAt(patches, c);
  nlohmann::json j;
  const SurfacePoint s = NearestFaceOnPatch(mesh, c.patch, contact.p);
  if (s.face != kNoFace) {
    j["face"] = s.face;
    j["bary"] = {s.alpha1, s.alpha2};
  }
  j["p"] = Vec(contact.p);
  j["n"] = Vec(contact.n_out);
  j["patch"] = c.patch;
  j["initial_patch"] = initial.patch;
  j["uv"] = {c.uv[0], c.uv[1]};
  return j;
}

std::vector<int> ParseAssign(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      const int id = std::stoi(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      out.push_back(id);
    } catch (const std::exception&) {
      throw InputError("--assign: expected patch ids like 0,3,5,7, got '" + text + "'");
    }
  }
  if (out.empty())
    throw InputError("--assign: expected patch ids like 0,3,5,7, got '" + text + "'");
  return out;
}

int RunSmooth(const std::vector<std::string>& argv) {
  std::set<std::string> value_flags = PlanValueFlags();
  value_flags.insert({"--patches", "--assign", "--max-iter", "--tol"});
  const Args args(argv, value_flags, {"--trace", "--no-prune", "--help"});
  if (args.help()) {
    std::cout << kUsage << PlanOptionsHelp(false);
    return 0;
  }
  if (args.positionals().size() != 1) throw InputError("smooth: expected one MESH (see --help)");
  const std::string mesh_path = args.positionals()[0];
  const std::string patch_path = args.String("--patches", smooth::DefaultPatchPath(mesh_path));
  const PatchSet patches = smooth::LoadPatches(patch_path);
  const TriangleMesh mesh = LoadMesh(mesh_path, patches.face_patch);
  if (!patches.face_patch.empty() &&
      static_cast<int>(mesh.patch_ids().size()) != mesh.num_faces()) {
    throw InputError(patch_path + ": \"face_patch\" does not match the faces of " + mesh_path);
  }

  const PlanSetup setup = ParsePlanSetup(args);
  smooth::SmoothEpisodeOptions options;
  options.planner = setup.options;
  options.planner.record_curve = false;
  options.solver.metric = options.planner.metric;
  options.solver.evaluator = options.planner.evaluator;
  options.solver.max_iterations = args.Int("--max-iter", options.solver.max_iterations);
  options.solver.tolerance = args.Double("--tol", options.solver.tolerance);
  options.solver.record_path = args.Has("--trace");
  if (args.Has("--assign")) options.assign = ParseAssign(*args.Value("--assign"));
  const GraspModel model = MakeGraspModel(mesh, setup);
  std::string error;
  if (!model.IsValid(&error)) throw InputError(error);
  if (!options.planner.IsValid(&error)) throw InputError(error);
  if (!options.solver.IsValid(&error)) throw InputError(error);
  for (int id : options.assign) patches.IndexOf(id);
  if (!options.assign.empty() &&
      static_cast<int>(options.assign.size()) != options.planner.fingers) {
    throw InputError("--assign: " + std::to_string(options.assign.size()) + " patches for " +
                     std::to_string(options.planner.fingers) + " fingers");
  }

  nlohmann::json settings = SettingsJson(setup, options.planner);
  settings.erase("threads");
  settings["max_iter"] = options.solver.max_iterations;
  settings["tol"] = options.solver.tolerance;
  settings["fd_step"] = options.solver.fd_step;
  settings["patches"] = patch_path;
  settings["start"] = options.assign.empty() ? "walker" : "assign";
  if (!options.assign.empty()) settings["assign"] = options.assign;

  auto episode = [&](std::uint64_t seed, int threads) {
    smooth::SmoothEpisodeOptions o = options;
    o.planner.seed = seed;
    o.planner.threads = threads;
    const smooth::SmoothEpisodeResult r = smooth::RunSmoothEpisode(mesh, patches, model, o);
    nlohmann::json j;
    j["planner"] = "smooth";
    j["mesh"] = mesh_path;
    j["q"] = r.q;
    j["force_closure"] = r.force_closure;
    j["contacts"] = nlohmann::json::array();
    for (size_t i = 0; i < r.contacts.size(); ++i) {
      j["contacts"].push_back(ContactJson(mesh, patches, r.contacts[i], r.initial[i]));
    }
    // The same grasp on the mesh the walker plans on: each contact at the nearest point of its
    // patch's faces, with that face's normal (equal to q where the patches are the faces).
    if (!r.contacts.empty()) {
      std::vector<Contact> on_mesh;
      for (const PatchContact& c : r.contacts) {
        const SurfacePoint s =
            NearestFaceOnPatch(mesh, c.patch, smooth::PatchContactAt(patches, c).p);
        if (s.face == kNoFace) break;
        on_mesh.push_back({s.Position(mesh), mesh.face_normals().row(s.face).transpose()});
      }
      if (on_mesh.size() == r.contacts.size()) {
        QualityOptions qo;
        qo.metric = options.solver.metric;
        qo.evaluator = options.solver.evaluator;
        qo.group_size = model.cone_edges;
        j["q_mesh"] = EvaluateQuality(ContactWrenches(on_mesh, model), qo).q;
      }
    }
    j["best_restart"] = r.best_restart;
    j["evaluations"] = r.evaluations;
    j["seconds"] = r.seconds;
    j["seed"] = seed;
    j["settings"] = settings;
    if (r.has_walker) {
      j["walker"] = {{"q", r.walker_q},
                     {"seconds", r.walker_seconds},
                     {"evaluations", r.walker_evaluations},
                     {"best_restart", r.walker_best_restart}};
      j["max_projection_distance"] = r.max_projection_distance;
    }
    j["restarts"] = nlohmann::json::array();
    for (const smooth::SmoothSolveResult& s : r.restarts) {
      nlohmann::json rj = {{"status", smooth::SolveStatusName(s.status)},
                           {"ipopt_status", s.ipopt_status},
                           {"iterations", s.iterations},
                           {"evaluations", s.evaluations},
                           {"start_q", s.start_q},
                           {"q", s.q},
                           {"seconds", s.seconds}};
      if (options.solver.record_path) {
        nlohmann::json paths = nlohmann::json::array();
        for (size_t i = 0; i < s.path.size(); ++i) {
          nlohmann::json path = nlohmann::json::array();
          for (const Eigen::Vector3d& p : s.path[i]) path.push_back(Vec(p));
          paths.push_back(path);
        }
        rj["paths"] = paths;
        rj["patches"] = nlohmann::json::array();
        for (const PatchContact& c : s.start) rj["patches"].push_back(c.patch);
      }
      j["restarts"].push_back(rj);
    }
    return j;
  };

  if (args.Has("--episodes")) {
    EpisodeBatch batch;
    batch.episodes = args.Long("--episodes", 1);
    if (batch.episodes < 1) throw InputError("--episodes: expected at least 1");
    batch.out_path = args.String("--out", "");
    batch.first_seed = setup.options.seed;
    batch.threads = setup.options.threads;
    batch.label = "smooth " + mesh_path;
    return RunEpisodes(batch, [&](std::uint64_t seed) { return episode(seed, 1); });
  }
  const nlohmann::json j = episode(setup.options.seed, setup.options.threads);
  WriteOutput(args.String("--out", ""), j.dump(2) + "\n");
  return 0;
}

}  // namespace

TRIGRASP_COMMAND(smooth, "smooth", "the smooth-surface baseline: contacts held on patches (Ipopt)",
                 RunSmooth);

}  // namespace trigrasp::cli

#endif  // TRIGRASP_HAVE_SMOOTH
