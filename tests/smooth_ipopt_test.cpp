// The smooth baseline on Ipopt: derivatives, a known optimum on a sphere, contacts held on their
// patches, statuses for failing solves, episodes and the command line.
#include <dlfcn.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "smooth_ipopt/patch.h"
#include "smooth_ipopt/project.h"
#include "smooth_ipopt/smooth_planner.h"
#include "smooth_test_shapes.h"
#include "trigrasp/error.h"

namespace trigrasp::smooth {
namespace {

constexpr double kPi = 3.14159265358979323846;

GraspModel SphereModel() {
  GraspModel model;
  model.mu = 0.5;
  model.cone_edges = 8;
  model.torque_origin = Eigen::Vector3d::Zero();
  model.torque_scale = 1.0;
  return model;
}

// The regular tetrahedron's vertices on the unit sphere as (polar, azimuth).
std::vector<PatchContact> Tetrahedron() {
  const double polar = std::acos(-1.0 / 3.0);
  return {{0, {0.0, 0.0}},
          {0, {polar, 0.0}},
          {0, {polar, 2.0 * kPi / 3.0}},
          {0, {polar, 4.0 * kPi / 3.0}}};
}

// Both gradients (Danskin's through the patch Jacobian, and central differences of Q) against
// Ipopt's own finite differences.
class SmoothGradients : public ::testing::TestWithParam<SmoothGradient> {};

TEST_P(SmoothGradients, PassIpoptsDerivativeChecker) {
  const PatchSet set = ParsePatches(testing::SpherePatchesJson(), "sphere");
  // A generic (non-symmetric) force-closure grasp, where Q is smooth.
  std::vector<PatchContact> start = {
      {0, {0.3, 0.2}}, {0, {1.7, 0.4}}, {0, {2.0, 2.3}}, {0, {1.9, 4.4}}};
  SmoothOptions options;
  options.gradient = GetParam();
  options.derivative_test = true;
  options.max_iterations = 0;
  const SmoothSolveResult r = OptimizeOnPatches(set, start, SphereModel(), options);
  EXPECT_GT(r.start_q, 0.0);
  EXPECT_THAT(r.derivative_report, ::testing::HasSubstr("Starting derivative checker"));
  EXPECT_TRUE(r.derivative_ok) << r.derivative_report;

  // The cube's planes too (constant Jacobian of the polygon constraints included).
  const PatchSet cube = ParsePatches(testing::CubePatchesJson(), "cube");
  std::vector<PatchContact> on_cube = {
      {10, {0.7, 1.1}}, {11, {1.3, 0.6}}, {12, {0.4, 1.5}}, {13, {1.6, 0.9}}};
  const SmoothSolveResult rc =
      OptimizeOnPatches(cube, on_cube, MeshGraspModel(testing::CubeMesh(), 0.5, 8), options);
  EXPECT_TRUE(rc.derivative_ok) << rc.derivative_report;
}

INSTANTIATE_TEST_SUITE_P(BothGradients, SmoothGradients,
                         ::testing::Values(SmoothGradient::kAnalytic,
                                           SmoothGradient::kFiniteDifference),
                         [](const auto& info) {
                           return std::string(SmoothGradientName(info.param));
                         });

TEST(OptimizeOnPatches, ReachesTheTetrahedronOnASphereFromAPerturbedStart) {
  const PatchSet set = ParsePatches(testing::SpherePatchesJson(), "sphere");
  SmoothOptions options;
  options.max_iterations = 60;
  const double q_tet = PatchGraspQuality(set, Tetrahedron(), SphereModel(), options);
  ASSERT_GT(q_tet, 0.0);
  std::vector<PatchContact> start = Tetrahedron();
  const double offsets[4][2] = {{0.25, 0.0}, {-0.2, 0.3}, {0.15, -0.25}, {0.2, 0.2}};
  for (int i = 0; i < 4; ++i) start[i].uv += Eigen::Vector2d(offsets[i][0], offsets[i][1]);
  const SmoothSolveResult r = OptimizeOnPatches(set, start, SphereModel(), options);
  EXPECT_LT(r.start_q, q_tet - 0.02);
  // The tetrahedron is a good grasp but not the optimum of L1 Q here: Ipopt must reach at least
  // its quality (within 0.2%) and stay a force-closure grasp on the sphere.
  EXPECT_GE(r.q, q_tet * (1.0 - 2e-3)) << SolveStatusName(r.status) << " " << r.ipopt_status;
  EXPECT_TRUE(r.force_closure);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(r.evaluations, r.iterations);
  for (const PatchContact& c : r.contacts) {
    EXPECT_NEAR(PatchContactAt(set, c).p.norm(), 1.0, 1e-12);
  }
}

// The stop rule: a solve ends at the first iteration where its best Q has risen by no more than
// stall_tolerance over stall_iterations iterations (counted from its last larger rise), and the
// rule only cuts Ipopt's path short: without it the same iterates come first.
TEST(OptimizeOnPatches, EndsOnceQStopsRising) {
  const PatchSet set = ParsePatches(testing::SpherePatchesJson(), "sphere");
  std::vector<PatchContact> start = {
      {0, {0.3, 0.2}}, {0, {1.7, 0.4}}, {0, {2.0, 2.3}}, {0, {1.9, 4.4}}};
  SmoothOptions options;
  options.record_path = true;
  options.max_iterations = 300;
  options.stall_iterations = 6;
  options.stall_tolerance = 1e-6;
  const SmoothSolveResult r = OptimizeOnPatches(set, start, SphereModel(), options);
  EXPECT_EQ(r.status, SolveStatus::kStalled);
  EXPECT_EQ(r.ipopt_status, "User_Requested_Stop");
  ASSERT_LT(r.iterations, options.max_iterations);

  // Q at the start and at every iterate (iterations 0 .. r.iterations: no restoration phase).
  std::vector<double> q;
  for (size_t t = 0; t < r.path_uv[0].size(); ++t) {
    std::vector<PatchContact> at;
    for (const auto& path : r.path_uv) at.push_back(path[t]);
    q.push_back(PatchGraspQuality(set, at, SphereModel(), options));
  }
  ASSERT_EQ(static_cast<int>(q.size()), r.iterations + 2);
  // The rule replayed on those values holds first at the last iterate.
  double progress = -std::numeric_limits<double>::infinity();
  int since = 0, stop = -1;
  for (size_t t = 1; t < q.size() && stop < 0; ++t) {
    ++since;
    if (q[t] > progress + options.stall_tolerance) {
      progress = q[t];
      since = 0;
    }
    if (since >= options.stall_iterations) stop = static_cast<int>(t);
  }
  EXPECT_EQ(stop, static_cast<int>(q.size()) - 1);
  EXPECT_NEAR(r.q, *std::max_element(q.begin(), q.end()), 1e-12);
  EXPECT_GT(r.q, r.start_q);

  options.stall_iterations = 0;
  const SmoothSolveResult full = OptimizeOnPatches(set, start, SphereModel(), options);
  EXPECT_GT(full.iterations, r.iterations);
  EXPECT_NE(full.ipopt_status, "User_Requested_Stop");
  ASSERT_GE(full.path_uv[0].size(), r.path_uv[0].size());
  for (size_t i = 0; i < r.path_uv.size(); ++i) {
    for (size_t t = 0; t < r.path_uv[i].size(); ++t) {
      EXPECT_EQ(full.path_uv[i][t].uv, r.path_uv[i][t].uv) << "contact " << i << " iterate " << t;
    }
  }
  EXPECT_GE(full.q, r.q);
}

TEST(OptimizeOnPatches, ContactsNeverLeaveTheirPatches) {
  const PatchSet set = ParsePatches(testing::CubePatchesJson(), "cube");
  const GraspModel model = MeshGraspModel(testing::CubeMesh(), 0.5, 8);
  // Starts near the faces' edges, where the optimum presses against the domain's border.
  std::vector<PatchContact> start = {
      {10, {0.05, 1.95}}, {11, {1.9, 0.1}}, {14, {1.0, 0.02}}, {15, {1.98, 1.0}}};
  SmoothOptions options;
  options.record_path = true;
  options.max_iterations = 30;
  const SmoothSolveResult r = OptimizeOnPatches(set, start, model, options);
  ASSERT_EQ(r.path_uv.size(), 4u);
  ASSERT_GT(r.path_uv[0].size(), 2u);
  for (int i = 0; i < 4; ++i) {
    const Patch& patch = set.ById(start[i].patch);
    for (size_t k = 0; k < r.path_uv[i].size(); ++k) {
      const Eigen::Vector2d uv = r.path_uv[i][k].uv;
      EXPECT_EQ(r.path_uv[i][k].patch, start[i].patch);
      for (int c = 0; c < 2; ++c) {  // Ipopt keeps its iterates in the box exactly
        EXPECT_GE(uv[c], patch.lower[c]);
        EXPECT_LE(uv[c], patch.upper[c]);
      }
      EXPECT_TRUE(patch.Contains(uv, 1e-6));
      const Eigen::Vector3d p = r.path[i][k];
      EXPECT_NEAR((p - patch.point).dot(patch.normal), 0.0, 1e-12);
      EXPECT_LE(p.cwiseAbs().maxCoeff(), 1.0 + 1e-12);
    }
    EXPECT_EQ(r.contacts[i].patch, start[i].patch);
    EXPECT_TRUE(patch.Contains(r.contacts[i].uv));
  }
  EXPECT_GE(r.q, r.start_q);
}

TEST(OptimizeOnPatches, FailingSolvesAreReportedNotThrown) {
  const PatchSet set = ParsePatches(testing::SpherePatchesJson(), "sphere");
  std::vector<PatchContact> start = {
      {0, {0.3, 0.2}}, {0, {1.7, 0.4}}, {0, {2.0, 2.3}}, {0, {1.9, 4.4}}};
  SmoothOptions options;
  options.max_iterations = 2;
  const SmoothSolveResult r = OptimizeOnPatches(set, start, SphereModel(), options);
  EXPECT_EQ(r.status, SolveStatus::kIterationLimit);
  EXPECT_EQ(r.ipopt_status, "Maximum_Iterations_Exceeded");
  EXPECT_GE(r.q, r.start_q);

  // A plane whose parameter box and polygon constraints do not meet: no feasible point.
  PatchSet broken = ParsePatches(testing::CubePatchesJson(), "cube");
  Patch& p = broken.patches[0];
  p.lower = Eigen::Vector2d(5.0, 5.0);
  p.upper = Eigen::Vector2d(6.0, 6.0);
  std::vector<PatchContact> on_cube = {
      {10, {5.5, 5.5}}, {11, {1.3, 0.6}}, {12, {0.4, 1.5}}, {13, {1.6, 0.9}}};
  const SmoothSolveResult rb =
      OptimizeOnPatches(broken, on_cube, MeshGraspModel(testing::CubeMesh(), 0.5, 8), {});
  EXPECT_NE(rb.status, SolveStatus::kConverged) << rb.ipopt_status;
  EXPECT_TRUE(std::isfinite(rb.q));

  // Bad input is an InputError naming the value.
  EXPECT_THROW(OptimizeOnPatches(set, {{7, {0, 0}}}, SphereModel(), {}), InputError);
  SmoothOptions bad;
  bad.fd_step = 0.0;
  EXPECT_THROW(OptimizeOnPatches(set, start, SphereModel(), bad), InputError);
}

// MUMPS's save-size routine (baselines/smooth_ipopt/mumps/skip_save_size.cpp): the definition the
// dynamic linker binds, and so the one MUMPS's own calls reach through its PLT, is the program's,
// not MUMPS's.
TEST(SmoothMumps, TheSaveSizeRoutineBoundIsTheProgramsReplacement) {
#if defined(TRIGRASP_SMOOTH_SKIPS_MUMPS_SAVE_SIZE)
  const char* kName = "__dmumps_save_restore_MOD_dmumps_compute_memory_save";
  void* bound = dlsym(RTLD_DEFAULT, kName);
  void* marker = dlsym(RTLD_DEFAULT, "trigrasp_smooth_skips_mumps_save_size");
  ASSERT_NE(bound, nullptr);
  ASSERT_NE(marker, nullptr) << "the replacement is not exported";
  Dl_info bound_info, marker_info;
  ASSERT_NE(dladdr(bound, &bound_info), 0);
  ASSERT_NE(dladdr(marker, &marker_info), 0);
  EXPECT_EQ(bound_info.dli_fbase, marker_info.dli_fbase)
      << kName << " binds to " << bound_info.dli_fname;
  // MUMPS's own definition is still in its library: the program's is another function.
  void* mumps = dlopen("libdmumps_seq-5.5.so", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(mumps, nullptr) << "MUMPS is not loaded";
  void* own = dlsym(mumps, kName);
  dlclose(mumps);
  ASSERT_NE(own, nullptr);
  EXPECT_NE(own, bound);
#else
  GTEST_SKIP() << "built with a MUMPS other than 5.5: MUMPS keeps its own routine";
#endif
}

TEST(RunSmoothEpisode, AssignedPatchesHoldEveryContactAndAreDeterministic) {
  const PatchSet set = ParsePatches(testing::CubePatchesJson(), "cube");
  const TriangleMesh mesh = testing::CubeMesh();
  SmoothEpisodeOptions options;
  options.planner.restarts = 2;
  options.planner.seed = 5;
  options.solver.max_iterations = 30;
  options.assign = {10, 11, 12, 14};
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  const SmoothEpisodeResult a = RunSmoothEpisode(mesh, set, model, options);
  ASSERT_EQ(a.restarts.size(), 2u);
  EXPECT_FALSE(a.has_walker);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(a.contacts[i].patch, options.assign[i]);
    EXPECT_EQ(a.initial[i].patch, options.assign[i]);
  }
  EXPECT_EQ(a.q, std::max(a.restarts[0].q, a.restarts[1].q));
  const SmoothEpisodeResult b = RunSmoothEpisode(mesh, set, model, options);
  EXPECT_EQ(a.q, b.q);
  options.assign = {10, 11};
  EXPECT_THROW(RunSmoothEpisode(mesh, set, model, options), InputError);
}

// The restarts run on the planner's threads; every restart's result is the same on one thread.
TEST(RunSmoothEpisode, TheRestartsDoNotDependOnTheThreads) {
  const PatchSet set = ParsePatches(testing::CubePatchesJson(), "cube");
  const TriangleMesh mesh = testing::CubeMesh();
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  SmoothEpisodeOptions options;
  options.planner.restarts = 5;
  options.planner.seed = 3;
  options.solver.max_iterations = 40;
  options.assign = {10, 11, 12, 14};
  options.planner.threads = 1;
  const SmoothEpisodeResult one = RunSmoothEpisode(mesh, set, model, options);
  options.planner.threads = 3;
  const SmoothEpisodeResult three = RunSmoothEpisode(mesh, set, model, options);
  ASSERT_EQ(one.restarts.size(), 5u);
  ASSERT_EQ(three.restarts.size(), 5u);
  for (size_t k = 0; k < one.restarts.size(); ++k) {
    EXPECT_EQ(one.restarts[k].q, three.restarts[k].q) << k;
    EXPECT_EQ(one.restarts[k].iterations, three.restarts[k].iterations) << k;
    EXPECT_EQ(one.restarts[k].evaluations, three.restarts[k].evaluations) << k;
    EXPECT_EQ(one.restarts[k].ipopt_status, three.restarts[k].ipopt_status) << k;
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(one.restarts[k].contacts[i].uv, three.restarts[k].contacts[i].uv) << k;
    }
  }
  EXPECT_EQ(one.best_restart, three.best_restart);
  EXPECT_EQ(one.q, three.q);
  EXPECT_EQ(one.evaluations, three.evaluations);
}

// Disabled while PlanGrasp can loop without end on the cube mesh (RunRestart never returns).
TEST(RunSmoothEpisode, StartsFromTheWalkersRestartStarts) {
  const PatchSet set = ParsePatches(testing::CubePatchesJson(), "cube");
  const TriangleMesh mesh = testing::CubeMesh();
  SmoothEpisodeOptions options;
  options.planner.K = 20;
  options.planner.restarts = 2;
  options.planner.seed = 1;
  options.planner.threads = 1;
  options.solver.max_iterations = 20;
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  const SmoothEpisodeResult r = RunSmoothEpisode(mesh, set, model, options);
  ASSERT_TRUE(r.has_walker);
  EXPECT_LT(r.max_projection_distance, 1e-9);
  const PlanResult walker = PlanGrasp(MeshSurface(mesh), model, options.planner);
  EXPECT_EQ(r.walker_q, walker.q);
  ASSERT_EQ(r.restarts.size(), walker.restarts.size());
  for (size_t k = 0; k < r.restarts.size(); ++k) {
    for (size_t i = 0; i < 4; ++i) {
      const SurfacePoint& s = walker.restarts[k].start[i];
      EXPECT_EQ(r.restarts[k].start[i].patch, mesh.patch_ids()[s.face]);
      EXPECT_LT((PatchContactAt(set, r.restarts[k].start[i]).p - s.Position(mesh)).norm(), 1e-9);
    }
    EXPECT_NEAR(r.restarts[k].start_q, walker.restarts[k].start_q, 1e-9);
  }
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SmoothCommand, MissingPatchFileIsOneClearErrorAndExitCode2) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "trigrasp_smooth_cli_test";
  std::filesystem::create_directories(dir);
  const std::string mesh = (dir / "box.off").string();
  {
    std::ofstream off(mesh);
    off << "OFF\n8 6 0\n";
    for (int i = 0; i < 8; ++i) off << testing::CubeVertex(i).transpose() << "\n";
    for (const auto& q : testing::kCubeQuads)
      off << "4 " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  }
  std::filesystem::remove(dir / "box.patches.json");
  const std::string err = (dir / "err.txt").string();
  const std::string cmd = std::string(TRIGRASP_CLI) + " smooth " + mesh + " 2>" + err;
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_EQ(Slurp(err), "trigrasp: error: " + (dir / "box.patches.json").string() +
                            ": cannot open the patches file\n");

  // With the patch file beside it, the command writes the grasp with patches per contact.
  {
    nlohmann::json j = nlohmann::json::parse(testing::CubePatchesJson());
    j["face_patch"] = {10, 11, 12, 13, 14, 15};  // one per quad of the OFF file
    std::ofstream(dir / "box.patches.json") << j.dump();
  }
  const std::string out = (dir / "out.json").string();
  const std::string run = std::string(TRIGRASP_CLI) + " smooth " + mesh +
                          " --assign 10,11,12,13 --restarts 1 --max-iter 10 --seed 2 --out " + out;
  ASSERT_EQ(std::system(run.c_str()), 0);
  const nlohmann::json j = nlohmann::json::parse(Slurp(out));
  EXPECT_EQ(j["contacts"].size(), 4u);
  for (const auto& c : j["contacts"]) EXPECT_EQ(c["patch"], c["initial_patch"]);
  EXPECT_EQ(j["restarts"].size(), 1u);
  EXPECT_TRUE(j["restarts"][0].contains("ipopt_status"));
  std::filesystem::remove_all(dir);
}

// `trigrasp smooth` runs the executable trigrasp-smooth beside trigrasp, arguments as given.
TEST(SmoothCommand, TrigraspDispatchesToItsOwnExecutable) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "trigrasp_smooth_dispatch_test";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "out.txt").string(), err = (dir / "err.txt").string();
  const int status =
      std::system((std::string(TRIGRASP_CLI) + " smooth --help >" + out + " 2>" + err).c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(Slurp(out).rfind("usage: trigrasp smooth MESH [--patches FILE]", 0), 0u);
  EXPECT_NE(Slurp(out).find("The patches and Ipopt:\n  --patches FILE          the patch file"),
            std::string::npos);
  EXPECT_EQ(Slurp(err), "");
  // A path with a space arrives as one argument.
  const std::string spaced = (dir / "a box.off").string();
  const int spaced_status =
      std::system((std::string(TRIGRASP_CLI) + " smooth '" + spaced + "' 2>" + err).c_str());
  EXPECT_EQ(WEXITSTATUS(spaced_status), 2);
  EXPECT_EQ(Slurp(err), "trigrasp: error: " + (dir / "a box.patches.json").string() +
                            ": cannot open the patches file\n");
  std::filesystem::remove_all(dir);
}

// The baseline's messages name its fields; the command adds the flag, before reading any file.
TEST(SmoothCommand, ALibraryMessageGetsTheFlagOfItsField) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "trigrasp_smooth_flags_test";
  std::filesystem::create_directories(dir);
  const std::string err = (dir / "err.txt").string();
  const std::pair<const char*, const char*> cases[] = {
      {"--assign 10,11", "--assign: assign has 2 patches for 4 fingers"},
      {"--assign 10,x", "--assign: expected patch ids like 0,3,5,7, got '10,x'"},
      {"--max-iter -1", "--max-iter: max_iterations must be >= 0, got -1"},
      {"--tol 0", "--tol: tolerance must be positive, got 0"},
      {"--stall-iter -1", "--stall-iter: stall_iterations must be >= 0, got -1"},
      {"--stall-tol -1", "--stall-tol: stall_tolerance must be finite and >= 0, got -1"},
      {"--fingers 1", "--fingers: fingers must be at least 2, got 1"},
      {"--curve", "unknown option --curve (see --help)"},
  };
  for (const auto& [args, message] : cases) {
    const int status = std::system(
        (std::string(TRIGRASP_CLI) + " smooth missing.off " + args + " 2>" + err).c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << args;
    EXPECT_EQ(Slurp(err), "trigrasp: error: " + std::string(message) + "\n");
  }
  std::filesystem::remove_all(dir);
}

// `smooth` takes the options of `plan`, so its episode pairs with the walker's of the same seed.
TEST(SmoothCommand, PairsWithPlanOfTheSameOptions) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "trigrasp_smooth_pair_test";
  std::filesystem::create_directories(dir);
  const std::string mesh = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/cube.off";
  const std::string options =
      " --K 20 --restarts 2 --torque-scale unit --convergence literal --mu 0.4 --seed 3 --threads "
      "1";
  const std::string plan_out = (dir / "plan.json").string();
  const std::string smooth_out = (dir / "smooth.json").string();
  ASSERT_EQ(std::system((std::string(TRIGRASP_CLI) + " plan " + mesh + options + " --out " +
                         plan_out + " 2>/dev/null")
                            .c_str()),
            0);
  ASSERT_EQ(std::system((std::string(TRIGRASP_CLI) + " smooth " + mesh + options +
                         " --max-iter 5 --out " + smooth_out)
                            .c_str()),
            0);
  const nlohmann::json plan = nlohmann::json::parse(Slurp(plan_out));
  const nlohmann::json smooth = nlohmann::json::parse(Slurp(smooth_out));
  EXPECT_EQ(smooth["walker"]["q"].get<double>(), plan["q"].get<double>());
  EXPECT_EQ(smooth["walker"]["best_restart"], plan["best_restart"]);
  EXPECT_EQ(smooth["settings"]["torque_scale"], "unit");
  EXPECT_EQ(smooth["settings"]["convergence"], "literal");
  EXPECT_EQ(smooth["settings"]["mu"], 0.4);
  ASSERT_EQ(smooth["restarts"].size(), 2u);
  // The cube's patches are its faces: Q on the mesh is Q on the patches.
  EXPECT_NEAR(smooth["q_mesh"].get<double>(), smooth["q"].get<double>(), 1e-12);
  EXPECT_LT(smooth["max_projection_distance"].get<double>(), 1e-9);
  // Ipopt's best is never below its start.
  for (const auto& r : smooth["restarts"]) {
    EXPECT_GE(r["q"].get<double>(), r["start_q"].get<double>());
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace trigrasp::smooth
