// Batch quality in C++, the reference for the Python module's trigrasp.quality: Q of B grasps
// given as raw arrays, one thread, the library's public calls per grasp (ContactAt,
// ContactWrenches, EvaluateQuality with the planner's default model).
//   bench_batch_quality MESH FACES BARY N REPEATS
// FACES: B*N int64 (row-major (B, N)); BARY: B*N*2 float64 (row-major (B, N, 2)), as numpy's
// tofile writes them. Prints one line per repeat: "seconds_per_grasp SECONDS sum_q SUM".
// tests/bench/bench_python_quality.py runs it beside the Python module, alternating.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/quality/quality.h"

namespace {

template <typename T>
std::vector<T> ReadRaw(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const auto bytes = static_cast<std::size_t>(in.tellg());
  std::vector<T> values(bytes / sizeof(T));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(bytes));
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: bench_batch_quality MESH FACES BARY N REPEATS\n";
    return 2;
  }
  using namespace trigrasp;
  const TriangleMesh mesh = LoadMesh(argv[1]);
  const std::vector<std::int64_t> faces = ReadRaw<std::int64_t>(argv[2]);
  const std::vector<double> bary = ReadRaw<double>(argv[3]);
  const long n = std::stol(argv[4]);
  const int repeats = std::stoi(argv[5]);
  const long B = static_cast<long>(faces.size()) / n;
  const GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  const QualityOptions options = GraspQualityOptions(model, Metric::kL1, Evaluator::kFast);
  std::vector<Contact> contacts(n);
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    double sum = 0.0;
    for (long b = 0; b < B; ++b) {
      for (long i = 0; i < n; ++i) {
        SurfacePoint p;
        p.face = static_cast<int>(faces[b * n + i]);
        p.alpha1 = bary[2 * (b * n + i)];
        p.alpha2 = bary[2 * (b * n + i) + 1];
        contacts[i] = ContactAt(mesh, p);
      }
      sum += EvaluateQuality(ContactWrenches(contacts, model), options).q;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("seconds_per_grasp %.6e sum_q %.17g\n", seconds / static_cast<double>(B), sum);
  }
  return 0;
}
