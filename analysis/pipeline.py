"""Shared machinery of the reproduction pipeline (tables II-IV, figures 5-7, scaling, report).

Every pipeline script runs as

    python3 analysis/T.py --root ROOT --trigrasp build/bin/trigrasp [--episodes N] [--threads N]
                          [--quick] [--seed S] [--out-dir DIR] [--results-dir DIR]

and uses the helpers here to (1) run episodes through `trigrasp plan|sample --episodes` and
(2) cache them in RESULTS/<experiment>/<key>.jsonl; it writes its artifacts atomically, and
formats their cells, with the helpers of common.py.

The results cache
-----------------
A key is the SHA-256 (first 16 hex digits) of a JSON object holding every setting that changes
what an episode computes or records: the command (plan | sample), the object, the SHA-256 of the
mesh file and of its patch file, n, K, R, mu, m, metric, evaluator, convergence, torque scale,
pruning, the record flags (--trace, --curve; --curve-steps only when on), the sampler's
evaluation count, the first seed, the
quick flag and the code version; and, only when they leave `trigrasp plan`'s defaults (so that
turning one on leaves the default setting's keys alone), a reading's options (torque origin,
finger order, step scope, restart start), the polish (`--polish`) and its effort (`--polish-effort
thorough`; the default, fast, is not in the key). The episode count is not part of the key: a
file holds every seed ever run for that key, a larger run extends it (the binary resumes, skipping
seeds it already holds), and a reader takes the seeds it asked for. So the calibration's
episodes of the chosen setting are the first of the 100 that Tables II-IV use, and `table3`
after `table2` runs nothing. The Tables II-IV records carry what every reader needs (RECORD:
the best restart's paths and the curve's steps), so that Figs. 5-7 and Tables V-VI read the
same episodes too.
Quick runs (--quick) carry "quick": true in the key and never share files with full runs.

The code version is the SHA-256 of the `trigrasp` binary that produced the episodes. It changes
whenever the planner, the evaluators or the CLI are rebuilt with different code, and never when a
file outside the binary changes (analysis scripts, docs, tests, datasets: the mesh is keyed by its
own hash). It is conservative: a change to another subcommand linked into the same binary (the
smooth or point-cloud baselines) also invalidates the cache; it never serves stale episodes.
Threads are not part of the key: every random choice of an episode comes from its seed, so its
result does not depend on them (docs/design.md, "Determinism"); the per-episode times do,
slightly, through contention, and are reported as measured.

The tables' settings lines (settings_summary) name the setting, not the code version: the .md
files state results, and the version is in each entry's settings file.

Beside each <key>.jsonl a <key>.settings.json records the settings the key hashes.
"""

import argparse
import hashlib
import json
import math
import os
import subprocess
import sys
import time

import common

# The paper does not state mu, m or the torque scaling; used when no calibration exists.
FALLBACK_CALIBRATION = {"mu": 0.5, "cone_edges": 8, "torque_scale": "max_radius"}

# Sec. V: 100 episodes per object, K 100, R 10, 4 fingers.
PAPER_K = 100
PAPER_R = 10
PAPER_FINGERS = 4
QUICK_EPISODES = 3
# `trigrasp plan --polish-effort`'s values, its default first.
POLISH_EFFORTS = ("fast", "thorough")


# ----------------------------------------------------------------------------------------------
# Arguments


def parse_args(description, extra=None, argv=None):
    """The common options of every pipeline script; unknown options are ignored (with a note)."""

    def add_options(parser):
        parser.add_argument("--episodes", type=int, default=None,
                            help="episodes per object (default 100; 3 with --quick)")
        parser.add_argument("--threads", type=int, default=os.cpu_count() or 1,
                            help="episodes run in parallel (default: all cores)")
        parser.add_argument("--quick", action="store_true",
                            help="a few episodes and small grids, cached under separate keys "
                                 "(smoke run)")
        parser.add_argument("--seed", type=int, default=1,
                            help="seed of the first episode (default 1)")
        parser.add_argument("--results-dir", default=None,
                            help="raw episodes (default: ROOT/results)")
        if extra is not None:
            extra(parser)

    def complete(args, unknown):
        if unknown:
            log("ignoring unknown options: %s" % " ".join(unknown))
        if args.episodes is None:
            args.episodes = QUICK_EPISODES if args.quick else 100
        if args.episodes < 1:
            common.fail("--episodes must be at least 1, got %d" % args.episodes)
        if args.threads < 1:
            common.fail("--threads must be at least 1, got %d" % args.threads)
        args.results_dir = os.path.abspath(args.results_dir or os.path.join(args.root, "results"))

    args = common.parse_args(description, add_options, complete, argv)
    os.makedirs(args.results_dir, exist_ok=True)
    return args


def log(message):
    print("[pipeline] %s" % message, file=sys.stderr, flush=True)


def run_target(target, body, description=None, extra=None):
    """Parses the common options, runs body(args) and records its time in RESULTS/timings.json.

    A PipelineError becomes one line on stderr, `trigrasp: error: TARGET: what`, and exit code 2.
    """
    try:
        args = parse_args(description or "trigrasp pipeline target %s" % target, extra)
        start, cpu_start = time.time(), cpu_seconds()
        body(args)
    except common.PipelineError as error:
        print("trigrasp: error: %s: %s" % (target, error), file=sys.stderr)
        sys.exit(2)
    elapsed, cpu = time.time() - start, cpu_seconds() - cpu_start
    record_timing(args, target, elapsed, cpu)
    log("%s done in %.1f s, %.1f CPU s (%d episodes computed, %d from the cache)"
        % (target, elapsed, cpu, RunStats.computed, RunStats.cached))


def cpu_seconds():
    """User + system CPU seconds of this process and of the commands it has waited for."""
    import resource
    return sum(u.ru_utime + u.ru_stime for u in (resource.getrusage(resource.RUSAGE_SELF),
                                                 resource.getrusage(resource.RUSAGE_CHILDREN)))


# ----------------------------------------------------------------------------------------------
# Hashes


def sha256_file(path, _cache={}):
    stat = os.stat(path)
    memo = (os.path.abspath(path), stat.st_size, stat.st_mtime_ns)
    if memo not in _cache:
        digest = hashlib.sha256()
        with open(path, "rb") as handle:
            for block in iter(lambda: handle.read(1 << 20), b""):
                digest.update(block)
        _cache[memo] = digest.hexdigest()
    return _cache[memo]


# ----------------------------------------------------------------------------------------------
# Meshes, calibration


def mesh_path(args, name):
    path = common.mesh_file(args.root, name)
    if not os.path.isfile(path):
        common.fail("mesh %s not found (run ./reproduce info to generate the datasets)" % path)
    return path


def patch_path(mesh):
    path = os.path.splitext(mesh)[0] + ".patches.json"
    return path if os.path.isfile(path) else None


def load_patches(mesh):
    """(face_patch list, labels list) of the mesh's patch file, or (None, None).

    A patch's label is its "kind" (plane, cylinder, sphere, ...) when the file gives one, with its
    "name" after a colon: "plane:top", "cylinder:stick"."""
    path = patch_path(mesh)
    if path is None:
        return None, None
    data = common.read_json(path)
    names = []
    for index, patch in enumerate(data.get("patches", [])):
        if isinstance(patch, dict):
            name = str(patch.get("name", index))
            names.append("%s:%s" % (patch["kind"], name) if "kind" in patch else name)
        else:
            names.append(str(patch))
    return data.get("face_patch"), names


def trigrasp_version(args, _cache={}):
    if not os.path.isfile(args.trigrasp):
        common.fail("%s not found: build first (./reproduce build)" % args.trigrasp)
    if args.trigrasp not in _cache:
        _cache[args.trigrasp] = sha256_file(args.trigrasp)[:16]
    return _cache[args.trigrasp]


def calibration_paths(args):
    name = "calibration.quick.json" if args.quick else "calibration.json"
    return os.path.join(args.results_dir, name), os.path.join(args.out_dir, "calibration.json")


def calibration(args):
    """The setting the calibration chose: results/, then the committed copy, then the fallback."""
    results_copy, out_copy = calibration_paths(args)
    candidates = [results_copy]
    if args.quick:
        candidates.append(os.path.join(args.results_dir, "calibration.json"))
    candidates += [out_copy, os.path.join(args.root, "paper_figures", "calibration.json")]
    for path in candidates:
        data = common.read_json(path)
        if data and data.get("quick") and not args.quick:
            continue  # a smoke run's choice never steers a full run
        if data and "chosen" in data:
            chosen = dict(data["chosen"])
            chosen["source"] = os.path.relpath(path, args.root) if path.startswith(args.root) else path
            return chosen
    chosen = dict(FALLBACK_CALIBRATION)
    chosen["source"] = "fallback (no calibration run)"
    return chosen


def calibrated(args):
    """mu, cone_edges and torque_scale of calibration(args), as keyword arguments of
    planner_settings and sampler_settings."""
    chosen = calibration(args)
    return {key: chosen[key] for key in ("mu", "cone_edges", "torque_scale")}


# ----------------------------------------------------------------------------------------------
# Episodes


def mesh_settings(args, mesh):
    """The mesh's part of a cache key: its path under ROOT, its hash and its patch file's."""
    patches = patch_path(mesh)
    return {"mesh": os.path.relpath(mesh, args.root), "mesh_sha256": sha256_file(mesh),
            "patches_sha256": sha256_file(patches) if patches else None}


def planner_settings(args, obj, mu, cone_edges, torque_scale, K=PAPER_K, restarts=PAPER_R,
                     fingers=PAPER_FINGERS, metric="l1", evaluator="fast", convergence="rounds",
                     prune=True, trace=False, curve=False, mesh=None, reading=None, polish=False,
                     polish_effort=POLISH_EFFORTS[0], curve_steps=False):
    """reading: further `trigrasp plan` options of a reading of the paper (READING_OPTIONS),
    e.g. {"torque_origin": "mesh-origin", "finger_order": "4,1,2,3"}; part of the key only when
    given, so the keys of the default setting stay what they were. polish: `--polish`, with
    polish_effort "fast" (its default) or "thorough" (`--polish-effort thorough`); the effort is
    part of the key only when it is not the default. curve_steps: `--curve-steps` (the curve as
    its steps, curve_of reads it), part of the key only when on."""
    mesh = mesh or mesh_path(args, obj)
    settings = {
        "command": "plan", "object": obj, **mesh_settings(args, mesh),
        "fingers": fingers, "K": K, "restarts": restarts, "mu": mu, "cone_edges": cone_edges,
        "metric": metric, "evaluator": evaluator, "convergence": convergence,
        "torque_scale": torque_scale, "prune": prune, "trace": trace, "curve": curve,
        "first_seed": args.seed, "quick": bool(args.quick), "code": trigrasp_version(args),
    }
    if reading:
        unknown = set(reading) - set(READING_OPTIONS)
        if unknown:
            common.fail("unknown reading options %s" % ", ".join(sorted(unknown)))
        settings["reading"] = dict(reading)
    if polish_effort not in POLISH_EFFORTS:
        common.fail("polish effort %r: expected one of %s" % (polish_effort,
                                                           ", ".join(POLISH_EFFORTS)))
    if polish_effort != POLISH_EFFORTS[0] and not polish:
        common.fail("polish effort %s without the polish" % polish_effort)
    if curve_steps:  # part of the key only when on
        settings["curve_steps"] = True
    if polish:  # part of the key only when on
        settings["polish"] = True
        if polish_effort != POLISH_EFFORTS[0]:
            settings["polish_effort"] = polish_effort
    return settings


def sampler_settings(args, obj, mu, cone_edges, torque_scale, evaluations, fingers=PAPER_FINGERS,
                     metric="l1", evaluator="fast", prune=True, mesh=None, reading=None):
    """reading: as planner_settings'; the sampler takes only its torque origin."""
    mesh = mesh or mesh_path(args, obj)
    settings = {
        "command": "sample", "object": obj, **mesh_settings(args, mesh),
        "fingers": fingers, "evaluations": evaluations, "mu": mu, "cone_edges": cone_edges,
        "metric": metric, "evaluator": evaluator, "torque_scale": torque_scale, "prune": prune,
        "curve_steps": True, "first_seed": args.seed, "quick": bool(args.quick),
        "code": trigrasp_version(args),
    }
    origin = (reading or {}).get("torque_origin")
    if origin:
        settings["reading"] = {"torque_origin": origin}
    return settings


# The options of the paper's readings that the default setting leaves at trigrasp's defaults:
# settings key -> `trigrasp plan` option. Their defaults: com, random, restart, fresh.
READING_OPTIONS = {"torque_origin": "--torque-origin", "finger_order": "--finger-order",
                   "step_scope": "--step-scope", "restart_start": "--restart-start"}


def reading_flags(settings):
    """The `trigrasp plan` options of settings["reading"] (none for the default setting)."""
    flags = []
    for key, value in sorted(settings.get("reading", {}).items()):
        flags += [READING_OPTIONS[key], str(value)]
    return flags


def settings_key(settings):
    blob = json.dumps(settings, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def grasp_flags(settings):
    """The grasp and evaluator flags that `trigrasp plan`, `sample` and `smooth` share."""
    return ["--fingers", str(settings["fingers"]), "--mu", repr(float(settings["mu"])),
            "--cone-edges", str(settings["cone_edges"]), "--metric", settings["metric"],
            "--evaluator", settings["evaluator"], "--torque-scale", str(settings["torque_scale"])]


def command_line(args, settings, episodes, out):
    """The trigrasp command that runs `episodes` episodes of `settings` into `out`."""
    mesh = os.path.join(args.root, settings["mesh"])
    cmd = [args.trigrasp, settings["command"], mesh]
    if settings["command"] == "sample":
        cmd += ["--evaluations", str(settings["evaluations"])]
    else:
        cmd += ["--K", str(settings["K"]), "--restarts", str(settings["restarts"]),
                "--convergence", settings["convergence"]]
        if settings["trace"]:
            cmd.append("--trace")
    if settings.get("curve"):
        cmd.append("--curve")
    if settings.get("curve_steps"):
        cmd.append("--curve-steps")
    cmd += reading_flags(settings)
    if settings.get("polish"):
        cmd.append("--polish")
        if settings.get("polish_effort", POLISH_EFFORTS[0]) != POLISH_EFFORTS[0]:
            cmd += ["--polish-effort", settings["polish_effort"]]
    cmd += grasp_flags(settings)
    cmd += ["--seed", str(settings["first_seed"]), "--threads", str(args.threads),
            "--episodes", str(episodes), "--out", out]
    if not settings["prune"]:
        cmd.append("--no-prune")
    return cmd


def read_records(path):
    """Records of a JSON Lines file keyed by seed; a torn last line is ignored."""
    records = {}
    if not os.path.isfile(path):
        return records
    with open(path) as handle:
        for line in handle:
            line = line.strip()
            if not line:
                continue
            try:
                record = json.loads(line)
            except ValueError:
                continue
            if "seed" in record:
                records[int(record["seed"])] = record
    return records



def record_lines(path):
    """The lines of a JSON Lines file of records keyed by seed, as written (a torn line is
    ignored)."""
    lines = {}
    if not os.path.isfile(path):
        return lines
    with open(path) as handle:
        for line in handle:
            try:
                record = json.loads(line)
            except ValueError:
                continue
            if isinstance(record, dict) and "seed" in record:
                lines[int(record["seed"])] = (line.rstrip("\n") + "\n", "error" in record)
    return lines


def piece_paths(path):
    """prefetch()'s piece files of the results file path (<stem>.part<first seed>.jsonl)."""
    folder, name = os.path.split(path)
    prefix = name[:-len(".jsonl")] + ".part"
    if not os.path.isdir(folder):
        return []
    return sorted(os.path.join(folder, f) for f in os.listdir(folder)
                  if f.startswith(prefix) and f.endswith(".jsonl"))


def merge_pieces(path):
    """Moves the episodes of path's piece files into path, in seed order, and removes the pieces.
    Each line is kept as the command wrote it, so the file is the one a single run writes. A
    piece's episode replaces a failed one (a record with "error"), never a finished one."""
    pieces = piece_paths(path)
    if not pieces:
        return
    lines = record_lines(path)
    for piece in pieces:
        for seed, (line, failed) in record_lines(piece).items():
            if seed not in lines or (lines[seed][1] and not failed):
                lines[seed] = (line, failed)
    temporary = path + ".merging"
    with open(temporary, "w") as handle:
        handle.writelines(lines[seed][0] for seed in sorted(lines))
    os.replace(temporary, path)
    for piece in pieces:
        os.remove(piece)


def pieces_of(missing, threads):
    """The missing seeds as (first seed, count) pieces: each contiguous run cut into pieces of
    decreasing size (a share 1 / (threads + 1) of what is left each time, down to one episode),
    so that run largest first the last pieces to finish are single episodes."""
    runs = []
    for seed in sorted(missing):
        if runs and runs[-1][0] + runs[-1][1] == seed:
            runs[-1][1] += 1
        else:
            runs.append([seed, 1])
    out = []
    for first, count in runs:
        while count > 0:
            size = -(-count // (threads + 1))
            out.append((first, size))
            first += size
            count -= size
    return out


class RunStats:
    """How many episodes each target computed and how many it took from the cache."""
    computed = 0
    cached = 0


def episodes(args, experiment, settings, count, label=None, command=None, stem=None):
    """The records of seeds first_seed .. first_seed + count - 1, running only the missing ones.

    They live in RESULTS/<experiment>/<stem>.jsonl, stem "<object>-<settings key>" by default;
    `command(args, settings, count, path)` gives the command line that appends the missing ones
    (a `trigrasp plan` or `sample` run by default; the commands resume from what the file holds).
    """
    key = settings_key(settings)
    folder = os.path.join(args.results_dir, experiment)
    os.makedirs(folder, exist_ok=True)
    stem = stem or "%s-%s" % (settings["object"], key)
    path = os.path.join(folder, stem + ".jsonl")
    settings_path = os.path.join(folder, stem + ".settings.json")
    if not os.path.isfile(settings_path):
        common.write_json(settings_path, settings)
    merge_pieces(path)  # an interrupted prefetch() keeps its finished episodes
    first = int(settings["first_seed"])
    wanted = list(range(first, first + count))
    records = read_records(path)
    missing = [s for s in wanted if s not in records or "error" in records[s]]
    label = label or "%s %s" % (experiment, settings["object"])
    if missing:
        log("%s: %d of %d episodes cached, running %d (%s)"
            % (label, count - len(missing), count, len(missing), os.path.relpath(path, args.root)))
        cmd = (command or command_line)(args, settings, count, path)
        start = time.time()
        result = subprocess.run(cmd, stdout=subprocess.DEVNULL)
        records = read_records(path)
        errors = [records[s]["error"] for s in wanted if s in records and "error" in records[s]]
        still = [s for s in wanted if s not in records]
        PREFETCHED.pop(path, None)
        if result.returncode != 0 or errors or still:
            detail = errors[0] if errors else "exit code %d" % result.returncode
            common.fail("%s failed (%s); command: %s" % (label, detail, " ".join(cmd)))
        RunStats.computed += len(missing)
        log("%s: %d episodes in %.1f s" % (label, len(missing), time.time() - start))
    else:
        computed = PREFETCHED.pop(path, 0)  # run by prefetch() in this target
        RunStats.computed += computed
        RunStats.cached += count - computed
    return [records[s] for s in wanted]


# What a record of the Tables II-IV experiment carries beyond Q, so that one episode per
# (object, setting, seed) serves every target: the paths of its best restart (Fig. 6) and its
# best-so-far curve as steps (Fig. 7). The curve makes the walker evaluate each batch of
# candidates in the paper's order rather than by their bounds: the same results and evaluation
# counts, a few per cent more full evaluations.
RECORD = {"trace": True, "curve_steps": True}


PREFETCHED = {}  # path -> episodes prefetch() ran into it


def prefetch(args, jobs):
    """Runs the missing episodes of several settings at once, up to --threads commands at a time
    with one thread each. Each setting's missing seeds are cut into pieces (pieces_of), run
    largest first, each into its own piece file, and merged into the setting's file when all are
    done: the cores stay busy to the end, although episodes are heavy-tailed, and an episode's
    time is measured with a core to itself. The results do not depend on it (every episode's
    result comes from its seed); the targets then read the episodes with episodes(), which
    checks them and reruns nothing. jobs: dicts of episodes()'s arguments, {"experiment",
    "settings", "count"} and optionally "command" and "stem"."""
    if args.threads < 2:
        return  # episodes() runs them
    one = argparse.Namespace(**dict(vars(args), threads=1))
    pending = []  # (episodes, command)
    paths = []
    for job in jobs:
        settings, count = job["settings"], job["count"]
        folder = os.path.join(args.results_dir, job["experiment"])
        stem = job.get("stem") or "%s-%s" % (settings["object"], settings_key(settings))
        path = os.path.join(folder, stem + ".jsonl")
        merge_pieces(path)
        first = int(settings["first_seed"])
        records = read_records(path)
        missing = [s for s in range(first, first + count)
                   if s not in records or "error" in records[s]]
        if not missing:
            continue
        PREFETCHED[path] = PREFETCHED.get(path, 0) + len(missing)
        paths.append(path)
        os.makedirs(folder, exist_ok=True)
        settings_path = os.path.join(folder, stem + ".settings.json")
        if not os.path.isfile(settings_path):
            common.write_json(settings_path, settings)
        for seed, size in pieces_of(missing, args.threads):
            piece = dict(settings, first_seed=seed)
            piece_path = os.path.join(folder, "%s.part%d.jsonl" % (stem, seed))
            pending.append((size, (job.get("command") or command_line)(one, piece, size,
                                                                       piece_path)))
    if not pending:
        return
    # Largest first (a stable sort: among equals, in the jobs' order).
    pending = [cmd for _, cmd in sorted(pending, key=lambda p: -p[0])]
    log("running %d commands, %d at a time" % (len(pending), args.threads))
    running = []
    while pending or running:
        while pending and len(running) < args.threads:
            running.append(subprocess.Popen(pending.pop(0), stdout=subprocess.DEVNULL,
                                            stderr=subprocess.DEVNULL))
        time.sleep(0.05)
        # A failure is left to episodes(), which reruns the command and reports it.
        running = [p for p in running if p.poll() is None]
    for path in paths:
        merge_pieces(path)


def main_settings(args, obj, **overrides):
    """The Tables II-IV experiment: the calibrated setting, K 100, R 10, 4 fingers, RECORD."""
    params = dict(calibrated(args), **RECORD)
    params.update(overrides)
    return planner_settings(args, obj, **params)


def main_jobs(args, **overrides):
    """prefetch() jobs of the Tables II-IV experiment on every object, and of the best reading
    when fidelity.json names one."""
    jobs = [{"experiment": "plan", "settings": main_settings(args, obj, **overrides),
             "count": args.episodes} for obj in common.OBJECTS]
    if best_reading(args):
        jobs += [{"experiment": "plan", "settings": best_settings(args, obj, **overrides),
                  "count": args.episodes} for obj in common.OBJECTS]
    return jobs


def main_episodes(args, obj, **overrides):
    """Episodes of the shared Tables II-IV experiment (results/plan/), cached."""
    return episodes(args, "plan", main_settings(args, obj, **overrides), args.episodes)


# ----------------------------------------------------------------------------------------------
# The best-supported reading of the paper (analysis/fidelity.py, paper_figures/fidelity.json)

# `trigrasp plan` options of a reading -> planner_settings keyword (and how to read the value).
PLAN_OPTIONS = {"--mu": ("mu", float), "--cone-edges": ("cone_edges", int),
                "--metric": ("metric", str), "--torque-scale": ("torque_scale", str)}
PLAN_OPTIONS.update({flag: (key, str) for key, flag in READING_OPTIONS.items()})
# trigrasp plan's own defaults of those options (an option equal to its default is left out).
PLAN_DEFAULTS = {"mu": 0.5, "cone_edges": 8, "metric": "l1", "torque_scale": "max_radius",
                 "torque_origin": "com", "finger_order": "random", "step_scope": "restart",
                 "restart_start": "fresh"}


def plan_options(params):
    """The `trigrasp plan` options of planner_settings keywords: every one that differs from
    trigrasp plan's defaults (fidelity.json's cli_options)."""
    flags = []
    for flag, (key, kind) in PLAN_OPTIONS.items():
        value = params.get("reading", {}).get(key, params.get(key))
        if value is not None and kind(value) != kind(PLAN_DEFAULTS[key]):
            flags += [flag, "%r" % value if kind is float else str(value)]
    return flags


def plan_params(cli_options):
    """planner_settings keywords of a reading's `trigrasp plan` options (the inverse)."""
    params = {k: PLAN_DEFAULTS[k] for k in ("mu", "cone_edges", "metric", "torque_scale")}
    reading = {}
    if len(cli_options) % 2:
        common.fail("cli_options %s are not option-value pairs" % cli_options)
    for flag, value in zip(cli_options[::2], cli_options[1::2]):
        if flag not in PLAN_OPTIONS:
            common.fail("cli_options: %s is not a reading option" % flag)
        key, kind = PLAN_OPTIONS[flag]
        (reading if key in READING_OPTIONS else params)[key] = kind(value)
    params["reading"] = reading
    return params


def best_reading(args):
    """fidelity.json's best reading, {"cli_options", "meshes", "source"}: OUT's copy, then the
    committed one; None when the fidelity study has not been run. A --quick study's choice
    never steers a full run."""
    for path in (os.path.join(args.out_dir, "fidelity.json"),
                 os.path.join(args.root, "paper_figures", "fidelity.json")):
        data = common.read_json(path)
        if data and data.get("quick") and not args.quick:
            continue
        if data and "best_reading" in data:
            best = dict(data["best_reading"])
            best["source"] = os.path.relpath(path, args.root) if path.startswith(args.root) else path
            return best
    return None


def best_settings(args, obj, **overrides):
    """The Tables II-IV experiment under the best reading: its options and its mesh of obj."""
    best = best_reading(args)
    if best is None:
        common.fail("no fidelity.json: run ./reproduce fidelity first")
    params = dict(plan_params(best["cli_options"]), **RECORD)
    params.update(overrides)
    return planner_settings(args, obj, mesh=os.path.join(args.root, best["meshes"][obj]), **params)


def best_sampler_settings(args, obj, evaluations):
    """The random sampler under the best reading's Q convention (its mesh, metric, torques)."""
    params = plan_params(best_reading(args)["cli_options"])
    return sampler_settings(args, obj, evaluations=evaluations,
                            mesh=os.path.join(args.root, best_reading(args)["meshes"][obj]),
                            **params)


def best_episodes(args, obj, **overrides):
    """Episodes of the Tables II-IV experiment under the best reading (results/plan/), cached."""
    return episodes(args, "plan", best_settings(args, obj, **overrides), args.episodes,
                    label="best reading %s" % obj)


def settings_summary(args, settings):
    reading = "".join(", %s %s" % (key.replace("_", " "), value)
                      for key, value in sorted(settings.get("reading", {}).items()))
    polish = (", polish %s" % settings.get("polish_effort", POLISH_EFFORTS[0])
              if settings.get("polish") else "")
    return ("n %d, K %d, R %d, mu %g, m %d, torque scale %s, metric %s, evaluator %s, "
            "convergence %s%s%s, seeds %d..%d"
            % (settings["fingers"], settings["K"], settings["restarts"], settings["mu"],
               settings["cone_edges"], settings["torque_scale"], settings["metric"],
               settings["evaluator"], settings["convergence"], reading, polish,
               settings["first_seed"], settings["first_seed"] + args.episodes - 1))


# ----------------------------------------------------------------------------------------------
# Curves


def curve_length(record):
    """The number of values of a record's best-so-far curve ("curve_steps" or "curve")."""
    if "curve_steps" in record:
        return int(record["curve_steps"]["length"])
    if "curve" in record:
        return len(record["curve"])
    common.fail("seed %s has no curve (--curve-steps)" % record.get("seed"))


def curve_at(record, indices):
    """The record's best-so-far curve at the 0-based evaluation indices (a sorted numpy int
    array), holding its last value past its end: a float array, NaN where the record has null."""
    import numpy as np
    if "curve_steps" in record:
        steps = record["curve_steps"]["steps"]
        if not steps:
            common.fail("seed %s has an empty curve" % record.get("seed"))
        at = np.array([s[0] for s in steps], dtype=np.int64)
        q = np.array([np.nan if s[1] is None else s[1] for s in steps], dtype=float)
        return q[np.searchsorted(at, np.asarray(indices) + 1, side="right") - 1]
    curve = np.array([np.nan if v is None else v for v in record.get("curve", [])], dtype=float)
    if curve.size == 0:
        common.fail("seed %s has an empty curve" % record.get("seed"))
    return curve[np.minimum(np.asarray(indices), curve.size - 1)]


# ----------------------------------------------------------------------------------------------
# Statistics


def mean(values):
    values = [float(v) for v in values]
    return sum(values) / len(values) if values else float("nan")


def median(values):
    v = sorted(values)
    if not v:
        return float("nan")
    h = len(v) // 2
    return v[h] if len(v) % 2 else 0.5 * (v[h - 1] + v[h])


def std(values):
    """Sample standard deviation (n - 1), as a table over 100 episodes would report."""
    values = [float(v) for v in values]
    if len(values) < 2:
        return float("nan")
    m = mean(values)
    return math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))


# ----------------------------------------------------------------------------------------------
# Timings


def timings_path(args):
    return os.path.join(args.results_dir, "timings.quick.json" if args.quick else "timings.json")


def record_timing(args, target, elapsed, cpu):
    path = timings_path(args)
    data = common.read_json(path, {}) or {}
    data[target] = {"seconds": round(elapsed, 3), "cpu_seconds": round(cpu, 3),
                    "episodes_computed": RunStats.computed,
                    "episodes_cached": RunStats.cached, "episodes_per_object": args.episodes,
                    "threads": args.threads, "finished": time.strftime("%Y-%m-%d %H:%M:%S")}
    common.write_json(path, data)
