// Episode benchmarks: paper-protocol episodes (K 100, R 10, 4 fingers, 8 cone edges) on the
// paper meshes, on 1 and more threads, and on refined spheres from about 1k to 1M triangles
// (loading excluded). Each repetition is one episode with its own seed; the median row is the
// median episode. Episode times are heavy-tailed (a restart draws random grasps until one reaches
// Thr, the best of K, and the number of draws that takes has no finite mean), so the mean and max
// rows are reported beside it. BM_Speedup measures threads against one thread seed by seed. Run:
//   build/bin/bench_planner --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "tests/test_meshes.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp {
namespace {

const TriangleMesh& PaperMesh(const std::string& name) {
  static std::map<std::string, std::unique_ptr<TriangleMesh>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<TriangleMesh>(
        LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/" + name + ".off"));
  }
  return *slot;
}

using testing_meshes::UvSphere;

// One episode per repetition, seeds 1, 2, ... (one sequence per mesh, mu and thread count, so
// every thread count plans the same episodes), so that the aggregates are over episodes: the
// median episode time is the `_median` row.
void RunEpisode(benchmark::State& state, const TriangleMesh& mesh, double mu, int threads) {
  static std::map<std::tuple<const TriangleMesh*, double, int>, std::uint64_t> next_seed;
  std::uint64_t& seed = next_seed[{&mesh, mu, threads}];
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, mu, 8);
  PlannerOptions options;  // the paper's protocol: K 100, R 10, 4 fingers
  options.threads = threads;
  long evaluations = 0, full = 0;
  double q = 0.0;
  for (auto _ : state) {
    options.seed = ++seed;
    const PlanResult r = PlanGrasp(surface, model, options);
    evaluations += r.evaluations;
    full += r.full_evaluations;
    q += r.q;
    benchmark::DoNotOptimize(r.q);
  }
  state.counters["triangles"] = mesh.num_faces();
  state.counters["evaluations"] =
      benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
  state.counters["full_evals"] = benchmark::Counter(full, benchmark::Counter::kAvgIterations);
  state.counters["q"] = benchmark::Counter(q, benchmark::Counter::kAvgIterations);
}

constexpr int kEpisodes = 51;

// mu 0.5, the CLI's default, and mu 1, the calibrated setting of the reproduction.
void BM_Episode(benchmark::State& state, const char* name, double mu) {
  RunEpisode(state, PaperMesh(name), mu, static_cast<int>(state.range(0)));
}
#define TRIGRASP_EPISODE(label, name, mu, ...)                                                \
  BENCHMARK_CAPTURE(BM_Episode, label, name, mu)                                              \
      ->ArgName("threads")                                                                    \
      ->ArgsProduct({{__VA_ARGS__}})                                                          \
      ->Iterations(1)                                                                         \
      ->Repetitions(kEpisodes)                                                                \
      ->ComputeStatistics(                                                                    \
          "max",                                                                              \
          [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }) \
      ->Unit(benchmark::kMillisecond)                                                         \
      ->UseRealTime()
TRIGRASP_EPISODE(joystick, "joystick", 0.5, 1, 2, 4);
TRIGRASP_EPISODE(joystick_mu1, "joystick", 1.0, 1, 2);
TRIGRASP_EPISODE(teapot, "teapot", 0.5, 1, 2);
TRIGRASP_EPISODE(c_shape, "c_shape", 0.5, 1);
TRIGRASP_EPISODE(cube, "cube", 0.5, 1);
TRIGRASP_EPISODE(sphere, "sphere", 0.5, 1);

// The speed-up of threads over one, measured so that this machine's drift cancels: each
// repetition plans one seed on 1 thread and then the same seed on `threads` threads, back to
// back. The time reported is the multi-thread episode's; the counters t1_ms and tn_ms are the two
// episode times, so the speed-up of the median episode is t1_ms / tn_ms of the median rows, and
// `speedup` is the median of the per-episode ratios.
void BM_Speedup(benchmark::State& state, const char* name, double mu) {
  static std::map<std::pair<std::string, double>, std::uint64_t> next_seed;
  std::uint64_t& seed = next_seed[{name, mu * 1000 + state.range(0)}];
  const TriangleMesh& mesh = PaperMesh(name);
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, mu, 8);
  PlannerOptions options;
  double t1 = 0.0, tn = 0.0;
  for (auto _ : state) {
    options.seed = ++seed;
    options.threads = 1;
    t1 = PlanGrasp(surface, model, options).seconds;
    options.threads = static_cast<int>(state.range(0));
    const PlanResult r = PlanGrasp(surface, model, options);
    tn = r.seconds;
    benchmark::DoNotOptimize(r.q);
    state.SetIterationTime(tn);
  }
  state.counters["t1_ms"] = t1 * 1e3;
  state.counters["tn_ms"] = tn * 1e3;
  state.counters["speedup"] = t1 / tn;
}
constexpr int kSpeedupEpisodes = 201;
#define TRIGRASP_SPEEDUP(label, name, mu, ...)   \
  BENCHMARK_CAPTURE(BM_Speedup, label, name, mu) \
      ->ArgName("threads")                       \
      ->ArgsProduct({{__VA_ARGS__}})             \
      ->Iterations(1)                            \
      ->Repetitions(kSpeedupEpisodes)            \
      ->Unit(benchmark::kMillisecond)            \
      ->UseManualTime()
TRIGRASP_SPEEDUP(joystick, "joystick", 0.5, 2, 4);
TRIGRASP_SPEEDUP(joystick_mu1, "joystick", 1.0, 2);
TRIGRASP_SPEEDUP(teapot, "teapot", 0.5, 2);

// Episode time against mesh size, one thread, mu 0.5: UV spheres with s segments and s / 2 rings,
// 2 s (s / 2 - 1) triangles, from about 1k (s = 32) to about 1M (s = 1024). Loading is excluded.
void BM_EpisodeSphereScaling(benchmark::State& state) {
  static std::map<int64_t, std::unique_ptr<TriangleMesh>> cache;
  auto& mesh = cache[state.range(0)];
  if (!mesh) mesh = std::make_unique<TriangleMesh>(UvSphere(state.range(0), state.range(0) / 2));
  RunEpisode(state, *mesh, 0.5, 1);
}
BENCHMARK(BM_EpisodeSphereScaling)
    ->ArgName("segments")
    ->Arg(32)
    ->Arg(64)
    ->Arg(128)
    ->Arg(256)
    ->Arg(512)
    ->Arg(1024)
    ->Iterations(1)
    ->Repetitions(kEpisodes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace trigrasp

BENCHMARK_MAIN();
