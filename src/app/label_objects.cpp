#include "app/label_objects.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/read_soup.h"

namespace trigrasp::app {

Shard ParseShard(const std::string& text) {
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
  throw InputError("expected K/N with 1 <= K <= N, got '" + text + "'");
}

namespace label {

namespace fs = std::filesystem;

namespace {

bool IsMeshFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".off" || ext == ".obj" || ext == ".stl" || ext == ".ply";
}

}  // namespace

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

double EstimatedCost(long triangles, long grasps, long robust_samples) {
  if (triangles <= 0) return 0.0;
  const double t = static_cast<double>(triangles);
  return static_cast<double>(grasps) * (1.0 + static_cast<double>(robust_samples)) *
             (1.0 + std::log2(2.0 + t) / 8.0) +
         t / 100.0;
}

std::vector<int> ShardObjects(const std::vector<Object>& objects, int k, int n) {
  std::vector<int> order(objects.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return objects[a].cost > objects[b].cost; });
  std::vector<double> load(n, 0.0);
  std::vector<int> mine;
  for (const int i : order) {
    const int s = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    load[s] += objects[i].cost;
    if (s == k) mine.push_back(i);
  }
  std::sort(mine.begin(), mine.end());
  return mine;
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

}  // namespace label

// The merge: the shards' descriptions (DIR/shards/run-K-of-N.json, one per shard that ran) must
// agree: the same list, settings and N; every object of the list must be in exactly one of their
// indexes (DIR/shards/index-K-of-N.jsonl); then DIR/index.jsonl, in the list's order.
int MergeShards(const std::string& dir) {
  namespace fs = std::filesystem;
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

}  // namespace trigrasp::app
