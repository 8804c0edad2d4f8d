"""Loading at scan size: `trigrasp info` and `trigrasp plan --seed 1` on the 1,046,528-triangle
UV sphere in every encoding the loader reads (a benchmark, not a target).

    python3 analysis/load_cost.py [BUILD_DIR] [--repeat N]

BUILD_DIR (default build) holds bin/trigrasp and bin/bench_load; bench_load --write writes the
six files into a temporary folder, removed at the end. Per file: its size, the median wall time
of N runs (default 3) of each command, and the command's peak resident memory (ru_maxrss) in MB
and in bytes per triangle. Run from the repository root on an otherwise idle machine.
"""
import argparse, os, shutil, statistics, subprocess, sys, tempfile, time

TRIANGLES = 1046528
ENCODINGS = [".off", ".obj", "_ascii.ply", "_binary.ply", "_ascii.stl", "_binary.stl"]


def run(command):
    """Wall seconds and peak resident kilobytes of one run of command."""
    start = time.perf_counter()
    child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    stderr = child.stderr.read().decode()
    child.stderr.close()
    if status != 0:
        sys.exit("load_cost: %s failed: %s" % (" ".join(command), stderr.strip()))
    return seconds, usage.ru_maxrss


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("build", nargs="?", default="build")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    trigrasp = os.path.join(args.build, "bin", "trigrasp")
    bench = os.path.join(args.build, "bin", "bench_load")
    for tool in (trigrasp, bench):
        if not os.access(tool, os.X_OK):
            sys.exit("load_cost: %s is not built (cmake --build %s)" % (tool, args.build))
    folder = tempfile.mkdtemp(prefix="trigrasp_load_cost_")
    try:
        stem = os.path.join(folder, "sphere_%d" % TRIANGLES)
        subprocess.run([bench, "--write", folder], check=True)
        true_s = statistics.median(run(["/bin/true"])[0] for _ in range(args.repeat))
        print("%d triangles; /bin/true %.1f ms; median of %d runs" %
              (TRIANGLES, 1000 * true_s, args.repeat))
        print("%-12s %8s %9s %9s %9s %8s" % ("encoding", "MB", "info s", "plan s", "peak MB",
                                               "B/tri"))
        for encoding in ENCODINGS:
            path = stem + encoding
            info = [run([trigrasp, "info", path]) for _ in range(args.repeat)]
            plan = [run([trigrasp, "plan", path, "--seed", "1"]) for _ in range(args.repeat)]
            peak = max(kb for _, kb in info + plan)
            print("%-12s %8.1f %9.2f %9.2f %9.0f %8.0f" % (
                encoding.lstrip("_"), os.path.getsize(path) / 1e6,
                statistics.median(s for s, _ in info), statistics.median(s for s, _ in plan),
                peak / 1024, peak * 1024 / TRIANGLES))
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
