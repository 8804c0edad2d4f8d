// Microseconds per evaluation of Q for 4 contacts x 8 cone edges on random sphere and cube
// grasps, one benchmark per evaluator and shape, so the evaluators appear side by side:
//   build/bin/bench_quality [--benchmark_filter=Sphere]
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

constexpr int kContacts = 4;
constexpr int kEdges = 8;
constexpr int kGrasps = 64;  // cycled through, so one lucky grasp does not set the time

// Points on the unit sphere with radial outward normals; c = 0, rho = 1.
std::vector<Contact> SphereGrasp(Rng& rng) {
  std::vector<Contact> contacts(kContacts);
  for (Contact& c : contacts) {
    Eigen::Vector3d v(StandardNormal(rng), StandardNormal(rng), StandardNormal(rng));
    c.p = v.normalized();
    c.n_out = c.p;
  }
  return contacts;
}

// Uniform points on the faces of the cube [-1, 1]^3 with the faces' normals; c = 0,
// rho = sqrt(3) (the corner).
std::vector<Contact> CubeGrasp(Rng& rng) {
  std::vector<Contact> contacts(kContacts);
  for (Contact& c : contacts) {
    const int face = UniformInt(rng, 6);
    const int axis = face / 2;
    const double side = face % 2 ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k) c.p[k] = 2.0 * Uniform01(rng) - 1.0;
    c.p[axis] = side;
    c.n_out = side * Eigen::Vector3d::Unit(axis);
  }
  return contacts;
}

std::vector<Wrenches> Grasps(bool cube) {
  Rng rng = StreamRng(2024, cube ? 1 : 0);
  GraspModel model;
  model.mu = 0.5;
  model.cone_edges = kEdges;
  model.torque_scale = cube ? std::sqrt(3.0) : 1.0;
  std::vector<Wrenches> grasps;
  for (int i = 0; i < kGrasps; ++i) {
    grasps.push_back(ContactWrenches(cube ? CubeGrasp(rng) : SphereGrasp(rng), model));
  }
  return grasps;
}

void BM_Quality(benchmark::State& state, Evaluator evaluator, Metric metric, bool cube) {
  const std::vector<Wrenches> grasps = Grasps(cube);
  QualityOptions options;
  options.evaluator = evaluator;
  options.metric = metric;
  options.group_size = kEdges;
  size_t i = 0;
  long closures = 0, retries = 0, evaluations = 0;
  std::string ran;
  for (auto _ : state) {
    const QualityResult r = EvaluateQuality(grasps[i++ % grasps.size()], options);
    benchmark::DoNotOptimize(r.q);
    closures += r.force_closure;
    retries +=
        r.fallback != QualityFallback::kNone || r.degeneracy.find("retried") != std::string::npos;
    ++evaluations;
    ran = EvaluatorName(r.evaluator);
  }
  state.counters["force_closure"] = static_cast<double>(closures) / evaluations;
  state.counters["retried"] = static_cast<double>(retries) / evaluations;
  state.SetLabel(std::string("ran ") + ran);
}

void Register() {
  for (const bool cube : {false, true}) {
    for (const Evaluator evaluator : {Evaluator::kQhull, Evaluator::kFast}) {
      for (const Metric metric : {Metric::kL1, Metric::kLinf}) {
        // The enumerating reference would build the hull of 8^4 = 4096 Minkowski points, which
        // takes minutes per grasp: only the fast evaluator is timed on L-infinity.
        if (metric == Metric::kLinf && evaluator == Evaluator::kQhull) continue;
        const std::string name = std::string("Quality/") + (cube ? "cube" : "sphere") + "/" +
                                 EvaluatorName(evaluator) + "/" + MetricName(metric);
        benchmark::RegisterBenchmark(name.c_str(), BM_Quality, evaluator, metric, cube)
            ->Unit(benchmark::kMicrosecond)
            ->MinTime(0.5);
      }
    }
  }
}

}  // namespace
}  // namespace trigrasp

int main(int argc, char** argv) {
  trigrasp::Register();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
