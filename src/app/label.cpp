// The data-set labeller: listing the objects, sharding them, labelling each one with its
// planner's episodes into its HDF5 file (label_store.h), and merging the shards.
#include "app/label.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/files.h"
#include "app/label_grasps.h"
#include "app/label_objects.h"
#include "app/label_store.h"
#include "app/mesh_episodes.h"
#include "app/mesh_input.h"
#include "app/records.h"
#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"
#include "trigrasp/mesh/read_soup.h"
#include "trigrasp/planner/worker_pool.h"

namespace trigrasp::app {

namespace {

namespace fs = std::filesystem;
using label::Clock;
using label::FileStem;
using label::Object;

// The data set's own options.
OptionGroup<DataSetOptions> DataSetGroup() {
  using T = DataSetOptions;
  OptionGroup<T> g;
  auto option = [](const char* name, const char* flag, OptionType type, const char* metavar,
                   const char* help) {
    return MakeOption(name, flag, type, metavar, help, kDataSetSection);
  };
  auto text = [](const OptionValue& v) { return std::get<std::string>(v); };
  Option out = option("out", "--out", OptionType::kText, "DIR",
                      "the folder of the labels (created; required)");
  out.required = true;
  g.options.push_back({out, [text](const OptionValue& v, T* d) { d->out = text(v); }});
  g.options.push_back({option("grasps", "--grasps", OptionType::kCount, "N",
                              "grasps per object, at least 1 (default 200 with --planner plan-jaw, "
                              "100 otherwise)"),
                       [](const OptionValue& v, T* d) {
                         d->grasps = std::get<long long>(v);
                         if (d->grasps < 1 || d->grasps > 1000000) {
                           throw InputError("must be in [1, 1000000], got " +
                                            std::to_string(d->grasps));
                         }
                       }});
  auto share = [](double v) {
    if (!(v >= 0.0 && v <= 1.0)) throw InputError("must be in [0, 1], got " + FormatShortest(v));
    return v;
  };
  g.options.push_back(
      {option("negatives", "--negatives", OptionType::kNumber, "SHARE",
              "the share of negatives (not in force closure, in collision, or "
              "below --min-pfc) asked for, in [0, 1] (default 0.3)"),
       [share](const OptionValue& v, T* d) { d->negatives = share(std::get<double>(v)); },
       [](const T& d) { return OptionValue(d.negatives); }});
  g.options.push_back({option("min_distance", "--min-distance", OptionType::kNumber, "D",
                              "no two grasps closer than D rho (the jaw: |dt| + rho angle; n "
                              "fingers: the largest contact distance), >= 0 (default 0.02)"),
                       [](const OptionValue& v, T* d) {
                         d->min_distance = std::get<double>(v);
                         if (!(d->min_distance >= 0.0)) {
                           throw InputError("must be >= 0, got " + FormatShortest(d->min_distance));
                         }
                       },
                       [](const T& d) { return OptionValue(d.min_distance); }});
  g.options.push_back(
      {option("min_pfc", "--min-pfc", OptionType::kNumber, "P",
              "with --robust: a positive's least probability of force closure, in "
              "[0, 1] (default 0.5)"),
       [share](const OptionValue& v, T* d) { d->min_pfc = share(std::get<double>(v)); },
       [](const T& d) { return OptionValue(d.min_pfc); }});
  Option planner = option("planner", "--planner", OptionType::kChoice, "P",
                          "plan (default), plan-jaw or sample: the command whose episodes label "
                          "the grasps");
  planner.choices = LabelPlanners();
  g.options.push_back({planner,
                       [](const OptionValue& v, T* d) { d->planner = Choose(v, LabelPlanners()); },
                       [](const T& d) { return OptionValue(d.planner); }});
  g.options.push_back({option("shard", "--shard", OptionType::kText, "K/N",
                              "label the K-th of N parts, 1 <= K <= N (default: from "
                              "SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT, or 1/1)"),
                       [text](const OptionValue& v, T* d) {
                         ParseShard(text(v));
                         d->shard = text(v);
                       }});
  g.options.push_back({option("merge", "--merge", OptionType::kText, "DIR",
                              "check DIR's shards and write DIR/index.jsonl (no INPUT)"),
                       [text](const OptionValue& v, T* d) { d->merge = text(v); }});
  g.options.push_back(
      {option("simulate", "--simulate", OptionType::kSwitch, "",
              "check every labelled grasp in physics as `trigrasp simulate` does with its "
              "defaults (MuJoCo): grasps/held and grasps/q_sim in each object's file"),
       [](const OptionValue& v, T* d) {
         d->simulate = std::get<bool>(v);
         if (d->simulate && !LabelCanSimulate()) {
           throw InputError(
               "this build has no physics: install libmujoco-dev and build again (the "
               "package list of ./reproduce has it)");
         }
       },
       [](const T& d) { return OptionValue(d.simulate); }});
  return g;
}

// How the chosen planner's set-up reads the meshes.
const MeshInputOptions& MeshOptionsOf(const LabelSetup& setup) {
  const std::string& planner = setup.data.planner;
  return planner == "plan-jaw" ? setup.jaw.mesh
         : planner == "sample" ? setup.sample.mesh
                               : setup.plan.mesh;
}

// The likely unit mismatch of the mesh and the chosen planner's hand, or "" (UnitMismatch).
std::string UnitWarning(const MeshInput& input, const LabelSetup& setup) {
  const std::string& planner = setup.data.planner;
  if (planner == "plan-jaw") {
    const JawOptions& jaw = setup.jaw.jaw;
    return UnitMismatch(input, jaw.max_width,
                        std::min({jaw.finger_depth, jaw.finger_width, jaw.finger_thickness}));
  }
  if (planner == "sample") return UnitMismatch(input, setup.sample.planner.max_span, 0.0);
  return UnitMismatch(input, setup.plan.planner.max_span, 0.0);
}

// What a finished object's file must match to be kept: the planner, its settings, the grasps
// and the first seed.
nlohmann::json RunKey(const LabelSetup& setup) {
  const DataSetOptions& data = setup.data;
  nlohmann::json settings;
  std::uint64_t seed = 1;
  auto settings_of = [&](const GraspModelOptions& model, PlannerOptions planner,
                         const OutputOptions& output) {
    planner.metric = model.metric;
    planner.threads = 0;  // the labels do not depend on it
    settings = SettingsJson(model, planner, output);
    settings.erase("threads");
    seed = planner.seed;
  };
  if (data.planner == "plan-jaw") {
    settings_of(setup.jaw.model, setup.jaw.planner, setup.jaw.output);
    settings["jaw"] = JawSettingsJson(setup.jaw.jaw);
    if (!setup.jaw.planner.polish) settings["polish"] = false;
  } else if (data.planner == "sample") {
    settings_of(setup.sample.model, setup.sample.planner, setup.sample.output);
    settings["evaluations"] = setup.sample.sample.evaluations;
  } else {
    settings_of(setup.plan.model, setup.plan.planner, setup.plan.output);
  }
  settings["grasps"] = data.grasps > 0 ? data.grasps : DefaultGrasps(data.planner);
  settings["negatives"] = data.negatives;
  settings["min_distance"] = data.min_distance;
  settings["min_pfc"] = data.min_pfc;
  if (data.simulate)
    settings["simulate"] = true;  // a file without held and q_sim is not this run's
  settings["robust"] = {{"samples", data.robust.samples},
                        {"contact_std", data.robust.contact_std},
                        {"mu_std", data.robust.mu_std},
                        {"translation_std", data.robust.translation_std},
                        {"rotation_std", data.robust.rotation_std}};
  AddMeshSettings(MeshOptionsOf(setup), &settings);
  return {{"planner", data.planner},
          {"format_version", kLabelsFormatVersion},
          {"first_seed", seed},
          {"settings", settings}};
}

// The run's contact type: what force_closure is of.
std::string ContactOf(const LabelSetup& setup) {
  const std::string& planner = setup.data.planner;
  const GraspModelOptions& m = planner == "plan-jaw" ? setup.jaw.model
                               : planner == "sample" ? setup.sample.model
                                                     : setup.plan.model;
  return ContactTypeName(m.contact);
}

// Makes the folder of the labels ready for this shard: refuses a folder that is not one of
// labels, creates objects/ and shards/, writes the shard's description (the list, the settings
// and the shard count, for the merge) and removes the temporaries of a killed run.
void PrepareFolder(const std::string& out, const Shard& shard, const nlohmann::json& run,
                   const std::vector<Object>& objects) {
  nlohmann::json names = nlohmann::json::array(), costs = nlohmann::json::array();
  for (const Object& obj : objects) {
    names.push_back(obj.name);
    costs.push_back(obj.cost);
  }
  std::error_code probe;
  if (fs::exists(out, probe) &&
      (!fs::is_directory(out, probe) ||
       (!fs::is_empty(out, probe) && !fs::is_directory(out + "/shards", probe)))) {
    throw InputError(out +
                     ": is not a folder of trigrasp labels; refusing to write into it "
                     "(use another --out)");
  }
  fs::create_directories(out + "/objects");
  fs::create_directories(out + "/shards");
  WriteFileAtomically(
      out + "/shards/run-" + std::to_string(shard.k + 1) + "-of-" + std::to_string(shard.n) +
          ".json",
      nlohmann::json(
          {{"run", run}, {"shards", shard.n}, {"objects", names}, {"estimated_costs", costs}})
              .dump(1) +
          "\n");
  // Temporaries of a killed run are complete or absent by construction; remove any left.
  std::error_code ignored;
  for (const auto& entry : fs::directory_iterator(out + "/objects", ignored)) {
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) {
      fs::remove(entry.path(), ignored);
    }
  }
}

// How labelling one object went.
enum class ObjectOutcome { kLabelled, kRefused, kStopped };

// Labels one object: its mesh (scaled as listed) and info, and its grasps (label_grasps.h) on
// `threads` threads, into *labels and the object's index line *line. A mesh the loader or the
// planner refuses is kRefused, with its reason; kStopped when `stop` turned true (the object is
// then discarded).
ObjectOutcome LabelObject(const Object& obj, const LabelSetup& setup, int threads,
                          const std::atomic<bool>& stop, ObjectLabels* labels,
                          nlohmann::json* line) {
  try {
    const MeshInput input = LoadMeshInput(obj.path, "", MeshOptionsOf(setup), obj.scale);
    labels->info = MeshInfoJson(input);
    const std::string warning = UnitWarning(input, setup);
    if (!warning.empty()) {
      (*line)["units_warning"] = warning;
      std::cerr << "[label] " << obj.name << ": warning: " << warning << "\n";
    }
    ObjectGraspLabels grasps = LabelObjectGrasps(input, setup, threads, stop);
    if (stop.load()) return ObjectOutcome::kStopped;
    if (setup.data.simulate) SimulateLabels(input, setup, threads, &grasps);
    long closed = 0, positives = 0;
    for (const GraspLabel& g : grasps.grasps) {
      closed += g.force_closure ? 1 : 0;
      positives += g.positive ? 1 : 0;
    }
    const long count = static_cast<long>(grasps.grasps.size());
    (*line)["status"] = "labelled";
    (*line)["grasps"] = count;
    (*line)["force_closure"] = closed;
    (*line)["positives"] = positives;
    (*line)["negatives"] = count - positives;
    (*line)["candidates"] = grasps.candidates;
    (*line)["evaluations"] = grasps.evaluations;
    (*line)["termination"] = grasps.termination;
    (*line)["triangles"] = input.mesh.num_faces();
    labels->labels = std::move(grasps);
    return ObjectOutcome::kLabelled;
  } catch (const InputError& e) {
    // Every line has the same numeric fields: a refused mesh labels no grasps, and its triangle
    // count is missing (null here, NaN in its file).
    (*line)["status"] = "refused";
    (*line)["grasps"] = 0;
    (*line)["force_closure"] = 0;
    (*line)["positives"] = 0;
    (*line)["negatives"] = 0;
    (*line)["candidates"] = 0;
    (*line)["triangles"] = nullptr;
    (*line)["error"] = e.what();
    labels->labels = ObjectGraspLabels();
    labels->labels.contacts = setup.data.planner == "plan-jaw" ? 2
                              : setup.data.planner == "sample" ? setup.sample.planner.fingers
                                                               : setup.plan.planner.fingers;
    return ObjectOutcome::kRefused;
  }
}

// A run's counts, for its progress lines.
struct Progress {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  long grasps = 0;  // labelled by this run
  int done = 0;     // objects of the shard done (kept, labelled or refused)
  int kept = 0;     // of which kept from an earlier run
  int refused = 0;

  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};

// "[label] 3/10 objects (shard 1/2), 120 grasps/s, ETA 0:00:12: NAME labelled"
void ReportObject(const Progress& p, std::size_t total, const Shard& shard, const std::string& name,
                  const std::string& status) {
  const double elapsed = p.Seconds();
  const double rate = elapsed > 0 ? p.grasps / elapsed : 0.0;
  const int labelled_here = p.done - p.kept;
  const double eta = labelled_here > 0 ? elapsed / labelled_here * (total - p.done) : 0;
  std::cerr << "[label] " << p.done << "/" << total << " objects"
            << (shard.n > 1
                    ? " (shard " + std::to_string(shard.k + 1) + "/" + std::to_string(shard.n) + ")"
                    : std::string())
            << ", " << static_cast<long>(rate + 0.5) << " grasps/s, ETA " << Clock(eta) << ": "
            << name << " " << status << "\n";
}

}  // namespace

const std::vector<std::string>& LabelPlanners() {
  static const std::vector<std::string> planners = {"plan", "plan-jaw", "sample"};
  return planners;
}

OptionTable LabelTable(const std::string& planner, LabelSetup* setup) {
  if (std::find(LabelPlanners().begin(), LabelPlanners().end(), planner) == LabelPlanners().end()) {
    throw OptionError("planner", "expected " + OneOf(LabelPlanners()) + ", got '" + planner + "'");
  }
  setup->data.planner = planner;
  OptionTable table = planner == "plan-jaw" ? JawTable(&setup->jaw)
                      : planner == "sample" ? SampleTable(&setup->sample)
                                            : PlanTable(&setup->plan);
  // Not the command's own output: its files, and the records' fields a label file has no place
  // for.
  table.Remove({"out", "episodes", "force", "trace", "curve", "curve_steps", "min_mu"});
  // The robust options are the data set's, for every planner.
  for (const auto& o : RobustGroup().options) table.Remove({o.option.name});
  table["seed"].help = "seed of each object's first grasp (default 1)";
  // The bounds are the object's (CheckObjectBounds, label_grasps.h).
  if (table.Find("max_evaluations") != nullptr) {
    table["max_evaluations"].help =
        "at most N evaluations for each object, 0 for no bound (default): shared equally among "
        "its planner episodes (one per 100 grasps), each at least K + restarts; deterministic "
        "(the object's termination \"evaluation_limit\" when it ended a restart)";
    table["time_limit"].help =
        "stop labelling each object after SECONDS of wall time, 0 for no limit (default): its "
        "planner episodes have the first half, and no candidate is scored after it; not "
        "deterministic (the object's termination \"time_limit\", the grasps chosen from those "
        "scored)";
  }
  table["threads"].help =
      "grasps labelled at once, 0 for all cores (default); the labels do not depend on it";
  for (const Option& o : table.options()) {
    if (o.required) table[o.name].required_message = "required with --planner " + planner;
  }
  // Every object is read with them, whichever face labels (a label has its paths, not Meshes).
  for (const char* name : {"units", "strict", "fill_holes"}) table[name].face = Face::kBoth;
  OptionTable label;
  label.Add(DataSetGroup(), &setup->data);
  label.Add(RobustGroup(), &setup->data.robust);
  label.Append(std::move(table));
  return label;
}

Shard ShardOfRun(const DataSetOptions& data) {
  if (!data.shard.empty()) return ParseShard(data.shard);
  if (const char* id = std::getenv("SLURM_ARRAY_TASK_ID")) {
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    try {
      return ParseShard(std::to_string(std::atol(id) + 1) + "/" + (count ? count : "1"));
    } catch (const InputError& e) {
      throw InputError(std::string("SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT: ") + e.what());
    }
  }
  return Shard();
}

int LabelDataSet(const std::string& input, const LabelSetup& setup, int threads,
                 const std::atomic<bool>& stop) {
  const std::string& out = setup.data.out;
  CheckObjectBounds(setup);
  const Shard shard = ShardOfRun(setup.data);
  std::vector<Object> objects = label::ListObjects(input);
  ParallelFor(static_cast<int>(objects.size()), threads,
              [&](int i) { objects[i].triangles = label::CountTriangles(objects[i].path); });
  const long grasps = setup.data.grasps > 0 ? setup.data.grasps : DefaultGrasps(setup.data.planner);
  for (Object& obj : objects) {
    obj.cost = label::EstimatedCost(obj.triangles, grasps, setup.data.robust.samples);
  }
  const std::vector<int> mine = label::ShardObjects(objects, shard.k, shard.n);
  const nlohmann::json run = RunKey(setup);
  PrepareFolder(out, shard, run, objects);
  std::error_code ignored;
  const std::string label_root =
      fs::absolute(
          fs::is_directory(input, ignored) ? fs::path(input) : fs::path(input).parent_path(),
          ignored)
          .lexically_normal()
          .generic_string();

  std::string index;  // this shard's lines, in list order
  Progress progress;
  for (const int i : mine) {
    const Object& obj = objects[i];
    const std::string file = "objects/" + FileStem(obj.name) + ".h5";
    const std::string path = out + "/" + file;
    const std::string hash = FileHash(obj.path);
    nlohmann::json key = run;
    key["object"] = obj.name;
    key["mesh_hash"] = hash;
    key["scale"] = obj.scale;
    const std::string key_text = key.dump();
    if (const auto head = ReadLabelsHead(path); head && head->key_hash == KeyHash(key_text)) {
      index += head->index.dump() + "\n";  // finished by an earlier run: kept
      ++progress.kept;
      ++progress.done;
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json line = {{"object", obj.name}, {"file", file}};
    ObjectLabels labels;
    const ObjectOutcome outcome = LabelObject(obj, setup, threads, stop, &labels, &line);
    if (outcome == ObjectOutcome::kStopped) break;  // the object under way is discarded
    if (outcome == ObjectOutcome::kRefused) ++progress.refused;
    line["seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    labels.file = obj.name;
    labels.label_root = label_root;
    labels.mesh_hash = hash;
    labels.scale = obj.scale;
    labels.planner = setup.data.planner;
    labels.contact = ContactOf(setup);
    labels.settings = run["settings"];
    labels.key = key_text;
    labels.index = line;
    labels.negatives = setup.data.negatives;
    labels.robust_samples = setup.data.robust.samples;
    WriteObjectLabels(path, labels);  // a refused mesh gets a file too: its reason, kept
    index += line.dump() + "\n";
    ++progress.done;
    progress.grasps += line["grasps"].get<long>();
    ReportObject(progress, mine.size(), shard, obj.name, line["status"].get<std::string>());
  }
  WriteFileAtomically(label::ShardIndexPath(out, shard), index);
  if (stop.load()) {
    std::cerr << "[label] interrupted: " << progress.done << " of " << mine.size()
              << " objects done, the object under way discarded; rerun to go on\n";
    return 130;
  }
  std::cerr << "[label] " << progress.done << " objects (" << progress.kept
            << " kept from an earlier run, " << progress.refused << " refused) in "
            << Clock(progress.Seconds()) << "\n";
  return shard.n == 1 ? MergeShards(out) : 0;
}

}  // namespace trigrasp::app
