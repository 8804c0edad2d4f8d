// `trigrasp label` (the executable trigrasp-label, which links libhdf5): grasp labels for a whole
// data set, one HDF5 file per object, resumable and sharded.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/command.h"
#include "cli/episodes.h"
#include "cli/flags.h"
#include "cli/info_json.h"
#include "cli/jaw_episode.h"
#include "cli/label_store.h"
#include "cli/mesh_episode.h"
#include "cli/mesh_input.h"
#include "cli/plan_common.h"
#include "cli/plan_json.h"
#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/read_soup.h"
#include "trigrasp/planner/worker_pool.h"

namespace trigrasp::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHelp =
    R"(usage: trigrasp label INPUT --out DIR [--grasps N] [--planner P] [OPTIONS]
       trigrasp label --merge DIR

Labels a data set: for each object, `trigrasp info` and N grasps (N episodes of the planner with
seeds S .. S+N-1), written as one HDF5 file per object, DIR/objects/NAME.h5 (layout: see
src/cli/label_store.h; ACRONYM-like: /object with file, mesh_hash, scale, info; /grasps with
seeds, q, force_closure, evaluations, seconds, contacts_face, contacts_bary, points, normals, and
min_mu, width, approach, pose where they apply), and one line per object in DIR/index.jsonl
(object, status labelled or refused, grasps, force_closure, triangles, seconds, error).

INPUT is a folder (every .off, .obj, .stl and .ply below it, in the order of their paths) or a
manifest: one mesh per line, a path (relative to the manifest's folder) and optionally a scale
that multiplies its coordinates ('#' starts a comment). A mesh the loader refuses is recorded
with its reason (status "refused") and the run goes on.

Resumable: each object's file is written atomically (complete or absent); a rerun keeps the
objects finished with the same settings and mesh and labels the rest. SIGINT or SIGTERM stops
after discarding the object under way (exit 130).

Sharded: --shard K/N labels the K-th (1-based) of N parts of the object list, balanced by
triangle count; without --shard, SLURM_ARRAY_TASK_ID (0-based) and SLURM_ARRAY_TASK_COUNT choose
it when set. Each shard writes DIR/shards/index-K-of-N.jsonl and its description
run-K-of-N.json; `trigrasp label --merge DIR` checks that the shards ran on one list with one
set of settings, that every object was labelled exactly once, and writes DIR/index.jsonl. A run
of one shard (the default) merges by itself.

The planner's options are those of its command (`trigrasp plan --help` etc.) that apply to a data
set; a planner refuses the options of the others.

)";

std::atomic<int> g_signal{0};
extern "C" void OnSignal(int signal) { g_signal.store(signal); }

struct Object {
  std::string name;  // as the input lists it: a path relative to the folder, or the manifest's
  std::string path;  // the file to read
  double scale = 1.0;
  long triangles = 0;  // for balancing the shards (0 when the file cannot be read)
};

bool IsMeshFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".off" || ext == ".obj" || ext == ".stl" || ext == ".ply";
}

std::vector<Object> ListObjects(const std::string& input) {
  std::vector<Object> objects;
  std::error_code error;
  if (fs::is_directory(input, error)) {
    for (const auto& entry : fs::recursive_directory_iterator(input, error)) {
      if (entry.is_regular_file() && IsMeshFile(entry.path())) {
        objects.push_back(
            {fs::relative(entry.path(), input).generic_string(), entry.path().string(), 1.0, 0});
      }
    }
    std::sort(objects.begin(), objects.end(),
              [](const Object& a, const Object& b) { return a.name < b.name; });
  } else {
    std::ifstream in(input);
    if (!in) throw InputError(input + ": cannot read the input (a folder or a manifest)");
    const fs::path folder = fs::path(input).parent_path();
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      line = line.substr(0, line.find('#'));
      std::istringstream fields(line);
      std::string path, scale_text, extra;
      if (!(fields >> path)) continue;
      double scale = 1.0;
      if (fields >> scale_text) {
        char* end = nullptr;
        scale = std::strtod(scale_text.c_str(), &end);
        if (*end != '\0' || !(scale > 0.0) || !std::isfinite(scale) || (fields >> extra)) {
          throw InputError(input + ": line " + std::to_string(number) +
                           ": expected a path and optionally a scale > 0, got '" + line + "'");
        }
      }
      const fs::path resolved = fs::path(path).is_absolute() ? fs::path(path) : folder / path;
      objects.push_back({path, resolved.string(), scale, 0});
    }
  }
  if (objects.empty()) throw InputError(input + ": lists no mesh (.off, .obj, .stl, .ply)");
  std::map<std::string, int> seen;
  for (const Object& o : objects) {
    if (++seen[o.name] > 1) throw InputError(input + ": lists " + o.name + " twice");
  }
  return objects;
}

// The file name of an object's labels: its name with '/' as "__", and characters a file name
// should not hold as '_'.
std::string FileStem(const std::string& name) {
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '/') {
      out += "__";
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') {
      out += c;
    } else {
      out += '_';
    }
  }
  return out;
}

long CountTriangles(const std::string& path) {
  try {
    const PolygonSoup soup = ReadPolygonSoup(path);
    long count = 0;
    for (int p = 0; p < soup.num_polygons(); ++p) count += soup.polygon_size(p) - 2;
    return count;
  } catch (const InputError&) {
    return 0;
  }
}

// The objects of shard k (0-based) of n: the list in order of falling triangle count (then
// name), each to the shard with the fewest triangles so far (the lowest on a tie); returned in
// list order.
std::vector<int> ShardOf(const std::vector<Object>& objects, int k, int n) {
  std::vector<int> order(objects.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return objects[a].triangles > objects[b].triangles; });
  std::vector<long> load(n, 0);
  std::vector<int> mine;
  for (const int i : order) {
    const int s = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    load[s] += std::max(1L, objects[i].triangles);
    if (s == k) mine.push_back(i);
  }
  std::sort(mine.begin(), mine.end());
  return mine;
}

struct Shard {
  int k = 0;  // 0-based
  int n = 1;
};

Shard ParseShard(const std::string& text, const std::string& flag) {
  const std::size_t slash = text.find('/');
  if (slash != std::string::npos && slash > 0 && slash + 1 < text.size()) {
    const std::string k_text = text.substr(0, slash), n_text = text.substr(slash + 1);
    char* k_end = nullptr;
    char* n_end = nullptr;
    const long k = std::strtol(k_text.c_str(), &k_end, 10);
    const long n = std::strtol(n_text.c_str(), &n_end, 10);
    if (*k_end == '\0' && *n_end == '\0' && n >= 1 && n <= 100000 && k >= 1 && k <= n) {
      return Shard{static_cast<int>(k - 1), static_cast<int>(n)};
    }
  }
  throw InputError(flag + ": expected K/N with 1 <= K <= N, got '" + text + "'");
}

std::string ShardIndexPath(const std::string& dir, const Shard& s) {
  return dir + "/shards/index-" + std::to_string(s.k + 1) + "-of-" + std::to_string(s.n) + ".jsonl";
}

std::string Clock(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  return buffer;
}

// The merge: the shards' descriptions (DIR/shards/run-K-of-N.json, one per shard that ran) must
// agree: the same list, settings and N; every object of the list must be in exactly one of their
// indexes (DIR/shards/index-K-of-N.jsonl); then DIR/index.jsonl, in the list's order.
int Merge(const std::string& dir) {
  std::map<std::string, nlohmann::json> runs;  // file name -> the shard's description
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir + "/shards", error)) {
    const std::string filename = entry.path().filename().string();
    if (filename.rfind("run-", 0) != 0 || entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    const nlohmann::json run = nlohmann::json::parse(in, nullptr, false);
    if (run.is_discarded() || !run.contains("objects") || !run.contains("shards")) {
      throw InputError(dir + "/shards/" + filename + ": not a label shard's description");
    }
    runs[filename] = run;
  }
  if (runs.empty()) {
    throw InputError(dir + ": no shards/run-K-of-N.json (not a `trigrasp label --out` folder)");
  }
  const auto& [first_name, run] = *runs.begin();
  for (const auto& [name, other] : runs) {
    if (other != run) {
      throw InputError(dir + ": the shards ran on other lists, settings or shard counts (" +
                       first_name + " and " + name + " differ)");
    }
  }
  std::map<std::string, std::vector<std::string>> found;  // object -> the shard files holding it
  std::map<std::string, nlohmann::json> lines;
  for (const auto& [name, other] : runs) {
    const std::string index = "index" + name.substr(3, name.size() - 3 - 5) + ".jsonl";
    const fs::path entry = fs::path(dir) / "shards" / index;
    std::ifstream shard(entry);
    std::string line;
    while (std::getline(shard, line)) {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.contains("object")) continue;  // a torn last line
      found[j["object"]].push_back(index);
      lines[j["object"]] = j;
    }
  }
  std::string out;
  for (const auto& name : run["objects"]) {
    const auto it = found.find(name);
    if (it == found.end()) {
      throw InputError(dir + ": object " + name.get<std::string>() +
                       " is missing (no shard labelled it)");
    }
    if (it->second.size() > 1) {
      throw InputError(dir + ": object " + name.get<std::string>() + " is labelled twice (" +
                       it->second[0] + ", " + it->second[1] + ")");
    }
    out += lines[name].dump() + "\n";
  }
  for (const auto& [name, files] : found) {
    if (std::find(run["objects"].begin(), run["objects"].end(), name) == run["objects"].end()) {
      throw InputError(dir + ": " + files[0] + " labels " + name +
                       ", which the list does not hold");
    }
  }
  WriteFileAtomically(dir + "/index.jsonl", out);
  std::cerr << "[label] merged " << run["objects"].size() << " objects into " << dir
            << "/index.jsonl\n";
  return 0;
}

// What label adds to the planner's setup.
struct LabelSetup {
  std::string out;         // --out DIR
  std::string shard_text;  // --shard K/N; "" for the environment's or 1/1
  std::string merge;       // --merge DIR
  long grasps = 10;        // --grasps
};

constexpr const char* kDataSetSection = "The data set";

// The planners label runs, with their commands' flags.
struct Planner {
  const char* name;
  PlanCommand command;
};
constexpr Planner kPlanners[] = {{"plan", PlanCommand::kPlan},
                                 {"plan-jaw", PlanCommand::kJaw},
                                 {"sample", PlanCommand::kSample}};

// The flags of label with `command` for its planner: its own, then those of the planner's command
// that apply to a data set (none of the command's output files and their records).
std::vector<Flag> LabelFlags(PlanCommand command, PlanSetup* setup, LabelSetup* label) {
  LabelSetup& l = *label;
  std::vector<Flag> flags = InSection(
      kDataSetSection,
      {
          {"--out",
           "DIR",
           {},
           "the folder of the labels (created; required)",
           [&l](const Args& a, const std::string& f) { l.out = a.String(f, ""); }},
          {"--grasps",
           "N",
           {},
           "grasps per object, at least 1: N episodes, seeds S..S+N-1 (default 10)",
           [&l](const Args& a, const std::string& f) {
             l.grasps = a.Long(f, l.grasps);
             if (l.grasps < 1)
               throw InputError(f + ": must be at least 1, got " + std::to_string(l.grasps));
           }},
          {"--planner",
           "P",
           {},
           "plan (default), plan-jaw or sample: the command whose episodes label the grasps",
           [](const Args&, const std::string&) {}},  // read before the table is made
          {"--shard",
           "K/N",
           {},
           "label the K-th of N parts, 1 <= K <= N (default: from SLURM_ARRAY_TASK_ID and "
           "SLURM_ARRAY_TASK_COUNT, or 1/1)",
           [&l](const Args& a, const std::string& f) { l.shard_text = a.String(f, ""); }},
          {"--merge",
           "DIR",
           {},
           "check DIR's shards and write DIR/index.jsonl (no INPUT)",
           [&l](const Args& a, const std::string& f) { l.merge = a.String(f, ""); }},
      });
  for (Flag& f : PlanFlags(setup, command)) {
    if (f.name == "--out" || f.name == "--episodes" || f.name == "--force" || f.name == "--trace" ||
        f.name == "--curve") {
      continue;
    }
    if (f.name == "--seed") f.help = "seed of each object's first grasp (default 1)";
    if (f.name == "--threads") {
      f.help = "grasps labelled at once, 0 for all cores (default); the labels do not depend on it";
    }
    flags.push_back(std::move(f));
  }
  return flags;
}

// label's --help: the flags of every planner, each that only some planners take saying which
// (or its section saying it, when they are the same for all its flags).
std::string LabelHelp() {
  std::vector<Flag> merged;
  std::map<std::string, std::vector<std::string>> planners_of;  // flag -> the planners taking it
  for (const Planner& p : kPlanners) {
    PlanSetup setup;
    LabelSetup label;
    for (Flag& f : LabelFlags(p.command, &setup, &label)) {
      if (f.help.empty()) continue;  // accepted by the planner only to be refused
      std::vector<std::string>& planners = planners_of[f.name];
      planners.push_back(p.name);
      if (planners.size() == 1) merged.push_back(std::move(f));
    }
  }
  const std::vector<std::string> order = {kDataSetSection, kModelSection, kPlannerSection,
                                          kPaperSection,   kJawSection,   kOutputSection};
  auto rank = [&](const Flag& f) {
    return std::find(order.begin(), order.end(), f.section) - order.begin();
  };
  std::stable_sort(merged.begin(), merged.end(),
                   [&](const Flag& a, const Flag& b) { return rank(a) < rank(b); });
  auto with = [](const std::vector<std::string>& planners) {
    std::string text = "with --planner " + planners[0];
    for (std::size_t i = 1; i < planners.size(); ++i) text += " or " + planners[i];
    return text;
  };
  std::map<std::string, std::set<std::vector<std::string>>> section_planners;
  for (const Flag& f : merged) section_planners[f.section].insert(planners_of[f.name]);
  for (Flag& f : merged) {
    const std::vector<std::string>& planners = planners_of[f.name];
    if (planners.size() == std::size(kPlanners)) continue;
    if (section_planners[f.section].size() > 1) {
      f.help += " (" + with(planners) + ")";
    } else {
      f.section += std::string(f.section.find('\n') == std::string::npos ? "\n" : " ") +
                   static_cast<char>(std::toupper(with(planners)[0])) + with(planners).substr(1) +
                   ".";
    }
  }
  return FlagTable(std::move(merged)).Help();
}

int RunLabel(const std::vector<std::string>& argv) {
  // The planner decides which planning flags apply; it is read first.
  std::string planner = "plan";
  for (std::size_t i = 0; i < argv.size(); ++i) {
    if (argv[i] == "--planner" && i + 1 < argv.size()) planner = argv[i + 1];
    if (argv[i].rfind("--planner=", 0) == 0) planner = argv[i].substr(10);
  }
  const Planner* chosen = nullptr;
  for (const Planner& p : kPlanners) {
    if (planner == p.name) chosen = &p;
  }
  if (chosen == nullptr) {
    throw InputError("--planner: expected plan, plan-jaw or sample, got '" + planner + "'");
  }
  const PlanCommand command = chosen->command;
  // plan-jaw's labels are its episodes: its setup before the flags.
  PlanSetup setup = command == PlanCommand::kJaw ? JawSetup() : PlanSetup();
  LabelSetup label;
  const std::string& out = label.out;
  const std::string& merge = label.merge;
  const long& grasps = label.grasps;
  const FlagTable table(LabelFlags(command, &setup, &label));
  const Args args = table.Parse(argv);
  if (args.help()) {
    std::cout << kHelp << LabelHelp() << kPlanHelpFooter;
    return 0;
  }
  if (!merge.empty()) {
    if (!args.positionals().empty()) throw InputError("--merge DIR takes no INPUT");
    return Merge(merge);
  }
  if (args.positionals().size() != 1) {
    throw InputError("expected one INPUT, a folder or a manifest (see trigrasp label --help)");
  }
  if (out.empty()) throw InputError("--out: required");
  if (command == PlanCommand::kSample && !args.Has("--evaluations")) {
    throw InputError("--evaluations: required with --planner sample");
  }
  if (command == PlanCommand::kJaw && !args.Has("--max-width")) {
    throw InputError("--max-width: required with --planner plan-jaw");
  }
  ValidatePlanSetup(setup, table);
  std::string error;
  if (command == PlanCommand::kJaw) table.Require(setup.jaw.IsValid(&error), error);
  Shard shard;
  if (!label.shard_text.empty()) {
    shard = ParseShard(label.shard_text, "--shard");
  } else if (const char* id = std::getenv("SLURM_ARRAY_TASK_ID")) {
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    shard = ParseShard(std::to_string(std::atol(id) + 1) + "/" + (count ? count : "1"),
                       "SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT");
  }
  const int threads = setup.options.threads > 0
                          ? setup.options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  return table.Run([&] {
    std::vector<Object> objects = ListObjects(args.positionals()[0]);
    ParallelFor(static_cast<int>(objects.size()), threads,
                [&](int i) { objects[i].triangles = CountTriangles(objects[i].path); });
    const std::vector<int> mine = ShardOf(objects, shard.k, shard.n);

    // What a finished object's file must match to be kept: the planner, its settings, grasps.
    PlannerOptions o = setup.options;
    o.threads = 0;  // the labels do not depend on it
    nlohmann::json settings = SettingsJson(setup, o);
    settings.erase("threads");
    if (command == PlanCommand::kJaw) {
      settings["jaw"] = {{"max_width", setup.jaw.max_width},
                         {"min_width", setup.jaw.min_width},
                         {"finger_depth", setup.jaw.finger_depth},
                         {"finger_width", setup.jaw.finger_width},
                         {"finger_thickness", setup.jaw.finger_thickness},
                         {"approaches", setup.jaw.approaches}};
      if (!setup.options.polish) settings["polish"] = false;
    }
    if (command == PlanCommand::kSample) settings["evaluations"] = setup.evaluations;
    const nlohmann::json run = {{"planner", planner},
                                {"grasps", grasps},
                                {"first_seed", setup.options.seed},
                                {"settings", settings}};
    nlohmann::json names = nlohmann::json::array();
    for (const Object& obj : objects) names.push_back(obj.name);
    // Only a folder of labels (or a new or empty one) is written into.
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
    // The shard's description, for the merge: the list, the settings and the shard count.
    WriteFileAtomically(
        out + "/shards/run-" + std::to_string(shard.k + 1) + "-of-" + std::to_string(shard.n) +
            ".json",
        nlohmann::json({{"run", run}, {"shards", shard.n}, {"objects", names}}).dump(1) + "\n");
    // Temporaries of a killed run are complete or absent by construction; remove any left.
    std::error_code ignored;
    for (const auto& entry : fs::directory_iterator(out + "/objects", ignored)) {
      if (entry.path().filename().string().find(".tmp.") != std::string::npos) {
        fs::remove(entry.path(), ignored);
      }
    }
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);

    const std::string index_path = ShardIndexPath(out, shard);
    std::string index;  // this shard's lines, in list order
    const auto t0 = std::chrono::steady_clock::now();
    long done_grasps = 0;
    int done = 0, kept = 0, refused = 0;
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
      if (const auto head = ReadLabelsHead(path); head && head->key == key_text) {
        index += head->index.dump() + "\n";  // finished by an earlier run: kept
        ++kept;
        ++done;
        continue;
      }
      const auto start = std::chrono::steady_clock::now();
      nlohmann::json line = {{"object", obj.name}, {"file", file}};
      ObjectLabels labels;
      try {
        MeshInput input = LoadMeshInput(obj.path);
        if (obj.scale != 1.0) {
          input.mesh = TriangleMesh(input.mesh.vertices() * obj.scale, input.mesh.faces(),
                                    input.mesh.patch_ids());
        }
        labels.info = MeshInfoJson(input);
        std::vector<nlohmann::json> records(grasps);
        std::atomic<bool> stop{false};
        if (command == PlanCommand::kJaw) {
          const JawEpisodes episodes(input, setup);
          ParallelFor(static_cast<int>(grasps), threads, [&](int g) {
            if (g_signal.load() != 0) return stop.store(true);
            records[g] = episodes.Run(setup.options.seed + g, 1);
          });
        } else {
          const MeshEpisodes episodes(input, setup, command == PlanCommand::kSample);
          ParallelFor(static_cast<int>(grasps), threads, [&](int g) {
            if (g_signal.load() != 0) return stop.store(true);
            records[g] = episodes.Run(setup.options.seed + g, 1);
          });
        }
        if (stop.load() || g_signal.load() != 0) break;  // the object under way is discarded
        long closed = 0;
        for (const auto& r : records) closed += r.value("force_closure", false) ? 1 : 0;
        line["status"] = "labelled";
        line["grasps"] = grasps;
        line["force_closure"] = closed;
        line["triangles"] = input.mesh.num_faces();
        labels.records = std::move(records);
      } catch (const InputError& e) {
        line["status"] = "refused";
        line["grasps"] = 0;
        line["error"] = e.what();
        ++refused;
      }
      line["seconds"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      labels.file = obj.name;
      labels.mesh_hash = hash;
      labels.scale = obj.scale;
      labels.planner = planner;
      labels.settings = settings;
      labels.key = key_text;
      labels.index = line;
      labels.contacts = setup.options.fingers;
      labels.min_mu = setup.min_mu;
      WriteObjectLabels(path, labels);  // a refused mesh gets a file too: its reason, kept
      index += line.dump() + "\n";
      ++done;
      done_grasps += line["grasps"].get<long>();
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = elapsed > 0 ? done_grasps / elapsed : 0.0;
      const int labelled_here = done - kept;
      const double eta = labelled_here > 0 ? elapsed / labelled_here * (mine.size() - done) : 0;
      std::cerr << "[label] " << done << "/" << mine.size() << " objects"
                << (shard.n > 1 ? " (shard " + std::to_string(shard.k + 1) + "/" +
                                      std::to_string(shard.n) + ")"
                                : std::string())
                << ", " << static_cast<long>(rate + 0.5) << " grasps/s, ETA " << Clock(eta) << ": "
                << obj.name << " " << line["status"].get<std::string>() << "\n";
    }
    WriteFileAtomically(index_path, index);
    if (g_signal.load() != 0) {
      std::cerr << "[label] interrupted: " << done << " of " << mine.size()
                << " objects done, the object under way discarded; rerun to go on\n";
      return 130;
    }
    std::cerr << "[label] " << done << " objects (" << kept << " kept from an earlier run, "
              << refused << " refused) in "
              << Clock(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())
              << "\n";
    return shard.n == 1 ? Merge(out) : 0;
  });
}

}  // namespace
}  // namespace trigrasp::cli

int main(int argc, char** argv) {
  return trigrasp::cli::RunCommandMain(trigrasp::cli::RunLabel, argc, argv);
}
