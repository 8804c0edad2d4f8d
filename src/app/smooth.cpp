#include "app/smooth.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "app/files.h"
#include "app/records.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/surface_point.h"

namespace trigrasp::app {
namespace {

using smooth::PatchContact;
using smooth::PatchSet;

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
nlohmann::json EpisodeJson(const MeshInput& input, const PatchSet& patches, const GraspModel& model,
                           const smooth::SmoothEpisodeOptions& options,
                           const nlohmann::json& settings, const smooth::SmoothEpisodeResult& r) {
  const TriangleMesh& mesh = input.mesh;
  nlohmann::json j;
  j["planner"] = "smooth";
  j["mesh"] = input.path;
  j["mesh_hash"] = input.hash;  // what `view` checks
  j["mesh_input"] = MeshInputJson(input);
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
      throw InputError("expected patch ids like 0,3,5,7, got '" + text + "'");
    }
  }
  if (out.empty()) throw InputError("expected patch ids like 0,3,5,7, got '" + text + "'");
  return out;
}

// The smooth baseline's own options: the patches, the starts and Ipopt.
OptionGroup<SmoothSetup> SmoothGroup() {
  using T = SmoothSetup;
  OptionGroup<T> g;
  g.check_name = "smooth";
  // The walker's options are the planner's to check (PlannerOptions::IsValid); Ipopt's and the
  // starts' are checked here once those pass.
  g.is_valid = [](const T& s, std::string* error) {
    if (!s.episode.planner.IsValid(nullptr)) return true;
    return s.episode.IsValid(error);
  };
  const std::string section = "The patches and Ipopt";
  auto option = [&](const char* name, const char* flag, OptionType type, const char* metavar,
                    const std::string& help) {
    return MakeOption(name, flag, type, metavar, help, section);
  };
  g.options.push_back({option("patches", "--patches", OptionType::kText, "FILE",
                              "the patch file (default: NAME.patches.json beside MESH)"),
                       [](const OptionValue& v, T* s) { s->patches = std::get<std::string>(v); }});
  g.options.push_back({option("assign", "--assign", OptionType::kIndexList, "p1,p2,...",
                              "start each finger on this patch (one id per finger)"),
                       [](const OptionValue& v, T* s) {
                         s->episode.assign = ParseAssign(std::get<std::string>(v));
                       }});
  g.options.push_back(
      {option("max_iter", "--max-iter", OptionType::kInteger, "N",
              "Ipopt iterations per restart, at least 0 (default 100)"),
       [](const OptionValue& v, T* s) {
         s->episode.solver.max_iterations = static_cast<int>(std::get<long long>(v));
       },
       [](const T& s) {
         return OptionValue(static_cast<long long>(s.episode.solver.max_iterations));
       }});
  Option gradient = option("gradient", "--gradient", OptionType::kChoice, "G",
                           "analytic (default): Q's gradient from its nearest facet, one "
                           "evaluation; fd: central differences of Q, 4n evaluations");
  gradient.choices = {"analytic", "fd"};
  g.options.push_back(
      {gradient,
       [](const OptionValue& v, T* s) {
         s->episode.solver.gradient = Choose(v, {"analytic", "fd"}) == "fd"
                                          ? smooth::SmoothGradient::kFiniteDifference
                                          : smooth::SmoothGradient::kAnalytic;
       },
       [](const T& s) {
         return OptionValue(std::string(smooth::SmoothGradientName(s.episode.solver.gradient)));
       }});
  g.options.push_back(
      {option("tol", "--tol", OptionType::kNumber, "X",
              "Ipopt's tol, > 0 (default 1e-6; acceptable_tol is 100 times it)"),
       [](const OptionValue& v, T* s) { s->episode.solver.tolerance = std::get<double>(v); },
       [](const T& s) { return OptionValue(s.episode.solver.tolerance); }});
  const std::string stall_iter_help =
      "a restart ends once its best Q has risen by at most --stall-tol\nover N iterations "
      "(default " +
      std::to_string(smooth::SmoothOptions().stall_iterations) +
      "; 0: no such rule, only Ipopt's\nown tests and --max-iter)";
  const std::string stall_tol_help =
      "the rise of Q that --stall-iter counts as progress (default " +
      FormatShortest(smooth::SmoothOptions().stall_tolerance) + ")";
  g.options.push_back(
      {option("stall_iter", "--stall-iter", OptionType::kInteger, "N", stall_iter_help),
       [](const OptionValue& v, T* s) {
         s->episode.solver.stall_iterations = static_cast<int>(std::get<long long>(v));
       },
       [](const T& s) {
         return OptionValue(static_cast<long long>(s.episode.solver.stall_iterations));
       }});
  g.options.push_back(
      {option("stall_tol", "--stall-tol", OptionType::kNumber, "X", stall_tol_help),
       [](const OptionValue& v, T* s) { s->episode.solver.stall_tolerance = std::get<double>(v); },
       [](const T& s) { return OptionValue(s.episode.solver.stall_tolerance); }});
  return g;
}

// The mesh with the patch file's face ids, scaled to metres.
MeshInput LoadPatchedMesh(const std::string& mesh_path, const PatchSet& patches,
                          const std::string& patch_path, const MeshInputOptions& options) {
  MeshInput input = LoadMeshWithPatchIds(mesh_path, patches.face_patch, options);
  if (!patches.face_patch.empty() &&
      static_cast<int>(input.mesh.patch_ids().size()) != input.mesh.num_faces()) {
    throw InputError(patch_path + ": \"face_patch\" does not match the faces of " + mesh_path);
  }
  return input;
}

// The patches, each id of `assign` checked to be one of them, scaled to metres like the mesh.
PatchSet LoadAssignedPatches(const std::string& patch_path, const std::vector<int>& assign,
                             const MeshInputOptions& options) {
  PatchSet patches = smooth::LoadPatches(patch_path);
  for (int id : assign) patches.IndexOf(id);
  // Its lengths are in the mesh file's unit; a file that names another one is not this reading.
  if (!patches.units.empty() && patches.units != options.units) {
    throw InputError(patch_path + ": its lengths are in " + patches.units +
                     " (\"units\"), the mesh is read in " + options.units + " (--units)");
  }
  if (options.units != "m") smooth::ScalePatches(MetresPerUnit(options.units), &patches);
  return patches;
}

}  // namespace

OptionTable SmoothTable(SmoothSetup* setup) {
  OptionTable table;
  // smooth's own options first, in --help too.
  table.Add(SmoothGroup(), setup);
  table.Add(MeshInputGroup(), &setup->mesh);
  table.Add(GraspModelGroup().Without({"contact", "torsion"}), &setup->model);
  table.Add(PlannerGroup().Without({"max_span"}), &setup->episode.planner);
  table.Add(PaperGroup(), &setup->episode.planner);
  OptionGroup<OutputOptions> output = OutputGroup().Without({"min_mu", "curve", "curve_steps"});
  output["trace"].option.help =
      "add every contact's position at each Ipopt iterate of every restart";
  output["trace"].option.doc = "";
  table.Add(std::move(output), &setup->output);
  return table;
}

SmoothEpisodes::SmoothEpisodes(const std::string& mesh_path, const SmoothSetup& setup)
    : mesh_path_(mesh_path),
      setup_(setup),
      options_(setup.episode),
      patch_path_(setup.patches.empty() ? smooth::DefaultPatchPath(mesh_path) : setup.patches),
      patches_(LoadAssignedPatches(patch_path_, setup.episode.assign, setup.mesh)),
      input_(LoadPatchedMesh(mesh_path, patches_, patch_path_, setup.mesh)),
      model_(MakeGraspModel(input_.mesh, setup.model)) {
  options_.planner.metric = setup.model.metric;
  options_.planner.record_curve = false;
  options_.solver.metric = setup.model.metric;
  options_.solver.evaluator = options_.planner.evaluator;
  options_.solver.record_path = setup.output.trace;
  settings_ = SettingsJson(setup.model, options_.planner, setup.output);
  AddMeshSettings(setup.mesh, &settings_);
  settings_.erase("threads");
  settings_["max_iter"] = options_.solver.max_iterations;
  settings_["tol"] = options_.solver.tolerance;
  settings_["stall_iter"] = options_.solver.stall_iterations;
  settings_["stall_tol"] = options_.solver.stall_tolerance;
  settings_["fd_step"] = options_.solver.fd_step;
  settings_["gradient"] = smooth::SmoothGradientName(options_.solver.gradient);
  settings_["patches"] = patch_path_;
  settings_["start"] = options_.assign.empty() ? "walker" : "assign";
  if (!options_.assign.empty()) settings_["assign"] = options_.assign;
}

nlohmann::json SmoothEpisodes::Run(std::uint64_t seed, int threads) const {
  smooth::SmoothEpisodeOptions o = options_;
  o.planner.seed = seed;
  o.planner.threads = threads;
  return EpisodeJson(input_, patches_, model_, o, settings_,
                     smooth::RunSmoothEpisode(input_.mesh, patches_, model_, o));
}

}  // namespace trigrasp::app
