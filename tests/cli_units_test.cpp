// The mesh's options and the episode's bounds through the command line: --units (a millimetre
// copy plans the metre mesh's grasp; the unit-mismatch warning), --strict and --fill-holes and
// info's report of the repairs, --max-evaluations and --time-limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "trigrasp/format_number.h"
#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp {
namespace {

using testing_cli::CliRun;
using testing_cli::RunTrigrasp;
using testing_cli::TempDir;

const std::string kMeshes = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/";

nlohmann::json RunOk(const std::string& dir, const std::string& args, std::string* err = nullptr) {
  const CliRun run = RunTrigrasp(dir, args);
  EXPECT_EQ(run.exit_code, 0) << args << "\n" << run.err;
  if (err != nullptr) *err = run.err;
  return nlohmann::json::parse(run.out);
}

// The mesh of `name` (datasets/meshes) with every coordinate times `factor`, as an OFF file of
// full precision in `dir`; its faces in the loaded mesh's order.
std::string ScaledCopy(const std::string& dir, const std::string& name, double factor) {
  const TriangleMesh mesh = LoadMesh(kMeshes + name + ".off");
  const std::string path = dir + "/" + name + "_scaled.off";
  std::ofstream out(path);
  out << "OFF\n" << mesh.num_vertices() << " " << mesh.num_faces() << " 0\n";
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    for (int k = 0; k < 3; ++k) out << FormatFull(mesh.vertices()(v, k) * factor) << " ";
    out << "\n";
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out << "3 " << mesh.faces()(f, 0) << " " << mesh.faces()(f, 1) << " " << mesh.faces()(f, 2)
        << "\n";
  }
  return path;
}

// The same grasp: the same faces, and barycentric coordinates, positions and q equal to the
// rounding that scaling by 1000 and back by 1e-3 leaves (a few units in the last place of each
// coordinate, which the walk carries into its sums).
void ExpectSameGrasp(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_EQ(a["contacts"].size(), b["contacts"].size());
  ASSERT_FALSE(a["contacts"].empty());
  for (std::size_t i = 0; i < a["contacts"].size(); ++i) {
    const nlohmann::json &ca = a["contacts"][i], &cb = b["contacts"][i];
    EXPECT_EQ(ca["face"], cb["face"]) << "contact " << i;
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(ca["bary"][k].get<double>(), cb["bary"][k].get<double>(), 1e-9);
    }
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(ca["p"][k].get<double>(), cb["p"][k].get<double>(), 1e-10);
  }
  const double qa = a["q"], qb = b["q"];
  EXPECT_NEAR(qa, qb, 1e-9 * std::abs(qa));
  EXPECT_EQ(a["evaluations"], b["evaluations"]);
}

TEST(CliUnits, MillimetreCopyWithUnitsMmPlansTheMetreGrasp) {
  const std::string dir = TempDir();
  for (const char* name : {"joystick", "c_shape"}) {
    const std::string mm = ScaledCopy(dir, name, 1000.0);
    const std::string common = " --seed 3 --K 50 --restarts 4 --threads 1";
    const nlohmann::json metre = RunOk(dir, "plan '" + kMeshes + name + ".off'" + common);
    const nlohmann::json milli = RunOk(dir, "plan '" + mm + "' --units mm" + common);
    SCOPED_TRACE(name);
    ExpectSameGrasp(metre, milli);
    EXPECT_EQ(milli["mesh_input"]["units"], "mm");
    EXPECT_EQ(milli["mesh_input"]["scale"], 0.001);
    EXPECT_EQ(milli["settings"]["units"], "mm");
    EXPECT_EQ(metre["mesh_input"]["units"], "m");
    EXPECT_EQ(metre["mesh_input"]["scale"], 1.0);
  }
  // The jaw's lengths are metres: an 8 cm jaw holds the 5 cm cube read from millimetres.
  const std::string cube_mm = ScaledCopy(dir, "cube", 1000.0);
  const std::string jaw = " --max-width 0.08 --seed 2 --K 40 --restarts 3 --threads 1";
  const nlohmann::json metre = RunOk(dir, "plan-jaw '" + kMeshes + "cube.off'" + jaw);
  const nlohmann::json milli = RunOk(dir, "plan-jaw '" + cube_mm + "' --units mm" + jaw);
  ExpectSameGrasp(metre, milli);
  EXPECT_NEAR(milli["width"].get<double>(), metre["width"].get<double>(), 1e-9);
  EXPECT_NEAR(metre["width"].get<double>(), 0.05, 1e-5);  // across the cube, palm or not
}

TEST(CliUnits, AForgottenUnitIsNamedOnStderrAndInTheRecord) {
  const std::string dir = TempDir();
  const std::string cube_mm = ScaledCopy(dir, "cube", 1000.0);  // 50 across, read as metres
  std::string err;
  const nlohmann::json big =
      RunOk(dir, "plan-jaw '" + cube_mm + "' --max-width 0.08 --K 20 --restarts 2", &err);
  const std::string text = "the mesh is 50 m across; is it in mm? (--units mm)";
  EXPECT_NE(err.find("trigrasp: warning: " + text + "\n"), std::string::npos) << err;
  EXPECT_EQ(big["units_warning"], text);
  EXPECT_EQ(big["termination"], "no_admissible_grasp");
  // The metre cube read as millimetres: far smaller than the fingers.
  const nlohmann::json small = RunOk(
      dir, "plan-jaw '" + kMeshes + "cube.off' --units mm --max-width 0.08 --K 20 --restarts 2",
      &err);
  EXPECT_EQ(small["units_warning"], "the mesh is 5e-05 m across; is it in m? (--units m)");
  // A hand's reach far below every extent: plan with --max-span.
  const nlohmann::json span =
      RunOk(dir, "plan '" + cube_mm + "' --max-span 0.1 --K 20 --restarts 2", &err);
  EXPECT_EQ(span["units_warning"], text);
  // No warning where the sizes agree, and none without a hand's size.
  for (const std::string& args :
       {"plan-jaw '" + kMeshes + "cube.off' --max-width 0.08 --K 20 --restarts 2",
        "plan '" + cube_mm + "' --K 20 --restarts 2",
        "plan '" + cube_mm + "' --units mm --max-span 0.1 --K 20 --restarts 2"}) {
    const nlohmann::json r = RunOk(dir, args, &err);
    EXPECT_FALSE(r.contains("units_warning")) << args;
    EXPECT_EQ(err.find("warning"), std::string::npos) << args << "\n" << err;
  }
}

TEST(CliUnits, UnitsOutsideTheListAreRefusedNamingTheFlag) {
  const CliRun run = RunTrigrasp(TempDir(), "plan '" + kMeshes + "cube.off' --units km");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "trigrasp: error: --units: expected m, cm, mm or in, got 'km'\n");
}

// The cube of datasets/meshes with a fin on the edge of its first face's first two corners.
std::string CubeWithFin(const std::string& dir, int* a, int* b) {
  const TriangleMesh cube = LoadMesh(kMeshes + "cube.off");
  const std::string path = dir + "/fin.off";
  std::ofstream out(path);
  out << "OFF\n" << cube.num_vertices() + 1 << " " << cube.num_faces() + 1 << " 0\n";
  for (int v = 0; v < cube.num_vertices(); ++v) {
    out << FormatFull(cube.vertices()(v, 0)) << " " << FormatFull(cube.vertices()(v, 1)) << " "
        << FormatFull(cube.vertices()(v, 2)) << "\n";
  }
  out << "0.5 0.5 0.5\n";  // the fin's tip, outside the cube of 0.05
  for (int f = 0; f < cube.num_faces(); ++f) {
    out << "3 " << cube.faces()(f, 0) << " " << cube.faces()(f, 1) << " " << cube.faces()(f, 2)
        << "\n";
  }
  *a = cube.faces()(0, 0);
  *b = cube.faces()(0, 1);
  out << "3 " << *a << " " << *b << " " << cube.num_vertices() << "\n";
  return path;
}

TEST(CliMesh, StrictRefusesTheNonManifoldEdgeTheRepairSplitsAndInfoReports) {
  const std::string dir = TempDir();
  int a = 0, b = 0;
  const std::string fin = CubeWithFin(dir, &a, &b);
  const CliRun strict = RunTrigrasp(dir, "info '" + fin + "' --strict");
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_EQ(strict.err, "trigrasp: error: " + fin +
                            ": 1 non-manifold edge(s) (shared by more than two faces), e.g. the "
                            "edge between vertices " +
                            std::to_string(std::min(a, b)) + " and " +
                            std::to_string(std::max(a, b)) + "\n");
  const CliRun plan = RunTrigrasp(dir, "plan '" + fin + "' --strict --K 20 --restarts 2");
  EXPECT_EQ(plan.exit_code, 2);
  EXPECT_EQ(plan.err, strict.err);

  const nlohmann::json info = RunOk(dir, "info '" + fin + "'");
  EXPECT_EQ(info["repairs"]["non_manifold_edges_split"], 1);
  EXPECT_EQ(info["repairs"]["duplicate_faces_dropped"], 0);
  EXPECT_EQ(info["components"], 2);
  EXPECT_FALSE(info["closed"]);  // the fin is a sheet
  EXPECT_EQ(info["boundary_edges"], 3);
  EXPECT_EQ(info["units"], "m");
  EXPECT_EQ(info["scale"], 1.0);
  // A plan on it carries the same counts.
  const nlohmann::json r = RunOk(dir, "plan '" + fin + "' --K 20 --restarts 2");
  EXPECT_EQ(r["mesh_input"]["repairs"]["non_manifold_edges_split"], 1);
  EXPECT_FALSE(r["settings"].contains("strict"));  // the default: not written
}

// The sphere without one triangle: open, its centre of mass the surface's; --fill-holes closes
// the small hole (with one triangle, the one removed) and gives back the solid's volume and centre.
TEST(CliMesh, InfoSaysWhoseCentreOfMassAnOpenMeshHas) {
  const std::string dir = TempDir();
  const TriangleMesh sphere = LoadMesh(kMeshes + "sphere.off");
  const std::string path = dir + "/open.off";
  {
    std::ofstream out(path);
    out << "OFF\n" << sphere.num_vertices() << " " << sphere.num_faces() - 1 << " 0\n";
    for (int v = 0; v < sphere.num_vertices(); ++v) {
      out << FormatFull(sphere.vertices()(v, 0)) << " " << FormatFull(sphere.vertices()(v, 1))
          << " " << FormatFull(sphere.vertices()(v, 2)) << "\n";
    }
    for (int f = 1; f < sphere.num_faces(); ++f) {
      out << "3 " << sphere.faces()(f, 0) << " " << sphere.faces()(f, 1) << " "
          << sphere.faces()(f, 2) << "\n";
    }
  }
  const nlohmann::json open = RunOk(dir, "info '" + path + "'");
  EXPECT_FALSE(open["closed"]);
  EXPECT_EQ(open["center_of_mass_basis"], "area");
  EXPECT_TRUE(open["volume"].is_null());
  EXPECT_EQ(open["repairs"]["holes"], 1);
  ASSERT_TRUE(open.contains("notes"));
  EXPECT_EQ(open["notes"][0],
            "open mesh (1 hole): the centre of mass and the torque origin are the area centroid "
            "of its surface, not of a solid (--fill-holes closes small holes for them)");
  const nlohmann::json filled = RunOk(dir, "info '" + path + "' --fill-holes");
  EXPECT_FALSE(filled["closed"]);  // the planner's faces are the file's
  EXPECT_EQ(filled["center_of_mass_basis"], "volume_filled_holes");
  EXPECT_EQ(filled["repairs"]["holes_filled"], 1);
  ASSERT_TRUE(filled["volume"].is_number());
  EXPECT_NEAR(filled["volume"].get<double>(), *sphere.volume(), 1e-12 * *sphere.volume());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(filled["center_of_mass"][k].get<double>(), sphere.center_of_mass()(k), 1e-15);
  }
  EXPECT_EQ(filled["notes"][0],
            "open mesh (1 hole): the centre of mass and the torque origin are those of the volume "
            "its holes, closed by --fill-holes, enclose");
  // A closed mesh has no note.
  const nlohmann::json closed = RunOk(dir, "info '" + kMeshes + "sphere.off'");
  EXPECT_FALSE(closed.contains("notes"));
  EXPECT_EQ(closed["center_of_mass_basis"], "volume");
}

// The record without its wall times.
nlohmann::json WithoutTimes(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("seconds");
    for (auto& [key, value] : j.items()) value = WithoutTimes(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = WithoutTimes(value);
  }
  return j;
}

TEST(CliBounds, MaxEvaluationsBoundsTheEpisodeDeterministically) {
  const std::string dir = TempDir();
  const std::string mesh = "'" + kMeshes + "joystick.off' --seed 5 --K 100 --restarts 10";
  const nlohmann::json free = RunOk(dir, "plan " + mesh + " --threads 1");
  ASSERT_GT(free["evaluations"].get<long>(), 1000);  // what the bound cuts
  const long bound = 700;
  const std::string bounded = "plan " + mesh + " --max-evaluations " + std::to_string(bound);
  const nlohmann::json one = RunOk(dir, bounded + " --threads 1");
  const nlohmann::json two = RunOk(dir, bounded + " --threads 2");
  EXPECT_LE(one["evaluations"].get<long>(), bound);
  EXPECT_EQ(one["termination"], "evaluation_limit");
  EXPECT_NE(one["message"].get<std::string>().find("the evaluation bound (700 evaluations) ended "
                                                   "restarts"),
            std::string::npos);
  // The same seed, the same result, on any number of threads.
  nlohmann::json a = WithoutTimes(one), b = WithoutTimes(two);
  a["settings"].erase("threads");
  b["settings"].erase("threads");
  EXPECT_EQ(a, b);
  // The K phase whole (100 draws), then 60 evaluations per restart; each restart is the free
  // run's walk cut short, so it ends no higher, and the plan's q is the best of the restarts.
  double best = -INFINITY;
  for (int r = 0; r < 10; ++r) {
    const nlohmann::json& rb = one["restarts"][r];
    const nlohmann::json& rf = free["restarts"][r];
    EXPECT_LE(rb["evaluations"].get<long>(), 60) << "restart " << r;
    EXPECT_LE(rb["q"].get<double>(), rf["q"].get<double>()) << "restart " << r;
    if (rb["draws"] == rf["draws"]) {
      EXPECT_EQ(rb["start_q"], rf["start_q"]);
    }
    if (rb["evaluations"] == rf["evaluations"]) {
      EXPECT_EQ(rb["q"], rf["q"]) << "restart " << r;
    } else {
      EXPECT_EQ(rb["termination"], "evaluation_limit") << "restart " << r;
    }
    best = std::max(best, rb["q"].get<double>());
  }
  EXPECT_EQ(one["q"].get<double>(), best);
  // A bound above what the episode takes changes nothing.
  nlohmann::json loose =
      WithoutTimes(RunOk(dir, "plan " + mesh + " --threads 1 --max-evaluations 1000000"));
  nlohmann::json unbounded = WithoutTimes(free);
  EXPECT_EQ(loose["termination"], "completed");
  loose["settings"].erase("max_evaluations");
  unbounded["settings"].erase("max_evaluations");
  EXPECT_EQ(loose, unbounded);
}

TEST(CliBounds, MaxEvaluationsBoundsTheJawAndItsPolish) {
  const std::string dir = TempDir();
  const std::string jaw = "plan-jaw '" + kMeshes +
                          "teapot.off' --max-width 0.2 --seed 1 --K 50 "
                          "--restarts 4 --threads 2";
  const nlohmann::json free = RunOk(dir, jaw);
  ASSERT_GT(free["evaluations"].get<long>(), 150);
  const nlohmann::json bounded = RunOk(dir, jaw + " --max-evaluations 100");
  EXPECT_LE(bounded["evaluations"].get<long>(), 100);
  EXPECT_EQ(bounded["termination"], "evaluation_limit");
  ASSERT_EQ(bounded["contacts"].size(), 2u);  // the best grasp so far
}

// With --polish the bound covers the polish too: the walks share half of what the K phase leaves
// (beyond one evaluation per restart), the polish gets the rest, and it takes steps and hops while
// that allows. Both efforts: never more evaluations than the bound, the same result on 1 and 2
// threads, and hops under the bound; a bound above what the episode takes changes nothing.
TEST(CliBounds, MaxEvaluationsBoundsThePolishWhichHopsWithinIt) {
  const std::string dir = TempDir();
  const std::string mesh = "plan '" + kMeshes + "joystick.off' --seed 5 --K 100 --restarts 10";
  for (const std::string effort : {"fast", "thorough"}) {
    SCOPED_TRACE(effort);
    const std::string polish = mesh + " --polish --polish-effort " + effort;
    const nlohmann::json free = RunOk(dir, polish + " --threads 1");
    const long bound = 1500;
    ASSERT_GT(free["evaluations"].get<long>(), bound);  // what the bound cuts
    const std::string bounded = polish + " --max-evaluations " + std::to_string(bound);
    const nlohmann::json one = RunOk(dir, bounded + " --threads 1");
    const nlohmann::json two = RunOk(dir, bounded + " --threads 2");
    EXPECT_LE(one["evaluations"].get<long>(), bound);
    EXPECT_EQ(one["termination"], "evaluation_limit");
    long evaluations = 100, hops = 0, polished = 0;
    for (const nlohmann::json& r : one["restarts"]) {
      evaluations += r["evaluations"].get<long>();
      if (!r.contains("polish")) continue;
      ++polished;
      hops += r["polish"]["hops"].get<long>();
      EXPECT_LE(r["polish"]["evaluations"].get<long>(), r["evaluations"].get<long>());
    }
    EXPECT_EQ(evaluations, one["evaluations"].get<long>());  // the K phase and the restarts
    EXPECT_GT(polished, 0);
    EXPECT_GT(hops, 0);
    nlohmann::json a = WithoutTimes(one), b = WithoutTimes(two);
    a["settings"].erase("threads");
    b["settings"].erase("threads");
    EXPECT_EQ(a, b);
    nlohmann::json loose =
        WithoutTimes(RunOk(dir, polish + " --threads 1 --max-evaluations 1000000"));
    nlohmann::json unbounded = WithoutTimes(free);
    EXPECT_EQ(loose["termination"], "completed");
    loose["settings"].erase("max_evaluations");
    EXPECT_EQ(loose, unbounded);
  }
}

TEST(CliBounds, BoundsOutOfRangeAreRefusedNamingTheFlag) {
  const std::string dir = TempDir();
  const std::string cube = "plan '" + kMeshes + "cube.off' --K 20 --restarts 2";
  CliRun run = RunTrigrasp(dir, cube + " --max-evaluations 21");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "trigrasp: error: --max-evaluations: max_evaluations must be 0 (no bound) or at least "
            "K + restarts = 22 (the K phase is evaluated whole, then each restart evaluates its "
            "start), got 21\n");
  run = RunTrigrasp(dir, cube + " --time-limit -1");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "trigrasp: error: --time-limit: time_limit must be finite and >= 0 seconds (0: no "
            "limit), got -1\n");
}

// A time limit that has passed before the K phase's first grasp: no restart begins, and the plan
// says why. (Where a limit stops a walk depends on the machine; this one cannot be met.)
TEST(CliBounds, APassedTimeLimitEndsThePlanWithItsTermination) {
  const nlohmann::json r =
      RunOk(TempDir(), "plan '" + kMeshes + "joystick.off' --K 100 --restarts 4 --time-limit 1e-9");
  EXPECT_EQ(r["termination"], "time_limit");
  EXPECT_EQ(r["message"],
            "the time limit (1e-09 s) passed in the K phase, after 0 of its 100 random grasps "
            "evaluated; no restart began, so there is no grasp");
  EXPECT_TRUE(r["contacts"].empty());
}

// The time limit interrupts a long search: a K phase of a million random grasps (far more than
// a second's work) ends when the limit passes, before it has evaluated them all, with the time
// limit's termination and no grasp.
TEST(CliBounds, TheTimeLimitInterruptsTheKPhase) {
  const nlohmann::json r = RunOk(
      TempDir(), "plan '" + kMeshes + "joystick.off' --K 1000000 --restarts 2 --time-limit 0.5");
  EXPECT_EQ(r["termination"], "time_limit");
  EXPECT_LT(r["evaluations"].get<long>(), 1000000);
  EXPECT_NE(r["message"].get<std::string>().find("passed in the K phase"), std::string::npos);
  EXPECT_TRUE(r["restarts"].empty());
}

}  // namespace
}  // namespace trigrasp
