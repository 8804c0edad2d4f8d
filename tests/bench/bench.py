#!/usr/bin/env python3
"""Runs the benchmarks side by side with their references and writes docs/performance.md.

    python3 tests/bench/bench.py [--root ROOT] [--build BUILD] [--quick] [--out DIR]
    (what `./reproduce bench [--quick]` runs, after building BUILD in Release with benchmarks)

Each measurement and its reference run in the same invocation, one after the other or
alternating, so that the machine's state (other processes, its clock) is the same for both:

  q_evaluation    bench_fast_quality: the fast evaluator and a full qhull hull on random grasps
                  of each paper mesh (Google Benchmark JSON)
  cli_quality     `trigrasp quality` on random joystick grasps, fast and --evaluator qhull,
                  and on an empty file (the start-up and the mesh's loading)
  loading         bench_load: LoadMesh and CGAL's readers (BM_LoadReference) per encoding, on a
                  UV sphere of 1,046,528 triangles (Google Benchmark JSON)
  startup         `trigrasp --help` and `trigrasp info cube.off` beside /bin/true
  python_quality  bench_python_quality.py: the Python module's batch Q and the C++ loop
  episodes        `trigrasp plan` in the calibrated setting (paper_figures/calibration.json),
                  1 thread: the walk alone, --polish and --polish-effort thorough, same seeds
  simulate        `trigrasp simulate` (its defaults, one thread) of planned grasps on UV spheres
                  of about 1k, 10k and 100k triangles: seconds per grasp (when MuJoCo is built)
  smooth          `trigrasp smooth` in Table V's setting and seeds (analysis/table5.py), 1
                  thread: the CPU time of its episodes and their Q; and one episode per mesh
                  under callgrind (valgrind), its instructions by what spends them

The JSON files go to DIR (default build/bench; with --quick build/bench-quick), with run.json
(the machine, the counts, every command); then tests/bench/report.py writes the report from them:
docs/performance.md, or DIR/performance.md with --quick or --out. --quick uses tiny counts: a
smoke run of the whole chain in about a minute whose figures mean nothing.
"""
import argparse
import json
import os
import platform
import re
import resource
import shlex
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import report  # noqa: E402  (tests/bench/report.py)

MESHES = report.PAPER_MESHES

# The counts of a full run (about 15 minutes on 2 cores, 4 of them the smooth baseline's episodes
# and profiles) and of --quick (a smoke run).
FULL = {
    "q_qhull_grasps": 2000, "q_fast_grasps": 20000,
    "cli_qhull_grasps": 2000, "cli_fast_grasps": 20000, "cli_repeats": 3,
    "load_size": 3, "load_repetitions": 3,
    "startup_runs": 30,
    "python_grasps": 50000, "python_repeats": 5,
    "episodes": 51, "episode_chunks": 3,
    # Grasps per size (by SIMULATE_SPHERES index): the 100k sphere's grasp takes minutes.
    "simulate_grasps": {0: 2, 1: 1, 2: 1},
    "smooth_episodes": None,  # Table V's (analysis/table5.py's SMOOTH_EPISODES)
}
QUICK = {
    "q_qhull_grasps": 10, "q_fast_grasps": 100,
    "cli_qhull_grasps": 10, "cli_fast_grasps": 100, "cli_repeats": 1,
    "load_size": 0, "load_repetitions": 2, "load_min_time": 0.01,
    "startup_runs": 3,
    "python_grasps": 200, "python_repeats": 2,
    "episodes": 2, "episode_chunks": 1,
    "simulate_grasps": {0: 1}, "simulate_flags": ["--directions", "2",
                                                                    "--bisections", "2"],
    "smooth_episodes": 1, "smooth_restarts": 2, "smooth_max_iter": 5,
}
# (segments, rings) of bench_load's spheres, by size index: their triangles.
LOAD_TRIANGLES = {0: 1024, 1: 10000, 2: 99840, 3: 1046528}


def fail(message):
    print("trigrasp: error: bench: %s" % message, file=sys.stderr)
    sys.exit(2)


def log(message):
    print("[bench] %s" % message, file=sys.stderr, flush=True)


class Runner:
    """Runs commands from the repository root and keeps each one's text as the report shows it
    (paths relative to the root)."""

    def __init__(self, root, build, out):
        self.root, self.build, self.out = root, build, out

    def rel(self, path):
        path = os.path.abspath(path)
        return os.path.relpath(path, self.root) if path.startswith(self.root + os.sep) else path

    def text(self, argv, env=None):
        words = ["%s=%s" % kv for kv in (env or {}).items()] + [self.rel(a) if os.path.isabs(a)
                                                               else a for a in argv]
        return " ".join(shlex.quote(w) for w in words)

    def run(self, argv, env=None, stdout=None, log_name=None):
        full_env = dict(os.environ)
        full_env.update(env or {})
        with open(os.path.join(self.out, log_name), "w") if log_name else open(os.devnull,
                                                                               "w") as sink:
            done = subprocess.run(argv, cwd=self.root, env=full_env,
                                  stdout=stdout if stdout is not None else sink, stderr=sink)
        if done.returncode != 0:
            fail("%s exited with %d%s" % (self.text(argv, env), done.returncode,
                                         " (see %s)" % os.path.join(self.out, log_name)
                                         if log_name else ""))

    def wall(self, argv, stdout_path=None):
        """Seconds of wall time of one run of argv (its output to stdout_path or discarded)."""
        with open(stdout_path or os.devnull, "w") as sink:
            start = time.perf_counter()
            done = subprocess.run(argv, cwd=self.root, stdout=sink, stderr=subprocess.DEVNULL)
            seconds = time.perf_counter() - start
        if done.returncode != 0:
            fail("%s exited with %d" % (self.text(argv), done.returncode))
        return seconds

    def binary(self, name):
        path = os.path.join(self.build, "bin", name)
        if not os.access(path, os.X_OK):
            fail("%s: not built (configure with -DTRIGRASP_BUILD_BENCHMARKS=ON and build it)" %
                 self.rel(path))
        return path


def q_evaluation(r, counts, commands):
    env = {"TRIGRASP_MESH_AGREEMENT_GRASPS": str(counts["q_qhull_grasps"]),
           "TRIGRASP_MESH_FAST_GRASPS": str(counts["q_fast_grasps"])}
    argv = [r.binary("bench_fast_quality"), "--benchmark_filter=BM_AgreementPaperMesh",
            "--benchmark_out=q_evaluation.json", "--benchmark_out_format=json"]
    commands["q_evaluation"] = r.text(argv, env)
    argv[2] = "--benchmark_out=" + os.path.join(r.out, "q_evaluation.json")
    r.run(argv, env, log_name="q_evaluation.log")


def cli_quality(r, counts, commands):
    trigrasp = r.binary("trigrasp")
    mesh = os.path.join(r.root, "datasets", "meshes", "joystick.off")
    lines = subprocess.run(
        [sys.executable, os.path.join(HERE, "random_grasps.py"), mesh,
         str(counts["cli_fast_grasps"])], check=True, capture_output=True, text=True).stdout
    lines = lines.splitlines(keepends=True)
    files = {"fast": os.path.join(r.out, "grasps.jsonl"),
             "qhull": os.path.join(r.out, "grasps_qhull.jsonl"),
             "empty": os.path.join(r.out, "grasps_empty.jsonl")}
    with open(files["fast"], "w") as f:
        f.writelines(lines)
    with open(files["qhull"], "w") as f:  # the first lines of the same sequence
        f.writelines(lines[:counts["cli_qhull_grasps"]])
    open(files["empty"], "w").close()
    runs = {  # label: (argv, input file, output file)
        "fast": ([trigrasp, "quality", "--mesh", mesh, files["fast"]], None),
        "fast_small": ([trigrasp, "quality", "--mesh", mesh, files["qhull"]], "q_fast.jsonl"),
        "qhull": ([trigrasp, "quality", "--mesh", mesh, "--evaluator", "qhull", files["qhull"]],
                  "q_qhull.jsonl"),
        "empty": ([trigrasp, "quality", "--mesh", mesh, files["empty"]], None),
    }
    seconds = {label: [] for label in runs}
    for _ in range(counts["cli_repeats"]):  # alternating, so that a drift touches all alike
        for label, (argv, output) in runs.items():
            for _ in range(5 if label == "empty" else 1):
                seconds[label].append(
                    r.wall(argv, os.path.join(r.out, output) if output else None))
    # Agreement of the two evaluators through the command, line by line.
    fast = [json.loads(x) for x in open(os.path.join(r.out, "q_fast.jsonl"))]
    qhull = [json.loads(x) for x in open(os.path.join(r.out, "q_qhull.jsonl"))]
    if len(fast) != len(qhull) or len(fast) != counts["cli_qhull_grasps"]:
        fail("trigrasp quality wrote %d and %d lines for %d grasps" %
             (len(fast), len(qhull), counts["cli_qhull_grasps"]))
    result = {
        "mesh": "joystick",
        "grasps": {"fast": counts["cli_fast_grasps"], "fast_small": counts["cli_qhull_grasps"],
                   "qhull": counts["cli_qhull_grasps"], "empty": 0},
        "seconds": seconds,
        "max_abs_diff": max((abs(a["q"] - b["q"]) for a, b in zip(fast, qhull)), default=0.0),
        "fc_mismatch": sum(a["force_closure"] != b["force_closure"] for a, b in zip(fast, qhull)),
        "commands": {
            "grasps": "python3 tests/bench/random_grasps.py datasets/meshes/joystick.off %d > "
                      "grasps.jsonl (the first %d lines: grasps_qhull.jsonl)" %
                      (counts["cli_fast_grasps"], counts["cli_qhull_grasps"]),
            "fast": r.text(runs["fast"][0]).replace(r.rel(files["fast"]), "grasps.jsonl"),
            "qhull": r.text(runs["qhull"][0]).replace(r.rel(files["qhull"]),
                                                      "grasps_qhull.jsonl"),
            "empty": r.text(runs["empty"][0]).replace(r.rel(files["empty"]), "empty.jsonl"),
        },
    }
    for f in list(files.values()) + [os.path.join(r.out, "q_fast.jsonl"),
                                     os.path.join(r.out, "q_qhull.jsonl")]:
        os.remove(f)
    commands["cli_quality"] = result["commands"]["fast"]
    with open(os.path.join(r.out, "cli_quality.json"), "w") as f:
        json.dump(result, f, indent=1)


def loading(r, counts, commands):
    argv = [r.binary("bench_load"),
            "--benchmark_filter=^BM_Load(Reference)?/size:%d/" % counts["load_size"],
            "--benchmark_repetitions=%d" % counts["load_repetitions"]]
    if "load_min_time" in counts:
        argv.append("--benchmark_min_time=%g" % counts["load_min_time"])
    argv += ["--benchmark_enable_random_interleaving=true", "--benchmark_out=loading.json",
             "--benchmark_out_format=json"]
    commands["loading"] = r.text(argv)
    argv[-2] = "--benchmark_out=" + os.path.join(r.out, "loading.json")
    r.run(argv, log_name="loading.log")


def startup(r, counts, commands):
    trigrasp = r.binary("trigrasp")
    cube = os.path.join(r.root, "datasets", "meshes", "cube.off")
    runs = {"true": ["/bin/true"], "help": [trigrasp, "--help"],
            "info": [trigrasp, "info", cube]}
    for argv in runs.values():  # once each, so that the files are in the page cache
        r.wall(argv)
    seconds = {label: [] for label in runs}
    for _ in range(counts["startup_runs"]):
        for label, argv in runs.items():
            seconds[label].append(r.wall(argv))
    result = {"runs": counts["startup_runs"], "seconds": seconds,
              "commands": {label: r.text(argv) for label, argv in runs.items()}}
    commands["startup"] = "python3 subprocess.run of each, alternating, %d runs each" % (
        counts["startup_runs"])
    with open(os.path.join(r.out, "startup.json"), "w") as f:
        json.dump(result, f, indent=1)


def python_quality(r, counts, commands):
    module_dir = os.path.join(r.build, "python")
    package = os.path.join(module_dir, "trigrasp")
    if not any(n.startswith("_core.") and n.endswith(".so") for n in
               (os.listdir(package) if os.path.isdir(package) else [])):
        fail("%s: no Python module built (pybind11 missing?)" % r.rel(module_dir))
    env = {"PYTHONPATH": module_dir}
    argv = [sys.executable, os.path.join(HERE, "bench_python_quality.py"),
            "--bench", r.binary("bench_batch_quality"),
            "--grasps", str(counts["python_grasps"]), "--repeats", str(counts["python_repeats"]),
            "--json", "python_quality.json"]
    commands["python_quality"] = r.text(["python3"] + argv[1:], {"PYTHONPATH": "build/python"})
    argv[-1] = os.path.join(r.out, "python_quality.json")
    r.run(argv, env, log_name="python_quality.log")


# The variants of `trigrasp plan` the episodes section compares: label, flags.
EPISODE_VARIANTS = [("walk", []), ("polish", ["--polish"]),
                    ("thorough", ["--polish-effort", "thorough"])]


def episodes(r, counts, commands):
    trigrasp = r.binary("trigrasp")
    with open(os.path.join(r.root, "paper_figures", "calibration.json")) as f:
        chosen = json.load(f)["chosen"]
    setting = ["--mu", "%g" % chosen["mu"], "--cone-edges", str(chosen["cone_edges"]),
               "--torque-scale", chosen["torque_scale"]]
    n, chunks = counts["episodes"], counts["episode_chunks"]
    # Seeds 1..n in chunks; per chunk every variant in turn, so that a drift of the machine's
    # speed touches the three alike.
    bounds = [1 + n * k // chunks for k in range(chunks + 1)]
    result = {"episodes": n, "threads": 1, "setting": chosen, "meshes": {}, "commands": {}}
    for mesh in MESHES:
        path = os.path.join(r.root, "datasets", "meshes", mesh + ".off")
        records = {label: [] for label, _ in EPISODE_VARIANTS}
        for lo, hi in zip(bounds, bounds[1:]):
            for label, flags in EPISODE_VARIANTS:
                argv = [trigrasp, "plan", path] + setting + [
                    "--seed", str(lo), "--episodes", str(hi - lo), "--threads", "1"] + flags
                out = os.path.join(r.out, "episodes.jsonl")
                r.run(argv, stdout=open(out, "w"))
                for line in open(out):
                    rec = json.loads(line)
                    records[label].append({"seed": rec["seed"], "seconds": rec["seconds"],
                                           "q": rec["q"], "evaluations": rec["evaluations"]})
                os.remove(out)
        result["meshes"][mesh] = records
    for label, flags in EPISODE_VARIANTS:
        result["commands"][label] = r.text(
            [trigrasp, "plan", "datasets/meshes/MESH.off"] + setting +
            ["--seed", "1", "--episodes", str(n), "--threads", "1"] + flags)
    commands["episodes"] = result["commands"]["walk"]
    with open(os.path.join(r.out, "episodes.json"), "w") as f:
        json.dump(result, f, indent=1)


# (segments, rings) of the UV spheres `simulate` uses, by size index (their triangles are
# LOAD_TRIANGLES'), radius 5 cm.
SIMULATE_SPHERES = {0: (32, 17), 1: (100, 51), 2: (312, 161)}


def write_uv_sphere(path, segments, rings, radius=0.05):
    """A closed UV sphere: 2 poles and rings - 1 rings of `segments` vertices;
    2 segments (rings - 1) outward triangles."""
    import math
    v = [(0.0, 0.0, radius)]
    for i in range(1, rings):
        theta = math.pi * i / rings
        for j in range(segments):
            phi = 2 * math.pi * j / segments
            v.append((radius * math.sin(theta) * math.cos(phi),
                      radius * math.sin(theta) * math.sin(phi), radius * math.cos(theta)))
    v.append((0.0, 0.0, -radius))
    south = len(v) - 1
    f = []
    ring = lambda i, j: 1 + (i - 1) * segments + j % segments  # noqa: E731
    for j in range(segments):
        f.append((0, ring(1, j), ring(1, j + 1)))
        f.append((south, ring(rings - 1, j + 1), ring(rings - 1, j)))
    for i in range(1, rings - 1):
        for j in range(segments):
            a, b = ring(i, j), ring(i, j + 1)
            c, d = ring(i + 1, j), ring(i + 1, j + 1)
            f += [(a, c, d), (a, d, b)]
    with open(path, "w") as out:
        out.write("OFF\n%d %d 0\n" % (len(v), len(f)))
        out.writelines("%.17g %.17g %.17g\n" % p for p in v)
        out.writelines("3 %d %d %d\n" % t for t in f)
    return len(f)


def simulate(r, counts, commands):
    trigrasp = r.binary("trigrasp")
    if not os.access(os.path.join(r.build, "bin", "trigrasp-simulate"), os.X_OK):
        log("simulate: trigrasp-simulate not built (MuJoCo missing): step skipped")
        return
    flags = counts.get("simulate_flags", [])
    result = {"threads": 1, "flags": flags, "sizes": []}
    for size, n in sorted(counts["simulate_grasps"].items()):
        segments, rings = SIMULATE_SPHERES[size]
        mesh = os.path.join(r.out, "uv_sphere_%d.off" % size)
        triangles = write_uv_sphere(mesh, segments, rings)
        grasps = os.path.join(r.out, "simulate_grasps.jsonl")
        r.run([trigrasp, "plan", mesh, "--seed", "1", "--episodes", str(n), "--threads", "1",
               "--out", grasps])
        sims = os.path.join(r.out, "simulate.jsonl")
        argv = [trigrasp, "simulate", mesh, grasps, "--threads", "1", "--out", sims] + flags
        import resource
        cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        r.run(argv)
        wall = time.perf_counter() - start
        cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
        with open(sims) as f:  # one record is written as one object, more as JSON Lines
            text = f.read()
        try:
            records = [json.loads(text)]
        except ValueError:
            records = [json.loads(line) for line in text.splitlines() if line.strip()]
        result["sizes"].append({
            "triangles": triangles, "grasps": n, "process_seconds": wall,
            "process_cpu_seconds": cpu,
            "seconds": [rec["seconds"] for rec in records],
            "prisms": [rec["prisms"] for rec in records],
            "held": [rec["held"] for rec in records]})
        for path in (mesh, grasps, sims):
            os.remove(path)
        # After each size, so that an interrupted run keeps the sizes it measured.
        result["command"] = r.text([trigrasp, "simulate", "SPHERE.off", "GRASPS.jsonl",
                                    "--threads", "1"] + flags)
        commands["simulate"] = result["command"]
        with open(os.path.join(r.out, "simulate.json"), "w") as f:
            json.dump(result, f, indent=1)


# What spends an episode's instructions (callgrind's inclusive counts, by function and by call):
SOLVES = "trigrasp::smooth::OptimizeOnPatches("  # a restart's solve, its set-up and its check
NLP = "trigrasp::smooth::(anonymous namespace)::GraspNlp::"
INCLUSIVE = {  # part: functions whose inclusive counts it sums
    "q": [NLP + "eval_f(", NLP + "eval_grad_f("],  # Q and its gradient at Ipopt's request
    "mumps": ["dmumps_c ["],  # Ipopt's linear algebra (MUMPS)
    "solves": [SOLVES],
    "projections": ["trigrasp::smooth::ProjectToPatch("],  # the starts onto their patches
    "walker": ["trigrasp::PlanGrasp("],  # the walker's run that gives the starts
}
CALLS = {  # part: (caller, callee) calls whose counts it sums
    "q": [(SOLVES, NLP + "Quality(")],  # Q at each restart's start and end
    "check": [(SOLVES, "trigrasp::GraspQuality(")],  # the result again with qhull
}


def callgrind_parts(annotated):
    """{part: instructions} of `callgrind_annotate --inclusive=yes --tree=caller`, and the
    program's total: each block lists the callers of a function (`<` lines, the count of their
    calls) and then the function (`*`, its inclusive count)."""
    def name(text):
        text = text.strip()
        return text.split(":", 1)[1] if text.startswith("???:") or "/" in text.split(":", 1)[0] \
            else text

    total, parts, callers = None, {}, []
    for line in annotated.splitlines():
        m = re.match(r"^\s*([\d,]+) (?:\([ \d.]+%\)\s+)?([<*] )?\s*(.*)$", line)
        if not m:
            callers = []
            continue
        count, mark, rest = int(m.group(1).replace(",", "")), m.group(2), m.group(3)
        if rest.startswith("PROGRAM TOTALS"):
            total = count
        elif mark == "< ":
            callers.append((name(rest), count))
        elif mark == "* ":
            function = name(rest)
            for part, names in INCLUSIVE.items():
                if any(function.startswith(n) for n in names):
                    parts[part] = parts.get(part, 0) + count
            for part, pairs in CALLS.items():
                for caller, callee in pairs:
                    if function.startswith(callee):
                        parts[part] = parts.get(part, 0) + sum(
                            c for who, c in callers if who.startswith(caller))
            callers = []
    if total is None:
        fail("callgrind_annotate printed no program total")
    return total, parts


def smooth_setting(root, counts):
    """Table V's smooth baseline: its settings (analysis/table5.py) in the calibrated setting."""
    sys.path.insert(0, os.path.join(root, "analysis"))
    import table5  # noqa: E402  (analysis/table5.py: its constants, no run)
    with open(os.path.join(root, "paper_figures", "calibration.json")) as f:
        chosen = json.load(f)["chosen"]
    max_iter = counts.get("smooth_max_iter", table5.SMOOTH_MAX_ITER)
    flags = ["--K", "100", "--restarts", str(counts.get("smooth_restarts", 10)),
             "--fingers", "4", "--mu", "%g" % chosen["mu"],
             "--cone-edges", str(chosen["cone_edges"]),
             "--torque-scale", chosen["torque_scale"], "--gradient", table5.SMOOTH_GRADIENT,
             "--max-iter", str(max_iter), "--tol", repr(float(table5.SMOOTH_TOL))]
    episodes = counts["smooth_episodes"] or table5.SMOOTH_EPISODES
    return chosen, flags, episodes, max_iter


def smooth(r, counts, commands):
    """The smooth baseline's episodes on one thread (their CPU time and Q) and one episode per
    mesh under callgrind."""
    trigrasp, program = r.binary("trigrasp"), r.binary("trigrasp-smooth")
    for tool in ("valgrind", "callgrind_annotate"):
        if shutil.which(tool) is None:
            fail("%s: not found (the smooth baseline's profile needs valgrind)" % tool)
    chosen, flags, n, max_iter = smooth_setting(r.root, counts)
    result = {"episodes": n, "threads": 1, "seed": 1, "setting": chosen, "flags": flags,
              "max_iter": max_iter, "meshes": {}, "commands": {}}
    for mesh in MESHES:
        path = os.path.join(r.root, "datasets", "meshes", mesh + ".off")
        out = os.path.join(r.out, "smooth.jsonl")
        argv = [trigrasp, "smooth", path] + flags + ["--seed", "1", "--episodes", str(n),
                                                     "--threads", "1", "--out", out, "--force"]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        r.run(argv, log_name="smooth.log")
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        records = []
        for line in open(out):
            rec = json.loads(line)
            if "q" not in rec:
                continue
            records.append({"seed": rec["seed"], "q": rec["q"], "seconds": rec["seconds"],
                            "evaluations": rec["evaluations"],
                            "iterations": [x["iterations"] for x in rec["restarts"]],
                            "statuses": [x["status"] for x in rec["restarts"]]})
        os.remove(out)
        # One episode (the first seed) under callgrind, its instructions by function.
        profile = os.path.join(r.out, "callgrind.out")
        r.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + profile, program, path]
              + flags + ["--seed", "1", "--threads", "1"], log_name="callgrind.log")
        annotated = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--tree=caller",
                                    "--threshold=100", profile],
                                   capture_output=True, text=True, check=True).stdout
        os.remove(profile)
        total, parts = callgrind_parts(annotated)
        result["meshes"][mesh] = {"cpu_seconds": cpu, "records": records,
                                  "instructions": total, "parts": parts}
    result["commands"]["episodes"] = r.text(
        [trigrasp, "smooth", "datasets/meshes/MESH.off"] + flags +
        ["--seed", "1", "--episodes", str(n), "--threads", "1"])
    result["commands"]["profile"] = r.text(
        ["valgrind", "--tool=callgrind", program, "datasets/meshes/MESH.off"] + flags +
        ["--seed", "1", "--threads", "1"]) + "; callgrind_annotate --inclusive=yes --tree=caller"
    commands["smooth"] = result["commands"]["episodes"]
    with open(os.path.join(r.out, "smooth.json"), "w") as f:
        json.dump(result, f, indent=1)


STEPS = [q_evaluation, cli_quality, loading, startup, python_quality, episodes, smooth, simulate]


def machine():
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    system = platform.system()
    try:
        with open("/etc/os-release") as f:
            fields = dict(line.rstrip("\n").split("=", 1) for line in f if "=" in line)
        system = fields.get("PRETTY_NAME", system).strip('"')
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "os": system,
            "kernel": platform.system() + " " + platform.release(),
            "arch": platform.machine()}


def build_info(build):
    """The build type, its optimisation flags and the compiler, from BUILD/CMakeCache.txt."""
    cache = {}
    try:
        with open(os.path.join(build, "CMakeCache.txt")) as f:
            for line in f:
                m = re.match(r"([A-Za-z_]+):[A-Z]+=(.*)", line.rstrip("\n"))
                if m:
                    cache[m.group(1)] = m.group(2)
    except OSError:
        return {}
    kind = cache.get("CMAKE_BUILD_TYPE", "")
    info = {"type": kind, "flags": cache.get("CMAKE_CXX_FLAGS_" + kind.upper(), "").strip()}
    compiler = cache.get("CMAKE_CXX_COMPILER")
    if compiler:
        try:
            version = subprocess.run([compiler, "--version"], capture_output=True, text=True,
                                     check=True).stdout.splitlines()[0]
            info["compiler"] = version
        except (OSError, subprocess.CalledProcessError, IndexError):
            pass
    return info


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(HERE)))
    parser.add_argument("--build", help="the build folder (default ROOT/build)")
    parser.add_argument("--quick", action="store_true", help="tiny counts: a smoke run")
    parser.add_argument("--out", help="the folder of the JSON files and, with --quick, the "
                        "report (default build/bench, or build/bench-quick with --quick)")
    parser.add_argument("--only", nargs="+", choices=[s.__name__ for s in STEPS],
                        help="run these steps alone (the report needs all of them)")
    args = parser.parse_args()
    root = os.path.abspath(args.root)
    build = os.path.abspath(args.build or os.path.join(root, "build"))
    out = os.path.abspath(args.out or os.path.join(build, "bench-quick" if args.quick else
                                                   "bench"))
    os.makedirs(out, exist_ok=True)
    counts = QUICK if args.quick else FULL
    r = Runner(root, build, out)
    run_path = os.path.join(out, "run.json")
    run = {"quick": args.quick, "counts": counts, "machine": machine(),
           "build": build_info(build), "commands": {},
           "load_average_start": list(os.getloadavg())}
    if args.only and os.path.exists(run_path):
        with open(run_path) as f:
            kept = json.load(f)
        if kept.get("quick") == args.quick:
            run["commands"] = kept.get("commands", {})
            run["step_seconds"] = kept.get("step_seconds", {})
    run.setdefault("step_seconds", {})
    start = time.perf_counter()
    for step in STEPS:
        if args.only and step.__name__ not in args.only:
            continue
        log("%s ..." % step.__name__)
        t0 = time.perf_counter()
        step(r, counts, run["commands"])
        run["step_seconds"][step.__name__] = time.perf_counter() - t0
        log("%s: %.0f s" % (step.__name__, run["step_seconds"][step.__name__]))
    run["seconds"] = sum(run["step_seconds"].values()) if args.only else (
        time.perf_counter() - start)
    run["load_average_end"] = list(os.getloadavg())
    with open(run_path, "w") as f:
        json.dump(run, f, indent=1)
    doc = (os.path.join(out, "performance.md") if args.quick or args.out else
           os.path.join(root, "docs", "performance.md"))
    try:
        report.write(out, doc, root)
    except report.ReportError as e:
        fail(str(e))
    log("wrote %s (the benchmarks took %.0f s; their JSON is in %s)" % (r.rel(doc),
                                                                        run["seconds"],
                                                                        r.rel(out)))


if __name__ == "__main__":
    main()
