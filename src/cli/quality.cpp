// `trigrasp quality`: Ferrari-Canny Q of grasps given as JSON Lines.
#include <Eigen/Core>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/quality_lines.h"
#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

using nlohmann::json;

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
    "\nLengths are in metres: the mesh and the lines' lengths are scaled to metres as they are\n"
    "read (--units). Bad input (a bad option, an unreadable FILE or MESH): one line\n"
    "'trigrasp: error: ...' on stderr, exit code 2.\n";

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
  app::QualitySettings settings;
  app::OptionTable options = app::QualityTable(&settings);
  const FlagTable flags(&options);
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kHelp << flags.Help() << kHelpFooter;
    return 0;
  }
  if (args.positionals().size() > 1) {
    throw InputError("expected at most one input FILE, got " +
                     std::to_string(args.positionals().size()));
  }
  flags.Validate(args);
  std::optional<app::MeshInput> mesh;
  if (!settings.mesh_path.empty()) {
    mesh.emplace(app::LoadMeshInput(settings.mesh_path, "", settings.input));
    settings.mesh = &mesh->mesh;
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
      out = app::QualityOfLine(text, number, settings);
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
