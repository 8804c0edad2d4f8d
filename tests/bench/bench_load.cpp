// Loading benchmarks: UV spheres from about 10^3 to 10^6 triangles, in every encoding the
// loader reads, through LoadMesh (the one-pass readers, the repair and the mesh) and through
// the reference path (the line check and CGAL's readers instead of the one pass). The time per
// triangle is the `per_triangle` counter. Run:
//   build/bin/bench_load --benchmark_report_aggregates_only=true
// or, to write the 1,046,528-triangle sphere in every encoding into DIR and exit (for
// analysis/load_cost.py, which times the commands on those files):
//   build/bin/bench_load --write DIR
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "tests/mesh_encodings.h"
#include "tests/test_meshes.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/read_soup.h"
#include "trigrasp/mesh/repair_soup.h"

namespace trigrasp {
namespace {

namespace fs = std::filesystem;

// (segments, rings) of the spheres: 1,024, 10,000, 99,840 and 1,046,528 triangles.
constexpr int kSizes[][2] = {{32, 17}, {100, 51}, {320, 157}, {1024, 512}};
const char* const kEncodings[] = {".off",        ".obj",       "_ascii.ply",
                                  "_binary.ply", "_ascii.stl", "_binary.stl"};

const fs::path& Folder() {
  static const fs::path folder = [] {
    fs::path dir =
        fs::temp_directory_path() / ("trigrasp_bench_load_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
  }();
  return folder;
}

// The sphere of size s written in every encoding, once; the path of one of them.
std::string SpherePath(int size, int encoding) {
  static std::map<int, std::string> stems;
  auto it = stems.find(size);
  if (it == stems.end()) {
    const std::string stem = (Folder() / ("sphere" + std::to_string(size))).string();
    testing_meshes::WriteEncodings(testing_meshes::UvSphere(kSizes[size][0], kSizes[size][1]), stem,
                                   9);
    it = stems.emplace(size, stem).first;
  }
  return it->second + kEncodings[encoding];
}

void Report(benchmark::State& state, const TriangleMesh& mesh, const std::string& path) {
  state.counters["triangles"] = mesh.num_faces();
  state.counters["MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  // Seconds per triangle (printed with its unit, e.g. 650ns).
  state.counters["per_triangle"] = benchmark::Counter(
      static_cast<double>(mesh.num_faces()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// args: size index, encoding index
void BM_Load(benchmark::State& state) {
  const std::string path =
      SpherePath(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    const TriangleMesh mesh = LoadMesh(path);
    benchmark::DoNotOptimize(mesh.area());
  }
  Report(state, LoadMesh(path), path);
}

void BM_LoadReference(benchmark::State& state) {
  const std::string path =
      SpherePath(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    const TriangleMesh mesh(RepairPolygonSoup(internal::ReadPolygonSoupReference(path)));
    benchmark::DoNotOptimize(mesh.area());
  }
  Report(state, LoadMesh(path), path);
}

void Arguments(benchmark::internal::Benchmark* b) {
  b->ArgNames({"size", "encoding"});
  for (int size = 0; size < 4; ++size)
    for (int encoding = 0; encoding < 6; ++encoding) b->Args({size, encoding});
  // No MinTime here: Google Benchmark's default (0.5 s) holds, and --benchmark_min_time can
  // change it (tests/bench/bench.py --quick does).
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Load)->Apply(Arguments);
BENCHMARK(BM_LoadReference)->Apply(Arguments);

}  // namespace
}  // namespace trigrasp

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--write") == 0) {
    trigrasp::fs::create_directories(argv[2]);
    trigrasp::testing_meshes::WriteEncodings(trigrasp::testing_meshes::UvSphere(1024, 512),
                                             std::string(argv[2]) + "/sphere_1046528", 9);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ignored;
  trigrasp::fs::remove_all(trigrasp::Folder(), ignored);
  return 0;
}
