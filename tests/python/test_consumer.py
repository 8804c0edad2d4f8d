"""A project built against the installed package (`find_package(trigrasp)`) builds the grasp model
with GraspModelOptions and plans the grasp `trigrasp plan` plans: the same q and contacts, bit for
bit, for the same options and seed. Its one source includes every installed header, so each is
self-contained and none is internal."""

import json
import os
import re
import subprocess

import pytest

from conftest import cli_json, mesh_path

BUILD = os.environ.get("TRIGRASP_BUILD_DIR")

CMAKE_LISTS = """cmake_minimum_required(VERSION 3.16)
project(consumer CXX)
find_package(trigrasp REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE trigrasp::trigrasp)
"""

# consumer MESH SEED K RESTARTS [NAME=VALUE ...]: the grasp model's options by their command-line
# names, read with the library's own parsers; prints q and each contact's face and barycentric
# coordinates, every number in 17 significant digits.
MAIN = """%(includes)s
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  using namespace trigrasp;
  const TriangleMesh mesh = LoadMesh(argv[1]);
  GraspModelOptions model_options;
  PlannerOptions options;
  options.seed = std::strtoull(argv[2], nullptr, 10);
  options.K = std::atoi(argv[3]);
  options.restarts = std::atoi(argv[4]);
  for (int i = 5; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::string name = arg.substr(0, arg.find('=')), value = arg.substr(arg.find('=') + 1);
    if (name == "mu") model_options.mu = std::stod(value);
    if (name == "cone_edges") model_options.cone_edges = std::stoi(value);
    if (name == "metric") model_options.metric = ParseMetric(value);
    if (name == "torque_scale") model_options.torque_scale = ParseTorqueScale(value);
    if (name == "torque_origin") model_options.torque_origin = ParseTorqueOrigin(value);
    if (name == "contact") model_options.contact = ParseContactType(value);
    if (name == "torsion") model_options.torsion = ParseTorsion(value);
    if (name == "fingers") options.fingers = std::stoi(value);
  }
  std::string error;
  if (!model_options.IsValid(&error)) {
    std::fprintf(stderr, "%%s\\n", error.c_str());
    return 2;
  }
  const GraspModel model = MakeGraspModel(mesh, model_options);
  options.metric = model_options.metric;
  const PlanResult plan = PlanGrasp(MeshSurface(mesh), model, options);
  std::printf("q %%.17g\\n", plan.q);
  for (const SurfacePoint& p : plan.contacts) {
    std::printf("contact %%d %%.17g %%.17g\\n", p.face, p.alpha1, p.alpha2);
  }
}
"""


def sanitized(build):
    cache = os.path.join(build, "CMakeCache.txt")
    return re.search(r"^TRIGRASP_SANITIZE:BOOL=ON$", open(cache).read(), re.M) is not None


@pytest.fixture(scope="module")
def consumer(tmp_path_factory):
    if not BUILD:
        pytest.skip("TRIGRASP_BUILD_DIR (the build folder to install) is not set")
    root = tmp_path_factory.mktemp("consumer")
    prefix = root / "prefix"
    subprocess.run(["cmake", "--install", BUILD, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    include = prefix / "include"
    headers = sorted(str(p.relative_to(include)) for p in include.rglob("*.h"))
    assert headers and not [h for h in headers if "/internal/" in h or h.startswith("internal/")]
    assert "trigrasp/grasp/grasp_model.h" in headers
    source = root / "src"
    source.mkdir()
    (source / "CMakeLists.txt").write_text(CMAKE_LISTS)
    (source / "main.cpp").write_text(
        MAIN % {"includes": "\n".join('#include "%s"' % h for h in headers)})
    env = dict(os.environ)
    if sanitized(BUILD):
        # As test_readme.py says: the sanitizer runtimes, and the program compiled with them.
        env["LDFLAGS"] = env["CXXFLAGS"] = "-fsanitize=address,undefined"
    build = root / "build"
    for command in (["cmake", "-S", str(source), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                     "-DCMAKE_PREFIX_PATH=" + str(prefix)],
                    ["cmake", "--build", str(build)]):
        run = subprocess.run(command, env=env, capture_output=True, text=True)
        assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return str(build / "consumer")


def plan_with(consumer, name, seed, K, restarts, options):
    out = subprocess.run([consumer, mesh_path(name), str(seed), str(K), str(restarts),
                          *("%s=%s" % item for item in options.items())],
                         capture_output=True, text=True, check=True).stdout.split("\n")
    q = float(out[0].split()[1])
    contacts = [(int(w[1]), float(w[2]), float(w[3])) for w in
                (line.split() for line in out[1:] if line)]
    return q, contacts


CASES = [
    ("joystick", {}),
    ("teapot", {"mu": "0.3", "cone_edges": "6", "torque_scale": "mean_radius"}),
    ("c_shape", {"torque_origin": "bbox-centre", "metric": "linf", "fingers": "3"}),
    ("sphere", {"contact": "soft", "torsion": "0.02rho", "fingers": "2", "mu": "0.8"}),
    ("cube", {"torque_scale": "0.7", "contact": "soft", "torsion": "0.01"}),
]


@pytest.mark.parametrize("name,options", CASES, ids=[c[0] for c in CASES])
def test_the_installed_library_plans_the_commands_grasp(consumer, name, options):
    for seed in (3, 11):
        q, contacts = plan_with(consumer, name, seed, 30, 3, options)
        flags = ["--%s=%s" % (k.replace("_", "-"), v) for k, v in options.items()]
        record = cli_json("plan", mesh_path(name), "--seed", seed, "--K", 30, "--restarts", 3,
                          *flags)
        assert q == record["q"]
        assert contacts == [(c["face"], c["bary"][0], c["bary"][1]) for c in record["contacts"]]
        assert record["force_closure"] == (q > 0)
