// Episode benchmarks: one paper-protocol episode (K 100, R 10, 4 fingers, 8 cone edges) on the
// paper meshes, on 1 and more threads, and on refined spheres from about 1k to 1M triangles
// (loading excluded). Run from the build folder:
//   build/bin/bench_planner --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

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

// A UV sphere with polar fans: 2 * segments * (rings - 1) triangles.
TriangleMesh UvSphere(int segments, int rings) {
  const int n = segments * (rings - 1) + 2;
  Eigen::MatrixX3d V(n, 3);
  V.row(0) << 0, 0, 1;
  for (int r = 1; r < rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      V.row(1 + (r - 1) * segments + s) << std::sin(theta) * std::cos(phi),
          std::sin(theta) * std::sin(phi), std::cos(theta);
    }
  }
  V.row(n - 1) << 0, 0, -1;
  Eigen::MatrixX3i F(2 * segments * (rings - 1), 3);
  int k = 0;
  auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) F.row(k++) << 0, ring(1, s), ring(1, s + 1);
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      F.row(k++) << ring(r, s), ring(r + 1, s), ring(r + 1, s + 1);
      F.row(k++) << ring(r, s), ring(r + 1, s + 1), ring(r, s + 1);
    }
  }
  for (int s = 0; s < segments; ++s)
    F.row(k++) << n - 1, ring(rings - 1, s + 1), ring(rings - 1, s);
  return TriangleMesh(V, F);
}

void RunEpisodes(benchmark::State& state, const TriangleMesh& mesh, int threads) {
  const MeshSurface surface(mesh);
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  PlannerOptions options;  // the paper's protocol: K 100, R 10, 4 fingers
  options.threads = threads;
  std::uint64_t seed = 1;
  long evaluations = 0, full = 0;
  double q = 0.0;
  for (auto _ : state) {
    options.seed = seed++;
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
  state.counters["mean_q"] = benchmark::Counter(q, benchmark::Counter::kAvgIterations);
}

void BM_Episode(benchmark::State& state, const char* name) {
  RunEpisodes(state, PaperMesh(name), static_cast<int>(state.range(0)));
}
BENCHMARK_CAPTURE(BM_Episode, joystick, "joystick")
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Episode, teapot, "teapot")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Episode, c_shape, "c_shape")
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Episode, cube, "cube")->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Episode, sphere, "sphere")
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Episode time against mesh size, one thread: segments s, rings s / 2.
void BM_EpisodeSphereScaling(benchmark::State& state) {
  static std::map<int64_t, std::unique_ptr<TriangleMesh>> cache;
  auto& mesh = cache[state.range(0)];
  if (!mesh) mesh = std::make_unique<TriangleMesh>(UvSphere(state.range(0), state.range(0) / 2));
  RunEpisodes(state, *mesh, 1);
}
BENCHMARK(BM_EpisodeSphereScaling)
    ->Arg(32)
    ->Arg(64)
    ->Arg(128)
    ->Arg(256)
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace trigrasp

BENCHMARK_MAIN();
