#include "app/cloud.h"

#include <utility>

#include "app/records.h"
#include "cloud/true_contacts.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/random.h"

namespace trigrasp::app {
namespace {

// The episode's cloud comes from its own stream of the seed; the planner uses streams 0..R.
constexpr std::uint64_t kCloudStream = 0xC10D;

// The cloud's own options.
OptionGroup<CloudOptions> CloudGroup() {
  using T = CloudOptions;
  OptionGroup<T> g;
  g.check_name = "cloud";
  g.is_valid = [](const T& c, std::string* error) {
    return c.sampling.IsValid(error) && c.normals.IsValid(error) && c.surface.IsValid(error);
  };
  auto option = [](const char* name, const char* flag, OptionType type, const char* metavar,
                   const char* help) {
    return MakeOption(name, flag, type, metavar, help, "The cloud");
  };
  auto text = [](const OptionValue& v) { return std::get<std::string>(v); };
  auto integer = [](const OptionValue& v) { return static_cast<int>(std::get<long long>(v)); };
  g.options.push_back({option("from_mesh", "--from-mesh", OptionType::kText, "MESH",
                              "sample the cloud from MESH (area-uniform)"),
                       [text](const OptionValue& v, T* c) { c->from_mesh = text(v); }});
  g.options.push_back(
      {option("points", "--points", OptionType::kInteger, "N",
              "with --from-mesh: points sampled, at least 1 (default 10000)"),
       [integer](const OptionValue& v, T* c) { c->sampling.points = integer(v); },
       [](const T& c) { return OptionValue(static_cast<long long>(c.sampling.points)); }});
  g.options.push_back(
      {option("noise", "--noise", OptionType::kNumber, "SIGMA",
              "with --from-mesh: Gaussian noise per coordinate, SIGMA in [0, 10] times the "
              "mesh's bounding-box diagonal (default 0)"),
       [](const OptionValue& v, T* c) { c->sampling.noise = std::get<double>(v); },
       [](const T& c) { return OptionValue(c.sampling.noise); }});
  g.options.push_back({option("mesh", "--mesh", OptionType::kText, "MESH",
                              "the true surface of a file cloud (for q_true and normal_error)"),
                       [text](const OptionValue& v, T* c) { c->mesh = text(v); }});
  g.options.push_back(
      {option("k", "--k", OptionType::kInteger, "K",
              "neighbours per normal, at least 3 (default 16)"),
       [integer](const OptionValue& v, T* c) { c->normals.k = integer(v); },
       [](const T& c) { return OptionValue(static_cast<long long>(c.normals.k)); }});
  g.options.push_back(
      {option("radius", "--radius", OptionType::kNumber, "R",
              "every point within R (> 0, metres) per normal, instead of --k"),
       [](const OptionValue& v, T* c) { c->normals.radius = std::get<double>(v); }});
  g.options.push_back(
      {option("orient_k", "--orient-k", OptionType::kInteger, "K",
              "neighbours per point in the orientation graph, at least 1 (default 12)"),
       [integer](const OptionValue& v, T* c) { c->normals.orient_k = integer(v); },
       [](const T& c) { return OptionValue(static_cast<long long>(c.normals.orient_k)); }});
  g.options.push_back(
      {option("step_radius", "--step-radius", OptionType::kNumber, "F",
              "candidate radius per unit S, as a fraction of D, > 0 (default 0.1)"),
       [](const OptionValue& v, T* c) { c->surface.step_radius = std::get<double>(v); },
       [](const T& c) { return OptionValue(c.surface.step_radius); }});
  g.options.push_back({option("cloud_torque", "--cloud-torque", OptionType::kSwitch, "",
                              "torques about the points' centroid even when a mesh is known"),
                       [](const OptionValue& v, T* c) { c->cloud_torque = std::get<bool>(v); },
                       [](const T& c) { return OptionValue(c.cloud_torque); }});
  return g;
}

}  // namespace

OptionTable CloudTable(CloudSetup* setup) {
  OptionTable table;
  // The cloud's own options first, in --help too.
  table.Add(CloudGroup(), &setup->cloud);
  OptionGroup<MeshInputOptions> input = MeshInputGroup();
  input["units"].option.help =
      "the unit of the cloud file's and the meshes' coordinates, m, cm, mm or in (default m): "
      "they are scaled to metres as they are read, and every length of the result and of the "
      "options is in metres";
  input["strict"].option.help = "refuse instead of repair the meshes (as `trigrasp info --strict`)";
  table.Add(std::move(input), &setup->input);
  table.Add(GraspModelGroup(), &setup->model);
  table.Add(PlannerGroup().Without({"max_span"}), &setup->planner);
  table.Add(PaperGroup(), &setup->planner);
  table.Add(OutputGroup().Without({"min_mu"}), &setup->output);
  return table;
}

CloudEpisodes::CloudEpisodes(const CloudSetup& setup, const std::string& cloud_path)
    : setup_(setup), cloud_path_(cloud_path) {
  const CloudOptions& cs = setup.cloud;
  if (!cs.from_mesh.empty()) {
    mesh_ = LoadMeshInput(cs.from_mesh, "", setup.input);
  } else if (!cs.mesh.empty()) {
    mesh_ = LoadMeshInput(cs.mesh, "", setup.input);
  }
  // A file cloud is read and prepared once; a sampled one is drawn per episode.
  if (cs.from_mesh.empty()) {
    const Eigen::MatrixX3d P =
        cloud::LoadPointCloud(cloud_path_) * MetresPerUnit(setup.input.units);
    file_cloud_ = Prepare(P, nullptr);
    file_model_ = ModelFor(P);
  }
}

GraspModel CloudEpisodes::ModelFor(const Eigen::MatrixX3d& points) const {
  return mesh_ && !setup_.cloud.cloud_torque ? MakeGraspModel(mesh_->mesh, setup_.model)
                                             : MakeGraspModel(points, setup_.model);
}

nlohmann::json CloudEpisodes::Run(std::uint64_t seed, int threads) const {
  const PlannerOptions o =
      EpisodeOptions(setup_.planner, setup_.model, setup_.output, seed, threads);
  if (file_cloud_) {
    const CloudPlanResult r = PlanGrasp(*file_cloud_->surface, *file_model_, o);
    return Record(o, *file_cloud_, *file_model_, r);
  }
  Rng rng = StreamRng(seed, kCloudStream);
  const cloud::SampledCloud sampled = cloud::SampleCloud(mesh_->mesh, setup_.cloud.sampling, rng);
  const PreparedCloud pc = Prepare(sampled.points, &sampled.true_normals);
  const GraspModel model = ModelFor(sampled.points);
  const CloudPlanResult r = PlanGrasp(*pc.surface, model, o);
  return Record(o, pc, model, r);
}

std::vector<std::string> CloudEpisodes::inputs() const {
  std::vector<std::string> inputs;
  if (!cloud_path_.empty()) inputs.push_back(cloud_path_);
  if (mesh_) inputs.push_back(mesh_->path);
  return inputs;
}

std::string CloudEpisodes::label() const {
  return "plan-cloud " + (setup_.cloud.from_mesh.empty() ? cloud_path_ : mesh_->path);
}

std::string CloudSummary(const nlohmann::json& record) {
  std::string line = Summary(record);
  if (!record["q_true"].is_null()) {
    line += ", q_true " + std::to_string(record["q_true"].get<double>());
  }
  return line;
}

PreparedCloud CloudEpisodes::Prepare(const Eigen::MatrixX3d& P,
                                     const Eigen::MatrixX3d* true_normals) const {
  const CloudOptions& cs = setup_.cloud;
  const std::string where = !cs.from_mesh.empty() ? mesh_->path + " (sampled cloud)" : cloud_path_;
  try {
    PreparedCloud out;
    Eigen::MatrixX3d N = cloud::EstimateNormals(P, cs.normals);
    if (true_normals != nullptr) {
      out.normal_error = cloud::CompareNormals(N, *true_normals);
    } else if (mesh_) {
      Eigen::MatrixX3d T(P.rows(), 3);
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const SurfacePoint s = ClosestPoint(mesh_->mesh, P.row(i).transpose());
        T.row(i) = mesh_->mesh.face_normals().row(s.face);
      }
      out.normal_error = cloud::CompareNormals(N, T);
    }
    out.surface = std::make_unique<cloud::CloudSurface>(P, std::move(N), cs.surface);
    return out;
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

nlohmann::json CloudEpisodes::Record(const PlannerOptions& o, const PreparedCloud& pc,
                                     const GraspModel& model, const CloudPlanResult& r) const {
  const CloudOptions& cs = setup_.cloud;
  const bool sampled = !cs.from_mesh.empty();
  const cloud::CloudSurface& surface = *pc.surface;
  nlohmann::json j;
  j["planner"] = "plan-cloud";
  j["cloud"] = sampled ? nlohmann::json(nullptr) : nlohmann::json(cloud_path_);
  j["mesh"] = mesh_ ? nlohmann::json(mesh_->path) : nlohmann::json(nullptr);
  if (mesh_) j["mesh_hash"] = mesh_->hash;  // what `view` checks
  j["mesh_input"] = mesh_ ? MeshInputJson(*mesh_)
                          : nlohmann::json{{"units", setup_.input.units},
                                           {"scale", MetresPerUnit(setup_.input.units)}};
  j["points"] = surface.num_elements();
  j["q"] = r.q;
  j["force_closure"] = r.force_closure;
  j["q_belief"] = r.q;

  std::vector<Contact> contacts;
  for (const CloudPoint& s : r.contacts) contacts.push_back(surface.ContactAt(s));
  nlohmann::json cj = nlohmann::json::array();
  std::vector<Contact> truth;
  if (mesh_) truth = cloud::TrueContacts(mesh_->mesh, contacts);
  for (size_t i = 0; i < contacts.size(); ++i) {
    nlohmann::json c = {{"point", r.contacts[i].index},
                        {"p", Vec3Json(contacts[i].p)},
                        {"n", Vec3Json(contacts[i].n_out)}};
    if (mesh_) c["true"] = MeshContactJson(*mesh_, ClosestPoint(mesh_->mesh, contacts[i].p));
    cj.push_back(c);
  }
  j["contacts"] = cj;
  if (mesh_) {
    const GraspModel true_model = MakeGraspModel(mesh_->mesh, setup_.model);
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
  nlohmann::json settings = SettingsJson(setup_.model, o, setup_.output);
  AddMeshSettings(setup_.input, &settings);
  settings["points"] = sampled ? cs.sampling.points : surface.num_elements();
  settings["noise"] = cs.sampling.noise;
  settings["k"] = cs.normals.radius > 0.0 ? nlohmann::json(nullptr) : nlohmann::json(cs.normals.k);
  settings["radius"] =
      cs.normals.radius > 0.0 ? nlohmann::json(cs.normals.radius) : nlohmann::json(nullptr);
  settings["orient_k"] = cs.normals.orient_k;
  settings["step_radius"] = cs.surface.step_radius;
  settings["torque_origin"] = mesh_ && !cs.cloud_torque ? "mesh" : "cloud";
  settings["torque"] = {{"origin", Vec3Json(model.torque_origin)}, {"scale", model.torque_scale}};
  j["settings"] = settings;
  j["threshold"] = r.threshold;
  j["best_restart"] = r.best_restart;
  if (r.best_restart >= 0) {
    const auto& best = r.restarts[static_cast<size_t>(r.best_restart)];
    j["start_q"] = best.start_q;
    j["restarts"] = RestartsJson(r.restarts, "points_visited");
    if (setup_.output.trace) {
      j["paths"] = PathsJson<CloudPoint>(
          best, [&](const CloudPoint& s) { return surface.ContactAt(s).p; }, "points");
    }
  }
  if (!r.message.empty()) j["message"] = r.message;
  AddCurve(r.curve, setup_.output, &j);
  return j;
}

}  // namespace trigrasp::app
