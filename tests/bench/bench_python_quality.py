"""The Python module's batch quality beside the C++ loop, side by side in one run.

    PYTHONPATH=build/python python3 tests/bench/bench_python_quality.py \
        --bench build/bin/bench_batch_quality [--grasps 100000] [--repeats 5] [--mesh M ...] \
        [--json FILE]

For each mesh: 100,000 random grasps of 4 contacts (faces uniform, barycentric coordinates
uniform in the triangle, numpy seed 1), Q of each with the default model (mu 0.5, 8 cone
edges, torques about the centre of mass over the largest radius). trigrasp.quality(...,
threads=1) and bench_batch_quality (the same grasps from raw files, the library's public calls
per grasp, one thread) run alternately `repeats` times; prints the median seconds per grasp of
each, their ratio, and whether the two gave the same Q (their sums in order agree bit for bit).
With --json, also writes every repeat's seconds per grasp of both, per mesh, to FILE (for
tests/bench/report.py).
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

import trigrasp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", required=True, help="the bench_batch_quality executable")
    parser.add_argument("--grasps", type=int, default=100000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", help="also write the measurements to this JSON file")
    parser.add_argument("--mesh", nargs="*", default=[
        os.path.join(ROOT, "datasets", "meshes", m + ".off")
        for m in ("joystick", "c_shape", "teapot", "cube", "sphere")])
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}")
    print(f"grasps: {args.grasps} x 4 contacts, repeats: {args.repeats}, one thread\n")
    print("| mesh | Python s/grasp | C++ s/grasp | Python / C++ | same Q |")
    print("|---|---|---|---|---|")
    meshes = []
    with tempfile.TemporaryDirectory() as tmp:
        for path in args.mesh:
            mesh = trigrasp.load(path)
            rng = np.random.default_rng(1)
            faces = rng.integers(0, mesh.num_faces, size=(args.grasps, 4), dtype=np.int64)
            bary = rng.random((args.grasps, 4, 2))
            flip = bary.sum(axis=2) > 1
            bary[flip] = 1 - bary[flip]
            faces.tofile(os.path.join(tmp, "faces"))
            bary.tofile(os.path.join(tmp, "bary"))
            py, cpp, same = [], [], True
            for _ in range(args.repeats):
                start = time.perf_counter()
                q = trigrasp.quality(mesh, faces, bary, threads=1)
                py.append((time.perf_counter() - start) / args.grasps)
                out = subprocess.run(
                    [args.bench, path, os.path.join(tmp, "faces"), os.path.join(tmp, "bary"),
                     "4", "1"], capture_output=True, text=True, check=True).stdout.split()
                cpp.append(float(out[1]))
                total = 0.0
                for x in q.tolist():  # in order, as the C++ loop adds them
                    total += x
                same = same and float(out[3]) == total
            p, c = np.median(py), np.median(cpp)
            print(f"| {os.path.basename(path)} | {p:.3e} | {c:.3e} | {p / c:.3f} | "
                  f"{'yes' if same else 'NO'} |", flush=True)
            meshes.append({"mesh": os.path.splitext(os.path.basename(path))[0],
                           "python_seconds_per_grasp": py, "cpp_seconds_per_grasp": cpp,
                           "same_q": same})
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"grasps": args.grasps, "contacts": 4, "repeats": args.repeats,
                       "threads": 1, "meshes": meshes}, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    sys.exit(main())
