// The fast exact evaluator against the qhull reference, side by side in one run: microseconds per
// evaluation (thread CPU time) for 4 contacts x 8 cone edges on random sphere and cube grasps
// (median over grasps, split by force closure), and an agreement run over many seeded grasps that
// reports max |Q_fast - Q_qhull| and how often the fast evaluator fell back to the reference, on
// random sphere and cube contacts and on random grasps of the five paper meshes (PaperMesh: the
// agreement runs, and the fast evaluator alone on the same grasps, which a profiler can run
// without qhull: valgrind --tool=callgrind bench_fast_quality
// --benchmark_filter=FastPaperMesh/sphere).
//   bench_fast_quality [--benchmark_filter=...]   TRIGRASP_AGREEMENT_GRASPS=N (default 100000)
//   TRIGRASP_MESH_AGREEMENT_GRASPS=N (per paper mesh, both evaluators; default 20000)
//   TRIGRASP_MESH_FAST_GRASPS=N (per paper mesh, the fast evaluator alone; default the same)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/sample_surface.h"
#include "trigrasp/quality/fast_quality.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

Contact RandomContact(Rng& rng, bool cube) {
  Contact c;
  if (!cube) {
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v(k) = StandardNormal(rng);  // sequenced: the same on any compiler
    c.p = v.normalized();
    c.n_out = c.p;
    return c;
  }
  const int axis = UniformInt(rng, 3);
  const double side = UniformInt(rng, 2) == 0 ? -1.0 : 1.0;
  for (int k = 0; k < 3; ++k) c.p(k) = 2.0 * Uniform01(rng) - 1.0;
  c.p(axis) = side;
  c.n_out = Eigen::Vector3d::Zero();
  c.n_out(axis) = side;
  return c;
}

// Random 4 x 8 grasps: mu in [0.2, 1], torques about the object's centre with rho = 1.
std::vector<Wrenches> Grasps(bool cube, int count, std::uint64_t seed) {
  Rng rng = StreamRng(seed, cube ? 1 : 0);
  std::vector<Wrenches> grasps;
  for (int g = 0; g < count; ++g) {
    std::vector<Contact> contacts;
    for (int i = 0; i < 4; ++i) contacts.push_back(RandomContact(rng, cube));
    GraspModel model;
    model.mu = 0.2 + 0.8 * Uniform01(rng);
    model.cone_edges = 8;
    grasps.push_back(ContactWrenches(contacts, model));
  }
  return grasps;
}

QualityOptions Options(Evaluator evaluator) {
  QualityOptions options;
  options.evaluator = evaluator;
  return options;
}

// CPU time of this thread in microseconds: other processes on a shared machine do not count.
double ThreadMicroseconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

// Per-evaluation time: each grasp timed alone (repeated for the fast evaluator, whose single
// call is near the clock's resolution); counters give the medians over the grasps.
void BM_Quality(benchmark::State& state, Evaluator evaluator, bool cube) {
  const int count = evaluator == Evaluator::kFast ? 2000 : 200;
  const std::vector<Wrenches> grasps = Grasps(cube, count, 42);
  const QualityOptions options = Options(evaluator);
  const int repeat = evaluator == Evaluator::kFast ? 20 : 1;
  std::vector<bool> force_closure;
  for (const Wrenches& W : grasps) force_closure.push_back(EvaluateQuality(W, options).q > 0.0);
  std::vector<double> all, inside, outside;
  for (auto _ : state) {
    all.clear();
    inside.clear();
    outside.clear();
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      const double start = ThreadMicroseconds();
      for (int k = 0; k < repeat; ++k) {
        const QualityResult r = EvaluateQuality(grasps[g], options);
        benchmark::DoNotOptimize(r.q);
      }
      const double us = (ThreadMicroseconds() - start) / repeat;
      all.push_back(us);
      (force_closure[g] ? inside : outside).push_back(us);
    }
  }
  state.counters["median_us"] = Median(all);
  state.counters["median_us_fc"] = Median(inside);
  state.counters["median_us_not_fc"] = Median(outside);
  state.counters["force_closure"] = static_cast<double>(inside.size());
  state.counters["grasps"] = static_cast<double>(grasps.size());
}

// Whole-batch throughput of the fast evaluator's inner loop (Google Benchmark's own timing).
void BM_FastThroughput(benchmark::State& state, bool cube) {
  const std::vector<Wrenches> grasps = Grasps(cube, 1000, 7);
  const QualityOptions options = Options(Evaluator::kFast);
  std::size_t i = 0;
  for (auto _ : state) {
    const QualityResult r = EvaluateQuality(grasps[i], options);
    benchmark::DoNotOptimize(r.q);
    i = (i + 1) % grasps.size();
  }
}

// Both evaluators on each grasp, timed side by side, and how far they differ.
class AgreementTally {
 public:
  void Add(const Wrenches& W) {
    const double t0 = ThreadMicroseconds();
    const QualityResult fast = EvaluateQuality(W, Options(Evaluator::kFast));
    const double t1 = ThreadMicroseconds();
    const QualityResult ref = EvaluateQuality(W, Options(Evaluator::kQhull));
    const double t2 = ThreadMicroseconds();
    fast_us_.push_back(t1 - t0);
    qhull_us_.push_back(t2 - t1);
    const double diff = std::abs(fast.q - ref.q);
    max_diff_ = std::max(max_diff_, std::isfinite(diff) ? diff : 1e300);
    fallbacks_ += fast.fallback == QualityFallback::kQhull;
    restarts_ += fast.fallback == QualityFallback::kRestarted;
    force_closure_ += ref.q > 0;
    lower_dimensional_ += fast.degeneracy.find("lower-dimensional") != std::string::npos;
    sign_mismatch_ += (fast.q > 0) != (ref.q > 0);
  }
  // The fast evaluator alone, as the planner calls it: one evaluation after another, with no
  // qhull run between them to evict its data from the caches.
  void AddFastOnly(const Wrenches& W) {
    const double t0 = ThreadMicroseconds();
    const QualityResult fast = EvaluateQuality(W, Options(Evaluator::kFast));
    benchmark::DoNotOptimize(fast.q);
    fast_only_us_.push_back(ThreadMicroseconds() - t0);
  }
  void Report(benchmark::State& state) const {
    state.counters["grasps"] = static_cast<double>(fast_us_.size());
    state.counters["max_abs_diff"] = max_diff_;
    state.counters["fallbacks"] = fallbacks_;
    state.counters["restarts"] = restarts_;
    state.counters["force_closure"] = force_closure_;
    state.counters["lower_dim"] = lower_dimensional_;
    state.counters["fc_mismatch"] = sign_mismatch_;
    state.counters["median_us_qhull"] = Median(qhull_us_);
    state.counters["median_us_fast_paired"] = Median(fast_us_);
    if (fast_only_us_.empty()) {
      state.counters["median_us_fast"] = Median(fast_us_);
    } else {
      state.counters["fast_grasps"] = static_cast<double>(fast_only_us_.size());
      state.counters["median_us_fast"] = Median(fast_only_us_);
    }
  }

 private:
  std::vector<double> fast_us_, qhull_us_, fast_only_us_;
  double max_diff_ = 0.0;
  int fallbacks_ = 0, restarts_ = 0, force_closure_ = 0, lower_dimensional_ = 0, sign_mismatch_ = 0;
};

void BM_Agreement(benchmark::State& state) {
  int count = 100000;
  if (const char* env = std::getenv("TRIGRASP_AGREEMENT_GRASPS")) count = std::atoi(env);
  AgreementTally tally;
  for (auto _ : state) {
    for (int half = 0; half < 2; ++half) {
      Rng rng = StreamRng(2026, 10 + half);
      for (int g = 0; g < count / 2; ++g) {
        std::vector<Contact> contacts;
        for (int i = 0; i < 4; ++i) contacts.push_back(RandomContact(rng, half == 1));
        GraspModel model;
        model.mu = 0.2 + 0.8 * Uniform01(rng);
        model.cone_edges = 8;
        tally.Add(ContactWrenches(contacts, model));
      }
    }
  }
  tally.Report(state);
}

int EnvCount(const char* name, int fallback) {
  if (const char* env = std::getenv(name)) return std::atoi(env);
  return fallback;
}

int PaperMeshGraspCount() { return EnvCount("TRIGRASP_MESH_AGREEMENT_GRASPS", 20000); }

// Seeded random 4-finger grasps of a paper mesh (uniform contacts, mu in [0.2, 1], 8 edges,
// torques about the centre of mass over the largest radius); the first N of a longer sequence
// are the N of a shorter one.
std::vector<Wrenches> PaperMeshGrasps(const char* name, int count) {
  const TriangleMesh mesh =
      LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/" + name + ".off");
  Rng rng = StreamRng(2026, 100 + mesh.num_faces());
  std::vector<Wrenches> grasps;
  for (int g = 0; g < count; ++g) {
    std::vector<Contact> contacts;
    for (int i = 0; i < 4; ++i) contacts.push_back(ContactAt(mesh, SampleSurfacePoint(mesh, rng)));
    grasps.push_back(
        ContactWrenches(contacts, MeshGraspModel(mesh, 0.2 + 0.8 * Uniform01(rng), 8)));
  }
  return grasps;
}

// Agreement on the paper mesh grasps: 20,000 per mesh by default,
// TRIGRASP_MESH_AGREEMENT_GRASPS=N to change, so the five meshes give 100,000. Then the fast
// evaluator alone on the first TRIGRASP_MESH_FAST_GRASPS of the same sequence (default: as many):
// `median_us_fast` is that run's median, which more grasps make steadier at little cost, and
// `median_us_fast_paired` the paired run's.
void BM_AgreementPaperMesh(benchmark::State& state, const char* name) {
  const int count = PaperMeshGraspCount();
  const int fast_count = EnvCount("TRIGRASP_MESH_FAST_GRASPS", count);
  const std::vector<Wrenches> grasps = PaperMeshGrasps(name, std::max(count, fast_count));
  AgreementTally tally;
  for (auto _ : state) {
    for (int g = 0; g < count; ++g) tally.Add(grasps[g]);
    for (int g = 0; g < fast_count; ++g) tally.AddFastOnly(grasps[g]);
  }
  tally.Report(state);
}

// The fast evaluator alone on the same grasps (no qhull in the loop, so a profiler such as
// callgrind sees the fast evaluator only): median per grasp, also split by force closure, and
// mean support queries and facets.
void BM_FastPaperMesh(benchmark::State& state, const char* name) {
  const std::vector<Wrenches> grasps = PaperMeshGrasps(name, PaperMeshGraspCount());
  const QualityOptions options = Options(Evaluator::kFast);
  std::vector<double> all, inside, outside;
  double queries = 0.0, facets = 0.0;
  for (auto _ : state) {
    all.clear();
    inside.clear();
    outside.clear();
    queries = facets = 0.0;
    for (const Wrenches& W : grasps) {
      const double t0 = ThreadMicroseconds();
      const QualityResult r = EvaluateQuality(W, options);
      const double us = ThreadMicroseconds() - t0;
      benchmark::DoNotOptimize(r.q);
      all.push_back(us);
      (r.force_closure ? inside : outside).push_back(us);
      queries += r.iterations;
      facets += r.facets;
    }
  }
  state.counters["grasps"] = static_cast<double>(grasps.size());
  state.counters["force_closure"] = static_cast<double>(inside.size());
  state.counters["median_us_fast"] = Median(all);
  state.counters["median_us_fc"] = Median(inside);
  state.counters["median_us_not_fc"] = Median(outside);
  state.counters["mean_queries"] = queries / static_cast<double>(grasps.size());
  state.counters["mean_facets"] = facets / static_cast<double>(grasps.size());
}
BENCHMARK_CAPTURE(BM_FastPaperMesh, joystick, "joystick")->Iterations(1);
BENCHMARK_CAPTURE(BM_FastPaperMesh, c_shape, "c_shape")->Iterations(1);
BENCHMARK_CAPTURE(BM_FastPaperMesh, teapot, "teapot")->Iterations(1);
BENCHMARK_CAPTURE(BM_FastPaperMesh, cube, "cube")->Iterations(1);
BENCHMARK_CAPTURE(BM_FastPaperMesh, sphere, "sphere")->Iterations(1);

BENCHMARK_CAPTURE(BM_AgreementPaperMesh, joystick, "joystick")
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_AgreementPaperMesh, c_shape, "c_shape")
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_AgreementPaperMesh, teapot, "teapot")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_AgreementPaperMesh, cube, "cube")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_AgreementPaperMesh, sphere, "sphere")->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_CAPTURE(BM_Quality, fast_sphere, Evaluator::kFast, false)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Quality, qhull_sphere, Evaluator::kQhull, false)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Quality, fast_cube, Evaluator::kFast, true)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Quality, qhull_cube, Evaluator::kQhull, true)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FastThroughput, sphere, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FastThroughput, cube, true)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Agreement)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace trigrasp

BENCHMARK_MAIN();
