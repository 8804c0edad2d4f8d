// `trigrasp smooth` (the executable trigrasp-smooth, which `trigrasp smooth` runs): the
// smooth-surface baseline, contacts held on analytic patches and moved by Ipopt.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/command.h"
#include "cli/episodes.h"
#include "cli/flags.h"
#include "cli/plan_common.h"
#include "cli/plan_json.h"
#include "smooth_ipopt/patch.h"
#include "smooth_ipopt/smooth_planner.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/surface_point.h"

namespace trigrasp::cli {
namespace {

using smooth::PatchContact;
using smooth::PatchSet;

constexpr const char* kUsage =
    "usage: trigrasp smooth MESH [--patches FILE] [--assign p1,p2,...] [OPTIONS]\n\n"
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
    "record gives that episode's q, seconds, evaluations and best_restart.\n\n";

// What smooth adds to the planning commands' setup.
struct SmoothSetup {
  std::string patch_path;  // --patches; "" for the file beside the mesh
  smooth::SmoothEpisodeOptions options;
};

nlohmann::json ContactJson(const TriangleMesh& mesh, const PatchSet& patches, const PatchContact& c,
                           const PatchContact& initial) {
  const Contact contact = smooth::PatchContactAt(patches, c);
  nlohmann::json j;
  const SurfacePoint s = ClosestPointOnPatch(mesh, c.patch, contact.p);
  if (s.face != kNoFace) {
    j["face"] = s.face;
    j["bary"] = {s.alpha1, s.alpha2};
  }
  j["p"] = Vec3Json(contact.p);
  j["n"] = Vec3Json(contact.n_out);
  j["patch"] = c.patch;
  j["initial_patch"] = initial.patch;
  j["uv"] = {c.uv[0], c.uv[1]};
  return j;
}

// The record of one episode: the fields of `plan` that apply, each contact with its patch, and
// Ipopt's ending per restart.
nlohmann::json EpisodeJson(const TriangleMesh& mesh, const std::string& mesh_path,
                           const std::string& mesh_hash, const PatchSet& patches,
                           const GraspModel& model, const smooth::SmoothEpisodeOptions& options,
                           const nlohmann::json& settings, const smooth::SmoothEpisodeResult& r) {
  nlohmann::json j;
  j["planner"] = "smooth";
  j["mesh"] = mesh_path;
  j["mesh_hash"] = mesh_hash;  // what `view` checks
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
          ClosestPointOnPatch(mesh, c.patch, smooth::PatchContactAt(patches, c).p);
      if (s.face == kNoFace) break;
      on_mesh.push_back({s.Position(mesh), mesh.face_normals().row(s.face).transpose()});
    }
    if (on_mesh.size() == r.contacts.size()) {
      // Checked against the qhull reference (L1, fast evaluator), as the optimum itself is
      // (smooth_planner.h, overstated_q): these grasps are often degenerate.
      double q = GraspQuality(on_mesh, model, options.solver.metric, options.solver.evaluator).q;
      if (options.solver.metric == Metric::kL1 && options.solver.evaluator == Evaluator::kFast) {
        const double reference = GraspQuality(on_mesh, model, Metric::kL1, Evaluator::kQhull).q;
        if (std::abs(reference - q) > 1e-6 * std::max(1.0, std::abs(q))) {
          j["q_mesh_fast_evaluator_overstated"] = q;
          q = reference;
        }
      }
      j["q_mesh"] = q;
    }
  }
  j["best_restart"] = r.best_restart;
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j["seed"] = options.planner.seed;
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
    if (!std::isnan(s.overstated_q)) rj["fast_evaluator_overstated_q"] = s.overstated_q;
    if (options.solver.record_path) {
      nlohmann::json paths = nlohmann::json::array();
      for (size_t i = 0; i < s.path.size(); ++i) {
        nlohmann::json path = nlohmann::json::array();
        for (const Eigen::Vector3d& p : s.path[i]) path.push_back(Vec3Json(p));
        paths.push_back(path);
      }
      rj["paths"] = paths;
      rj["patches"] = nlohmann::json::array();
      for (const PatchContact& c : s.start) rj["patches"].push_back(c.patch);
    }
    j["restarts"].push_back(rj);
  }
  return j;
}

// "0,3,5,7": the syntax is the command line's; whether they are patches, one per finger, is the
// library's to say.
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

// The flags of smooth's own options.
std::vector<Flag> SmoothFlags(SmoothSetup* setup) {
  SmoothSetup& s = *setup;
  smooth::SmoothOptions& solver = setup->options.solver;
  std::vector<Flag> flags = {
      {"--patches",
       "FILE",
       {},
       "the patch file (default: NAME.patches.json beside MESH)",
       [&s](const Args& a, const std::string& f) { s.patch_path = a.String(f, ""); }},
      {"--assign",
       "p1,p2,...",
       {"assign"},
       "start each finger on this patch (one id per finger)",
       [&s](const Args& a, const std::string& f) {
         s.options.assign = ParseAssign(a.String(f, ""));
       }},
      {"--max-iter",
       "N",
       {"max_iterations"},
       "Ipopt iterations per restart, at least 0 (default 100)",
       [&solver](const Args& a, const std::string& f) {
         solver.max_iterations = a.Int(f, solver.max_iterations);
       }},
      {"--gradient",
       "G",
       {"gradient"},
       "analytic (default): Q's gradient from its nearest facet, one evaluation; fd: central "
       "differences of Q, 4n evaluations",
       [&solver](const Args& a, const std::string& f) {
         const std::string v = a.String(f, "");
         if (v != "analytic" && v != "fd") {
           throw InputError(f + ": expected analytic or fd, got '" + v + "'");
         }
         solver.gradient = v == "fd" ? smooth::SmoothGradient::kFiniteDifference
                                     : smooth::SmoothGradient::kAnalytic;
       }},
      {"--tol",
       "X",
       {"tolerance"},
       "Ipopt's tol, > 0 (default 1e-6; acceptable_tol is 100 times it)",
       [&solver](const Args& a, const std::string& f) {
         solver.tolerance = a.Double(f, solver.tolerance);
       }},
      {"--stall-iter",
       "N",
       {"stall_iterations"},
       "a restart ends once its best Q has risen by at most --stall-tol\n"
       "over N iterations (default " +
           std::to_string(smooth::SmoothOptions().stall_iterations) +
           "; 0: no such rule, only Ipopt's\nown tests and --max-iter)",
       [&solver](const Args& a, const std::string& f) {
         solver.stall_iterations = a.Int(f, solver.stall_iterations);
       }},
      {"--stall-tol",
       "X",
       {"stall_tolerance"},
       "the rise of Q that --stall-iter counts as progress (default " +
           FormatShortest(smooth::SmoothOptions().stall_tolerance) + ")",
       [&solver](const Args& a, const std::string& f) {
         solver.stall_tolerance = a.Double(f, solver.stall_tolerance);
       }},
  };
  return InSection("The patches and Ipopt", std::move(flags));
}

int RunSmooth(const std::vector<std::string>& argv) {
  PlanSetup setup;
  SmoothSetup smooth_setup;
  // smooth's own flags first, in --help too.
  FlagTable flags(SmoothFlags(&smooth_setup));
  flags.Add(PlanFlags(&setup, PlanCommand::kSmooth));
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kUsage << flags.Help() << kPlanHelpFooter;
    return 0;
  }
  if (args.positionals().size() != 1) throw InputError("smooth: expected one MESH (see --help)");
  const std::string mesh_path = args.positionals()[0];

  smooth::SmoothEpisodeOptions& options = smooth_setup.options;
  options.planner = setup.options;
  options.planner.record_curve = false;
  options.solver.metric = options.planner.metric;
  options.solver.evaluator = options.planner.evaluator;
  options.solver.record_path = setup.trace;
  ValidatePlanSetup(setup, flags);
  std::string error;
  flags.Require(options.IsValid(&error), error);

  return flags.Run([&] {
    const std::string patch_path = smooth_setup.patch_path.empty()
                                       ? smooth::DefaultPatchPath(mesh_path)
                                       : smooth_setup.patch_path;
    const PatchSet patches = smooth::LoadPatches(patch_path);
    for (int id : options.assign) patches.IndexOf(id);
    const TriangleMesh mesh = LoadMesh(mesh_path, patches.face_patch);
    if (!patches.face_patch.empty() &&
        static_cast<int>(mesh.patch_ids().size()) != mesh.num_faces()) {
      throw InputError(patch_path + ": \"face_patch\" does not match the faces of " + mesh_path);
    }
    const GraspModel model = MakeGraspModel(mesh, setup);
    const std::string mesh_hash = FileHash(mesh_path);

    nlohmann::json settings = SettingsJson(setup, options.planner);
    settings.erase("threads");
    settings["max_iter"] = options.solver.max_iterations;
    settings["tol"] = options.solver.tolerance;
    settings["stall_iter"] = options.solver.stall_iterations;
    settings["stall_tol"] = options.solver.stall_tolerance;
    settings["fd_step"] = options.solver.fd_step;
    settings["gradient"] = smooth::SmoothGradientName(options.solver.gradient);
    settings["patches"] = patch_path;
    settings["start"] = options.assign.empty() ? "walker" : "assign";
    if (!options.assign.empty()) settings["assign"] = options.assign;

    auto episode = [&](std::uint64_t seed, int threads) {
      smooth::SmoothEpisodeOptions o = options;
      o.planner.seed = seed;
      o.planner.threads = threads;
      return EpisodeJson(mesh, mesh_path, mesh_hash, patches, model, o, settings,
                         smooth::RunSmoothEpisode(mesh, patches, model, o));
    };
    return RunPlanEpisodes(setup, "smooth " + mesh_path, {mesh_path, patch_path}, episode);
  });
}

}  // namespace

}  // namespace trigrasp::cli

int main(int argc, char** argv) {
  return trigrasp::cli::RunCommandMain(trigrasp::cli::RunSmooth, argc, argv);
}
