// `trigrasp quality`: Ferrari-Canny Q of grasps given as JSON Lines.
#include <Eigen/Core>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/command.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::cli {
namespace {

using nlohmann::json;

constexpr const char* kDefaultEvaluator = "fast";

const char* const kHelp =
    "usage: trigrasp quality [--mesh MESH] [--metric l1|linf] [--evaluator fast|qhull]\n"
    "                        [--mu X] [--cone-edges M] [FILE|-]\n\n"
    "Ferrari-Canny quality Q of each grasp in FILE (JSON Lines; standard input when FILE is\n"
    "absent or '-'). Each input line is one of\n"
    "  {\"wrenches\": [[w1, ..., w6], ...]}             Q of these wrenches as given\n"
    "      (with --metric linf, \"group_size\" or --cone-edges columns make one contact)\n"
    "  {\"contacts\": [{\"p\": [x,y,z], \"n\": [nx,ny,nz]}, ...]}  n: outward unit normal\n"
    "  {\"contacts\": [{\"face\": f, \"bary\": [alpha1, alpha2]}, ...]}  needs --mesh\n"
    "A contacts line may also set \"mu\", \"cone_edges\", \"torque_origin\" [x,y,z] and\n"
    "\"torque_scale\" (defaults: --mu, --cone-edges, and with --mesh the mesh's centre of mass\n"
    "and largest radius, without it [0,0,0] and 1).\n\n"
    "Writes one JSON line per input line, in order: {\"q\", \"force_closure\", \"evaluator\",\n"
    "\"metric\", \"facets\"} plus \"degeneracy\" when one was met and \"facet\": {\"normal\",\n"
    "\"offset\"} (u . w <= offset on the hull) when there is one. Numbers are written in the\n"
    "shortest form that reads back to the same double. Blank lines are skipped. A malformed\n"
    "line gets {\"error\": \"line N: ...\"} and the batch goes on; the exit code is then 1.\n"
    "Limits: a line of at most 16 MB and 4096 wrenches (512 contacts of 8 edges); with\n"
    "--evaluator qhull at most 512 wrenches (a full 6-D hull grows as N^3). Q is exact and\n"
    "scales with the wrenches over the whole finite range of double.\n\n"
    "options:\n"
    "  --mesh MESH         OFF/OBJ/STL/PLY mesh for face/bary contacts and c, rho\n"
    "  --metric NAME       l1 (default, the paper's) or linf\n"
    "  --evaluator NAME    fast or qhull (the reference); default fast when built\n"
    "  --mu X              friction coefficient in [0, 100] (default 0.5)\n"
    "  --cone-edges M      friction cone edges, 3 to 256 (default 8)\n";

Eigen::Vector3d Vector3(const json& value, const std::string& what) {
  if (!value.is_array() || value.size() != 3) throw InputError(what + ": expected 3 numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!value[k].is_number()) throw InputError(what + ": expected 3 numbers");
    v[k] = value[k].get<double>();
  }
  return v;
}

double Number(const json& value, const std::string& what) {
  if (!value.is_number()) throw InputError(what + ": expected a number");
  return value.get<double>();
}

int Integer(const json& value, const std::string& what) {
  if (!value.is_number_integer()) throw InputError(what + ": expected an integer");
  const auto x = value.get<long long>();
  if (x < -(1LL << 30) || x > (1LL << 30)) throw InputError(what + ": out of range");
  return static_cast<int>(x);
}

Wrenches ParseWrenches(const json& value) {
  if (!value.is_array() || value.empty()) {
    throw InputError("\"wrenches\": expected a non-empty array of 6-vectors");
  }
  Wrenches W(6, static_cast<Eigen::Index>(value.size()));
  for (size_t i = 0; i < value.size(); ++i) {
    const json& w = value[i];
    const std::string what = "wrench " + std::to_string(i);
    if (!w.is_array() || w.size() != 6) throw InputError(what + ": expected 6 numbers");
    for (int k = 0; k < 6; ++k) {
      if (!w[k].is_number()) throw InputError(what + ": expected 6 numbers");
      W(k, static_cast<Eigen::Index>(i)) = w[k].get<double>();
    }
  }
  return W;
}

struct Settings {
  const TriangleMesh* mesh = nullptr;
  QualityOptions options;
  double mu = 0.5;
  int cone_edges = 8;
};

json Evaluate(const json& line, const Settings& settings) {
  if (!line.is_object()) throw InputError("expected a JSON object");
  const bool has_wrenches = line.contains("wrenches");
  const bool has_contacts = line.contains("contacts");
  if (has_wrenches == has_contacts) {
    throw InputError("expected exactly one of \"wrenches\" and \"contacts\"");
  }
  QualityOptions options = settings.options;
  Wrenches W;
  if (has_wrenches) {
    W = ParseWrenches(line["wrenches"]);
    options.group_size = line.contains("group_size") ? Integer(line["group_size"], "\"group_size\"")
                                                     : settings.cone_edges;
  } else {
    GraspModel model;
    model.mu = settings.mu;
    model.cone_edges = settings.cone_edges;
    if (settings.mesh) {
      model.torque_origin = settings.mesh->center_of_mass();
      model.torque_scale = settings.mesh->max_radius();
    }
    if (line.contains("mu")) model.mu = Number(line["mu"], "\"mu\"");
    if (line.contains("cone_edges")) {
      model.cone_edges = Integer(line["cone_edges"], "\"cone_edges\"");
    }
    if (line.contains("torque_origin")) {
      model.torque_origin = Vector3(line["torque_origin"], "\"torque_origin\"");
    }
    if (line.contains("torque_scale")) {
      model.torque_scale = Number(line["torque_scale"], "\"torque_scale\"");
    }
    std::string why;
    if (!model.IsValid(&why)) throw InputError(why);
    const json& list = line["contacts"];
    if (!list.is_array() || list.empty()) {
      throw InputError("\"contacts\": expected a non-empty array");
    }
    std::vector<Contact> contacts;
    for (size_t i = 0; i < list.size(); ++i) {
      const json& c = list[i];
      const std::string what = "contact " + std::to_string(i);
      if (!c.is_object()) throw InputError(what + ": expected an object");
      try {
        if (c.contains("face") || c.contains("bary")) {
          if (!settings.mesh) throw InputError("\"face\"/\"bary\" contacts need --mesh");
          if (!c.contains("face") || !c.contains("bary")) {
            throw InputError("expected both \"face\" and \"bary\"");
          }
          const json& bary = c["bary"];
          if (!bary.is_array() || bary.size() != 2 || !bary[0].is_number() ||
              !bary[1].is_number()) {
            throw InputError("\"bary\": expected 2 numbers");
          }
          SurfacePoint point;
          point.face = Integer(c["face"], "\"face\"");
          point.alpha1 = bary[0].get<double>();
          point.alpha2 = bary[1].get<double>();
          contacts.push_back(ContactAt(*settings.mesh, point));
        } else {
          if (!c.contains("p") || !c.contains("n")) throw InputError("expected \"p\" and \"n\"");
          Contact contact;
          contact.p = Vector3(c["p"], "\"p\"");
          contact.n_out = Vector3(c["n"], "\"n\"");
          contacts.push_back(contact);
        }
      } catch (const InputError& e) {
        throw InputError(what + ": " + e.what());
      }
    }
    W = ContactWrenches(contacts, model);
    options = GraspQualityOptions(model, settings.options.metric, settings.options.evaluator);
  }
  const QualityResult r = EvaluateQuality(W, options);
  json out;
  out["q"] = r.q;
  out["force_closure"] = r.force_closure;
  out["evaluator"] = EvaluatorName(r.evaluator);
  out["metric"] = MetricName(options.metric);
  out["facets"] = r.facets;
  if (!r.degeneracy.empty()) out["degeneracy"] = r.degeneracy;
  if (r.has_facet) {
    out["facet"] = {
        {"normal", std::vector<double>(r.facet_normal.data(), r.facet_normal.data() + 6)},
        {"offset", r.facet_offset}};
  }
  return out;
}

// A line of a batch is at most this long; a longer one is one bad line, skipped unread.
constexpr std::size_t kMaxLineBytes = std::size_t{1} << 24;

enum class LineRead { kLine, kTooLong, kEnd };

// The next line (without its '\n') into *text, reading no more than kMaxLineBytes of it.
LineRead ReadLine(std::istream& in, std::string* text) {
  text->clear();
  std::streambuf* buffer = in.rdbuf();
  bool any = false, too_long = false;
  for (int c = buffer->sbumpc(); c != std::char_traits<char>::eof(); c = buffer->sbumpc()) {
    any = true;
    if (c == '\n') return too_long ? LineRead::kTooLong : LineRead::kLine;
    if (text->size() < kMaxLineBytes) {
      text->push_back(static_cast<char>(c));
    } else {
      too_long = true;
    }
  }
  in.setstate(std::ios::eofbit);
  if (!any) return LineRead::kEnd;
  return too_long ? LineRead::kTooLong : LineRead::kLine;
}

int RunQuality(const std::vector<std::string>& argv) {
  const Args args(argv, {"--mesh", "--metric", "--evaluator", "--mu", "--cone-edges"}, {});
  if (args.help()) {
    std::cout << kHelp;
    return 0;
  }
  if (args.positionals().size() > 1) {
    throw InputError("expected at most one input FILE, got " +
                     std::to_string(args.positionals().size()));
  }
  Settings settings;
  settings.options.metric = ParseMetric(args.String("--metric", "l1"));
  settings.options.evaluator = ParseEvaluator(args.String("--evaluator", kDefaultEvaluator));
  settings.mu = args.Double("--mu", 0.5);
  settings.cone_edges = args.Int("--cone-edges", 8);
  {
    GraspModel check;
    check.mu = settings.mu;
    check.cone_edges = settings.cone_edges;
    std::string why;
    if (!check.IsValid(&why)) throw InputError(why);
  }
  std::optional<TriangleMesh> mesh;
  if (const auto path = args.Value("--mesh")) {
    mesh.emplace(LoadMesh(*path));
    settings.mesh = &*mesh;
  }

  const std::string path = args.positionals().empty() ? "-" : args.positionals()[0];
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path);
    if (!file) throw InputError(path + ": cannot open for reading");
    in = &file;
  }
  bool failed = false;
  std::string text;
  for (long number = 1;; ++number) {
    const LineRead read = ReadLine(*in, &text);
    if (read == LineRead::kEnd) break;
    json out;
    if (read == LineRead::kTooLong) {
      out = {{"error", "line " + std::to_string(number) + ": longer than " +
                           std::to_string(kMaxLineBytes) + " bytes"}};
    } else if (text.find_first_not_of(" \t\r") == std::string::npos) {
      continue;
    } else {
      try {
        out = Evaluate(json::parse(text), settings);
      } catch (const json::parse_error& e) {
        out = {{"error", "line " + std::to_string(number) + ": invalid JSON: " + e.what()}};
      } catch (const std::exception& e) {
        out = {{"error", "line " + std::to_string(number) + ": " + e.what()}};
      }
    }
    failed = failed || out.contains("error");
    // A message may quote the line's bytes: invalid UTF-8 in it is replaced, not fatal.
    std::cout << out.dump(-1, ' ', false, json::error_handler_t::replace) << "\n";
  }
  if (in->bad()) throw InputError(path + ": read error");
  std::cout.flush();
  return failed ? 1 : 0;
}

}  // namespace

TRIGRASP_COMMAND(quality, "quality", "Ferrari-Canny Q of grasps given as JSON Lines", RunQuality);

}  // namespace trigrasp::cli
