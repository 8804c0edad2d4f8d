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
#include "cli/flags.h"
#include "cli/plan_common.h"
#include "cli/quality_lines.h"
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
    "usage: trigrasp quality [--mesh MESH] [OPTIONS] [FILE|-]\n\n"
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
    "scales with the wrenches over the whole finite range of double.\n\n";

const char* const kHelpFooter =
    "\nLengths are in mesh units: the units of the coordinates. Bad input (a bad option, an\n"
    "unreadable FILE or MESH): one line 'trigrasp: error: ...' on stderr, exit code 2.\n";

// The flags of `quality`, each setting its field of *settings (and *mesh_path).
std::vector<Flag> QualityFlags(QualitySettings* settings, std::optional<std::string>* mesh_path) {
  QualitySettings& s = *settings;
  std::vector<Flag> grasps = {
      {"--mesh",
       "MESH",
       {},
       "OFF/OBJ/STL/PLY mesh of face/bary contacts, and of c and rho for every contacts line",
       [mesh_path](const Args& a, const std::string& f) { *mesh_path = a.Value(f); }},
  };
  std::vector<Flag> model = {
      {"--mu",
       "X",
       {},
       "friction coefficient in [0, 100] (default 0.5)",
       [&s](const Args& a, const std::string& f) { s.mu = a.Double(f, s.mu); }},
      {"--cone-edges",
       "M",
       {},
       "edges of each polyhedral friction cone, 3 to 256 (default 8)",
       [&s](const Args& a, const std::string& f) { s.cone_edges = a.Int(f, s.cone_edges); }},
      {"--metric",
       "l1|linf",
       {},
       "Q on all cone edges (l1, the paper's, default) or on the Minkowski sum of the cones "
       "(linf)",
       [&s](const Args& a, const std::string& f) {
         s.options.metric = ParseMetric(a.String(f, ""));
       }},
      {"--contact",
       "hard|soft",
       {},
       "contacts lines: point contacts with friction (hard, default) or soft fingers, which also "
       "resist a torsion about the normal of up to gamma times the normal force",
       [&s](const Args& a, const std::string& f) {
         s.contact = ParseContactType(a.String(f, ""));
       }},
      {"--torsion",
       "G",
       {},
       "soft contacts: gamma, a length or a multiple of rho such as 0.02rho, > 0 and at most 1e6 "
       "rho (default 0.05rho; rho the line's or the mesh's torque scale)",
       [&s](const Args& a, const std::string& f) {
         s.torsion = a.String(f, "");
         TorsionOf(s.torsion, 1.0);  // its syntax; its range once a line's rho is known
       }},
  };
  std::vector<Flag> evaluation = {
      {"--evaluator",
       "fast|qhull",
       {},
       "how Q is computed: fast (exact, default) or qhull (the reference)",
       [&s](const Args& a, const std::string& f) {
         s.options.evaluator = ParseEvaluator(a.String(f, ""));
       }},
      {"--min-mu",
       "",
       {},
       "contacts lines also get \"min_mu\": the smallest mu in force closure, by bisection to "
       "1e-4 (null when no mu up to 10 is)",
       [&s](const Args&, const std::string&) { s.min_mu = true; }},
  };
  std::vector<Flag> flags = InSection("The grasps", std::move(grasps));
  for (Flag& f : InSection(kModelSection, std::move(model))) flags.push_back(std::move(f));
  for (Flag& f : InSection("The evaluation", std::move(evaluation))) flags.push_back(std::move(f));
  return flags;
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
  QualitySettings settings;
  settings.options.evaluator = ParseEvaluator(kDefaultEvaluator);
  std::optional<std::string> mesh_path;
  const FlagTable flags(QualityFlags(&settings, &mesh_path));
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kHelp << flags.Help() << kHelpFooter;
    return 0;
  }
  if (args.positionals().size() > 1) {
    throw InputError("expected at most one input FILE, got " +
                     std::to_string(args.positionals().size()));
  }
  if (!settings.torsion.empty() && settings.contact != ContactType::kSoft) {
    throw InputError("--torsion: applies to soft contacts only (--contact soft)");
  }
  {
    GraspModel check;
    check.mu = settings.mu;
    check.cone_edges = settings.cone_edges;
    std::string why;
    if (!check.IsValid(&why)) throw InputError(why);
  }
  std::optional<TriangleMesh> mesh;
  if (mesh_path) {
    mesh.emplace(LoadMesh(*mesh_path));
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
      out = QualityOfLine(text, number, settings);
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

TRIGRASP_COMMAND(quality, "quality", kMeshesAndGrasps,
                 "Ferrari-Canny Q of grasps given as JSON Lines", RunQuality);

}  // namespace trigrasp::cli
