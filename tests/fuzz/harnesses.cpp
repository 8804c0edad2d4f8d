#include "harnesses.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "app/mesh_input.h"
#include "app/planning_options.h"
#include "app/quality_lines.h"
#include "cli/flags.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/read_soup.h"
#include "trigrasp/mesh/triangle_mesh.h"
#if TRIGRASP_FUZZ_CLOUD
#include "cloud/point_cloud.h"
#endif

namespace trigrasp::fuzz {
namespace {

namespace fs = std::filesystem;

// A folder of this process's own for the files the parsers read, removed at exit.
struct ScratchDir {
  std::string path =
      (fs::temp_directory_path() / ("trigrasp-fuzz-" + std::to_string(getpid()))).string();
  ScratchDir() { fs::create_directories(path); }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

const std::string& Scratch() {
  static const ScratchDir dir;
  return dir.path;
}

std::string WriteScratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = Scratch() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// A mesh's invariants: what every consumer of a TriangleMesh relies on.
std::string CheckMesh(const TriangleMesh& mesh) {
  const int nf = mesh.num_faces();
  if (nf < 1) return "a mesh with no faces";
  for (int f = 0; f < nf; ++f) {
    if (!(std::abs(mesh.face_normals().row(f).norm() - 1.0) < 1e-9))
      return "face " + std::to_string(f) + " has a normal of length " +
             std::to_string(mesh.face_normals().row(f).norm());
    for (int e = 0; e < 3; ++e) {
      const int g = mesh.neighbours()(f, e);
      if (g == kNoFace) continue;
      if (g < 0 || g >= nf) return "neighbour out of range";
      const auto back = mesh.neighbours().row(g);
      if (back(0) != f && back(1) != f && back(2) != f) return "neighbours are not symmetric";
    }
    if (f > 0 && mesh.area_cdf()(f) < mesh.area_cdf()(f - 1)) return "area_cdf decreases";
  }
  if (mesh.area_cdf()(nf - 1) != 1.0) return "area_cdf does not end at 1";
  if (!mesh.center_of_mass().allFinite()) return "centre of mass not finite";
  if (!std::isfinite(mesh.max_radius()) || !(mesh.max_radius() > 0.0))
    return "max_radius not finite and positive";
  return "";
}

// A mesh file of format `ext`: the loader accepts it with the mesh's invariants or refuses it in
// words, with the repairs (and closing holes) and without them (strict; what strict accepts the
// repairs accept too), and the one-pass reader, when it reads it, reads exactly what the
// reference reads.
std::string Mesh(const std::uint8_t* data, std::size_t size, const char* ext, const char* format) {
  const std::string path = WriteScratch(std::string("input.") + ext, data, size);
  std::string problem;
  LoadOptions strict, fill;
  strict.strict = true;
  fill.fill_holes = true;
  bool strict_accepts = false, repair_accepts = false;
  try {
    problem = CheckMesh(LoadMesh(path, {}, strict));
    strict_accepts = true;
  } catch (const InputError&) {
  }
  if (!problem.empty()) return "strict: " + problem;
  try {
    problem = CheckMesh(LoadMesh(path));
    repair_accepts = true;
  } catch (const InputError&) {
  }
  if (!problem.empty()) return problem;
  if (strict_accepts && !repair_accepts) return "strict accepts a file the repair refuses";
  if (repair_accepts) {
    try {
      problem = CheckMesh(LoadMesh(path, {}, fill));
    } catch (const InputError& e) {
      return std::string("closing holes refuses a file the repair accepts: ") + e.what();
    }
    if (!problem.empty()) return "fill_holes: " + problem;
  }
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::optional<PolygonSoup> fast;
  try {
    fast = internal::ReadPolygonSoupFast(bytes, format);
  } catch (const InputError& e) {
    return std::string("the one pass threw instead of deferring: ") + e.what();
  }
  if (!fast) return "";
  try {
    const PolygonSoup reference = internal::ReadPolygonSoupReference(path);
    if (reference.points != fast->points) return "one pass and reference read different points";
    if (reference.starts != fast->starts || reference.indices != fast->indices)
      return "one pass and reference read different polygons";
    if (reference.line_elements_ignored != fast->line_elements_ignored ||
        reference.point_elements_ignored != fast->point_elements_ignored)
      return "one pass and reference counted different line or point elements";
  } catch (const InputError& e) {
    return std::string("the one pass read a file the reference refuses: ") + e.what();
  }
  return "";
}

std::string MeshOff(const std::uint8_t* d, std::size_t n) { return Mesh(d, n, "off", "OFF"); }
std::string MeshObj(const std::uint8_t* d, std::size_t n) { return Mesh(d, n, "obj", "OBJ"); }
std::string MeshStl(const std::uint8_t* d, std::size_t n) { return Mesh(d, n, "stl", "STL"); }
std::string MeshPly(const std::uint8_t* d, std::size_t n) { return Mesh(d, n, "ply", "PLY"); }

const char* const kCube =
    "OFF\n8 6 0\n-1 -1 -1\n1 -1 -1\n-1 1 -1\n1 1 -1\n-1 -1 1\n1 -1 1\n-1 1 1\n1 1 1\n"
    "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";

const std::string& CubePath() {
  static const std::string path =
      WriteScratch("cube.off", reinterpret_cast<const std::uint8_t*>(kCube), std::strlen(kCube));
  return path;
}

const TriangleMesh& CubeMesh() {
  static const TriangleMesh mesh = LoadMesh(CubePath());
  return mesh;
}

// A patch file beside the cube: read or refused in words.
std::string Patches(const std::uint8_t* d, std::size_t n) {
  const std::string path = WriteScratch("input.patches.json", d, n);
  try {
    const app::MeshInput input = app::LoadMeshInput(CubePath(), path);
    if (static_cast<int>(input.mesh.patch_ids().size()) != input.mesh.num_faces() &&
        !input.mesh.patch_ids().empty())
      return "patch ids do not match the faces";
  } catch (const InputError&) {
  }
  return "";
}

double LargestNumber(const nlohmann::json& j) {
  if (j.is_number()) return std::abs(j.get<double>());
  double m = 0.0;
  if (j.is_array() || j.is_object())
    for (const auto& item : j) m = std::max(m, LargestNumber(item));
  return m;
}

// One line of a quality batch: never an exception, and where the fast evaluator answers a small
// wrench set, the qhull reference gives the same Q.
std::string QualityLine(const std::uint8_t* d, std::size_t n) {
  if (n == 0) return "";
  const bool with_mesh = d[0] & 1;
  const bool linf = d[0] & 2;
  const std::string text(reinterpret_cast<const char*>(d) + 1, n - 1);
  app::QualitySettings settings;
  if (with_mesh) settings.mesh = &CubeMesh();
  settings.model.metric = linf ? Metric::kLinf : Metric::kL1;
  const nlohmann::json fast = app::QualityOfLine(text, 1, settings);
  if (!fast.is_object()) return "the output is not an object";
  if (fast.contains("error")) {
    if (!fast["error"].is_string()) return "the error is not a string";
    return "";
  }
  if (!fast.contains("q") || !fast["q"].is_number()) return "no q in " + fast.dump();
  if (linf) return "";
  const nlohmann::json line = nlohmann::json::parse(text, nullptr, false);
  if (!line.is_object() || !line.contains("wrenches") || line["wrenches"].size() > 64) return "";
  settings.evaluator = Evaluator::kQhull;
  const nlohmann::json reference = app::QualityOfLine(text, 1, settings);
  if (reference.contains("error")) return "";
  const double scale = LargestNumber(line["wrenches"]);
  const double qf = fast["q"].get<double>(), qr = reference["q"].get<double>();
  if (!(std::abs(qf - qr) <= 1e-8 * scale))
    return "fast q " + std::to_string(qf) + " but qhull q " + std::to_string(qr);
  return "";
}

// Parses and validates a command line with the flags of `table`; the options validated pass the
// library's own checks.
template <typename Setup>
std::string ParseAndCheck(const std::vector<std::string>& argv, Setup* setup,
                          app::OptionTable table) {
  try {
    const cli::FlagTable flags(&table);
    const cli::Args args = flags.Parse(argv);
    if (args.help()) return "";
    flags.Validate(args);
  } catch (const InputError&) {
    return "";
  }
  std::string why;
  if (!setup->planner.IsValid(&why)) return "validated planner options are invalid: " + why;
  if (!setup->model.IsValid(&why)) return "validated grasp model options are invalid: " + why;
  return "";
}

// A command line of plan, sample or plan-jaw (the arguments NUL-separated, the first byte picking
// the command): parsed and validated, or refused in words.
std::string Options(const std::uint8_t* d, std::size_t n) {
  if (n == 0) return "";
  std::vector<std::string> argv;
  std::string arg;
  for (std::size_t i = 1; i < n; ++i) {
    if (d[i] == 0) {
      argv.push_back(arg);
      arg.clear();
    } else {
      arg += static_cast<char>(d[i]);
    }
  }
  argv.push_back(arg);
  if (argv.size() > 64) return "";
  if (d[0] % 3 == 0) {
    app::PlanSetup setup;
    return ParseAndCheck(argv, &setup, app::PlanTable(&setup));
  }
  if (d[0] % 3 == 1) {
    app::SampleSetup setup;
    return ParseAndCheck(argv, &setup, app::SampleTable(&setup));
  }
  app::JawSetup setup;
  return ParseAndCheck(argv, &setup, app::JawTable(&setup));
}

#if TRIGRASP_FUZZ_CLOUD
std::string Cloud(const std::uint8_t* d, std::size_t n) {
  if (n == 0) return "";
  const std::string path = WriteScratch(d[0] & 1 ? "input.ply" : "input.pcd", d + 1, n - 1);
  try {
    const Eigen::MatrixX3d P = cloud::LoadPointCloud(path);
    if (P.rows() == 0) return "a cloud with no points";
    if (!P.allFinite()) return "a cloud with non-finite points";
  } catch (const InputError&) {
  }
  return "";
}
#endif

// Runs a harness, turning an exception it lets through into a finding.
template <std::string (*Run)(const std::uint8_t*, std::size_t)>
std::string Guarded(const std::uint8_t* d, std::size_t n) {
  try {
    return Run(d, n);
  } catch (const std::exception& e) {
    return std::string("uncaught exception: ") + e.what();
  }
}

}  // namespace

const std::vector<Harness>& Harnesses() {
  static const std::vector<Harness> harnesses = {
    {"mesh_off", Guarded<MeshOff>},
    {"mesh_obj", Guarded<MeshObj>},
    {"mesh_stl", Guarded<MeshStl>},
    {"mesh_ply", Guarded<MeshPly>},
    {"patches", Guarded<Patches>},
    {"quality", Guarded<QualityLine>},
    {"options", Guarded<Options>},
#if TRIGRASP_FUZZ_CLOUD
    {"cloud", Guarded<Cloud>},
#endif
  };
  return harnesses;
}

const Harness& HarnessNamed(const std::string& name) {
  for (const Harness& h : Harnesses())
    if (name == h.name) return h;
  std::fprintf(stderr, "no fuzzing harness named %s\n", name.c_str());
  std::abort();
}

}  // namespace trigrasp::fuzz
