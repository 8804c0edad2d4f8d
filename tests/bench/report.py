#!/usr/bin/env python3
"""Writes docs/performance.md from the JSON files of a bench run (tests/bench/bench.py).

    python3 tests/bench/report.py JSON_DIR [--out FILE] [--root ROOT]

JSON_DIR holds Google Benchmark's output (q_evaluation.json, loading.json), bench.py's own
files (cli_quality.json, startup.json, python_quality.json, episodes.json, smooth.json) and
run.json (the machine, the counts, the commands). Every figure in the page is computed here from
those files.

The page is a short introduction and one table per topic, each row
    measurement | trigrasp | reference | ratio | command
where the ratio is always the reference's value over trigrasp's, computed from the two values
the cells show first (a row without a reference has none). To add a topic: a step in bench.py
that writes its JSON file into JSON_DIR, and here a function `def section_NAME(data)` that
returns a Section (data.load("NAME.json") reads the file; Figure and Row build the cells),
listed in SECTIONS in the order of the page.
"""
import argparse
import json
import os
import re
import statistics
import sys

PAPER_MESHES = ["joystick", "c_shape", "teapot", "cube", "sphere"]
MESH_NAMES = {"joystick": "joystick", "c_shape": "C shape", "teapot": "teapot", "cube": "cube",
              "sphere": "sphere"}
# bench_load's encodings, by its `encoding` argument.
ENCODINGS = ["OFF", "OBJ", "ASCII PLY", "binary PLY", "ASCII STL", "binary STL"]

DASH = "—"


class ReportError(Exception):
    pass


def format_number(x):
    """3 significant digits; from 1000 up, the whole number with thousands separators."""
    text = "%.3g" % x
    if "e" in text and abs(x) >= 1:
        return "{:,}".format(int(round(x)))
    return text


def format_seconds(seconds):
    """A time in the unit that puts it below 1000: ns, µs, ms or s; 3 significant digits."""
    for unit, scale in (("ns", 1e-9), ("µs", 1e-6), ("ms", 1e-3), ("s", 1.0)):
        value = seconds / scale
        if abs(float("%.3g" % value)) < 1000 or unit == "s":
            return "%s %s" % (format_number(value), unit)


def format_ratio(x):
    return format_number(x) + "x"


class Figure:
    """A cell: a time in seconds (shown in its unit) or another number (shown as `text`), with
    words after it."""

    def __init__(self, seconds=None, text=None, note=""):
        if (seconds is None) == (text is None):
            raise ValueError("a Figure is a time or a text")
        self.seconds, self.text, self.note = seconds, text, note

    def cell(self):
        head = format_seconds(self.seconds) if self.seconds is not None else self.text
        if not self.note:
            return head
        return head + ("" if self.note[0] in ";," else " ") + self.note


class Row:
    def __init__(self, measurement, trigrasp, reference=None, command="the same run"):
        self.measurement, self.trigrasp, self.reference = measurement, trigrasp, reference
        self.command = command

    def ratio(self):
        """The reference's time over trigrasp's, when both are times."""
        if self.reference is None or self.reference.seconds is None or \
                self.trigrasp.seconds is None:
            return None
        return self.reference.seconds / self.trigrasp.seconds


class Section:
    def __init__(self, title, text, rows):
        self.title, self.text, self.rows = title, text, rows


def code(text):
    return "`%s`" % text.replace("|", "\\|")


def table(rows):
    lines = ["| measurement | trigrasp | reference | ratio | command |",
             "| :--- | ---: | ---: | ---: | :--- |"]
    for row in rows:
        ratio = row.ratio()
        lines.append("| %s | %s | %s | %s | %s |" % (
            row.measurement, row.trigrasp.cell(),
            row.reference.cell() if row.reference else DASH,
            format_ratio(ratio) if ratio is not None else DASH,
            row.command))
    return "\n".join(lines)


class Data:
    """The JSON files of one bench run, and the repository (for the paper's values)."""

    def __init__(self, json_dir, root):
        self.json_dir, self.root = json_dir, root
        self.run = self.load("run.json")

    def load(self, name):
        path = os.path.join(self.json_dir, name)
        try:
            with open(path) as f:
                return json.load(f)
        except (OSError, ValueError) as e:
            raise ReportError("%s: %s (run tests/bench/bench.py)" % (path, e))

    def command(self, name):
        return code(self.run["commands"][name])


def benchmark_rows(gbench):
    """Google Benchmark's rows by run name: the median aggregate when there are repetitions,
    otherwise the one run."""
    rows = {}
    for b in gbench["benchmarks"]:
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                rows[name] = b
        else:
            rows.setdefault(name, b)  # replaced by the median when one follows
    return rows


TIME_UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def median(values):
    return statistics.median(values)


# ----------------------------------------------------------------------------------------------
# The sections, in the order of the page.


def section_q_evaluation(data):
    gbench = data.load("q_evaluation.json")
    rows_by_name = benchmark_rows(gbench)
    rows, grasps, fast_grasps = [], None, None
    worst, mismatch, fallbacks, restarts, total = 0.0, 0, 0, 0, 0
    for mesh in PAPER_MESHES:
        b = rows_by_name.get("BM_AgreementPaperMesh/%s/iterations:1" % mesh)
        if b is None:
            raise ReportError("q_evaluation.json: no BM_AgreementPaperMesh/%s" % mesh)
        grasps, fast_grasps = int(b["grasps"]), int(b.get("fast_grasps", b["grasps"]))
        worst = max(worst, b["max_abs_diff"])
        mismatch += int(b["fc_mismatch"])
        fallbacks += int(b["fallbacks"])
        restarts += int(b["restarts"])
        total += grasps
        rows.append(Row("%s: median per grasp" % MESH_NAMES[mesh],
                        Figure(b["median_us_fast"] * 1e-6),
                        Figure(b["median_us_qhull"] * 1e-6),
                        data.command("q_evaluation") if not rows else "the same run"))
    rows.append(Row(
        "agreement on the %s grasps timed with both: max \\|Q_fast − Q_qhull\\|" %
        "{:,}".format(total),
        Figure(text="%.2g" % worst, note="(force closure judged differently: %d; fast "
               "evaluations answered by qhull: %d, after a restart: %d)" %
               (mismatch, fallbacks, restarts))))
    text = (
        "`EvaluateQuality` with the fast exact evaluator (`Evaluator::kFast`) and with the "
        "reference (`Evaluator::kQhull`: qhull's full 6-D hull of the 32 wrenches, then its "
        "nearest facet), on seeded random 4-finger grasps of each paper mesh: contacts uniform "
        "on the surface, mu uniform in [0.2, 1], 8 cone edges, torques about the centre of mass "
        "over the largest radius (`bench_fast_quality`, `BM_AgreementPaperMesh`). Per mesh, "
        "{n:,} grasps are evaluated by both (qhull's median and the agreement), then the fast "
        "evaluator alone runs one evaluation after another, as the planner calls it, on the "
        "first {m:,} grasps of the same sequence (its median). Times are the benchmark "
        "thread's CPU time per evaluation, so other processes on the machine do not count."
    ).format(n=grasps, m=fast_grasps)
    return Section("Q evaluation: the fast evaluator and a full qhull hull", text, rows)


def section_cli_quality(data):
    cli = data.load("cli_quality.json")
    s, n = cli["seconds"], cli["grasps"]
    start = median(s["empty"])
    fast_per = (median(s["fast"]) - start) / n["fast"]
    qhull_per = (median(s["qhull"]) - start) / n["qhull"]
    c = cli["commands"]
    rows = [
        Row("per grasp, start-up excluded: (wall time − the empty file's) / grasps, %s "
            "grasps fast, %s with qhull; start-up and loading the mesh (the command on an "
            "empty file, median of %d) %s" % (
                "{:,}".format(n["fast"]), "{:,}".format(n["qhull"]), len(s["empty"]),
                format_seconds(start)),
            Figure(fast_per), Figure(qhull_per),
            "%s; %s; %s; %s" % (code(c["grasps"]), code(c["fast"]), code(c["qhull"]),
                                code(c["empty"]))),
        Row("the whole command on the same %s grasps, start-up included (wall time)" %
            "{:,}".format(n["qhull"]),
            Figure(median(s["fast_small"])), Figure(median(s["qhull"]))),
        Row("agreement on those %s grasps: max \\|Q_fast − Q_qhull\\|" %
            "{:,}".format(n["qhull"]),
            Figure(text="%.2g" % cli["max_abs_diff"],
                   note="(force closure judged differently: %d)" % cli["fc_mismatch"])),
    ]
    text = (
        "`trigrasp quality` on random grasps of the joystick, one JSON line each "
        "(`tests/bench/random_grasps.py`: 4 contacts, faces uniform, points uniform in them), "
        "with the fast evaluator (the default) and with `--evaluator qhull`; each a whole process "
        "(reading the lines, writing one line per grasp), wall time, median of %d runs, the "
        "commands alternating." % len(s["qhull"]))
    return Section("Through the command line: `trigrasp quality`", text, rows)


def section_loading(data):
    gbench = data.load("loading.json")
    by_name = benchmark_rows(gbench)
    found = {}
    for name, b in by_name.items():
        m = re.match(r"(BM_Load|BM_LoadReference)/size:(\d+)/encoding:(\d+)", name)
        if m:
            found[(m.group(1), int(m.group(3)))] = b
    rows, triangles, repetitions = [], None, 1
    for e, encoding in enumerate(ENCODINGS):
        ours, ref = found.get(("BM_Load", e)), found.get(("BM_LoadReference", e))
        if ours is None or ref is None:
            raise ReportError("loading.json: no BM_Load and BM_LoadReference of %s" % encoding)
        triangles = int(ours["triangles"])
        repetitions = int(ours.get("repetitions", 1))

        def cell(b):
            seconds = b["cpu_time"] * TIME_UNIT[b["time_unit"]]
            return Figure(seconds, note="(%s per triangle)" %
                          format_seconds(seconds / b["triangles"]))

        rows.append(Row("%s (%s MB): one load" % (encoding, format_number(ours["MB"])),
                        cell(ours), cell(ref),
                        data.command("loading") if not rows else "the same run"))
    text = (
        "`LoadMesh` (trigrasp's one-pass readers of the mapped file, the repair, the mesh) "
        "beside the reference path on the same file (`BM_LoadReference`: the line check and "
        "CGAL's readers, then the same repair and mesh), on a UV sphere of {t:,} triangles "
        "written in each encoding (`bench_load`). Process CPU time of one load, median of {r} "
        "repetitions in random order (`--benchmark_enable_random_interleaving`); the files are "
        "in the page cache."
    ).format(t=triangles, r=repetitions)
    return Section("Loading a mesh: trigrasp's readers and CGAL's", text, rows)


def section_startup(data):
    st = data.load("startup.json")
    s, c = st["seconds"], st["commands"]
    true = median(s["true"])
    rows = []
    for label, what in (("help", "`trigrasp --help`"), ("info", "`trigrasp info cube.off`")):
        t = median(s[label])
        rows.append(Row("%s: a whole process, median of %d" % (what, len(s[label])),
                        Figure(t, note="(%s above `/bin/true`)" % format_seconds(t - true)),
                        Figure(true, note="(`/bin/true`)"),
                        "%s beside %s" % (code(c[label]), code(c["true"]))))
    text = (
        "Wall time of a process from `subprocess.run` to its exit, the three commands "
        "alternating, %d runs each after one run each to fill the page cache. `/bin/true` is "
        "the cost of starting any process here; the ratio is its time over the command's." %
        st["runs"])
    return Section("Start-up", text, rows)


def section_python_quality(data):
    py = data.load("python_quality.json")
    by_mesh = {m["mesh"]: m for m in py["meshes"]}
    rows = []
    for mesh in PAPER_MESHES:
        m = by_mesh.get(mesh)
        if m is None:
            raise ReportError("python_quality.json: no %s" % mesh)
        rows.append(Row(
            "%s: per grasp" % MESH_NAMES[mesh],
            Figure(median(m["python_seconds_per_grasp"]),
                   note="(%s)" % ("the same Q bit for bit" if m["same_q"] else "Q DIFFERS")),
            Figure(median(m["cpp_seconds_per_grasp"])),
            data.command("python_quality") if not rows else "the same run"))
    text = (
        "`trigrasp.quality(mesh, faces, bary, threads=1)` on {g:,} random {n}-contact grasps per "
        "mesh (faces uniform, points uniform in them, numpy seed 1; mu 0.5, 8 cone edges) beside "
        "the C++ loop of the library's public calls on the same grasps (`bench_batch_quality`: "
        "`ContactAt`, `ContactWrenches`, `EvaluateQuality` per grasp, one thread), the two "
        "alternating, wall time, median of {r} repeats. A ratio below 1 is the module's cost "
        "over the C++ loop."
    ).format(g=py["grasps"], n=py["contacts"], r=py["repeats"])
    return Section("The Python module's batch Q and the C++ loop", text, rows)


TORQUE_SCALES = {"max_radius": "over the largest radius", "mean_radius": "over the mean radius",
                 "unit": "with rho = 1"}


def setting_words(setting):
    scale = setting["torque_scale"]
    return "mu %g, %d cone edges, torques about the centre of mass %s" % (
        setting["mu"], setting["cone_edges"], TORQUE_SCALES.get(scale, "over " + str(scale)))


def section_episodes(data):
    ep = data.load("episodes.json")
    paper = json.load(open(os.path.join(data.root, "analysis", "paper_values.json")))["table3"]
    rows = []
    for mesh in PAPER_MESHES:
        walk = [r["seconds"] for r in ep["meshes"][mesh]["walk"]]
        paper_mean = paper["rows"][mesh]["mean_s"]
        rows.append(Row(
            "%s: one episode" % MESH_NAMES[mesh],
            Figure(statistics.mean(walk), note="mean (median %s)" % format_seconds(median(walk))),
            Figure(paper_mean, note="mean (Table III)"),
            code(ep["commands"]["walk"].replace("MESH", mesh)) if not rows else
            "the same, per mesh"))
    text = (
        "The paper's protocol: one episode of `trigrasp plan` (K 100, R 10, 4 fingers), in the "
        "calibrated setting of the reproduction ({s}; `paper_figures/calibration.json`), on one "
        "thread, seeds 1 to {n}; the time is the planner's (`seconds` in each result: loading "
        "excluded). The reference is the paper's Table III, its mean over 100 episodes on its own "
        "machine and implementation, so this row alone is not side by side in one run, and the "
        "ratio is of the two means. Episode times are heavy-tailed (a restart draws random "
        "grasps until one reaches the threshold), so the median is given beside the mean."
    ).format(s=setting_words(ep["setting"]), n=ep["episodes"])
    return Section("Planning: one paper-protocol episode beside the paper's", text, rows)


def section_polish(data):
    ep = data.load("episodes.json")
    rows = []
    labels = (("polish", "`--polish`"), ("thorough", "`--polish-effort thorough`"))
    for mesh in PAPER_MESHES:
        records = ep["meshes"][mesh]
        walk = records["walk"]
        for label, flag in labels:
            polished = records[label]
            rows.append(Row(
                "%s, %s: median episode; mean Q" % (MESH_NAMES[mesh], flag),
                Figure(median(r["seconds"] for r in polished),
                       note="; Q %.4f" % statistics.mean(r["q"] for r in polished)),
                Figure(median(r["seconds"] for r in walk),
                       note="(the walk alone); Q %.4f" % statistics.mean(r["q"] for r in walk)),
                "%s; %s" % (code(ep["commands"][label].replace("MESH", mesh)),
                            code(ep["commands"]["walk"].replace("MESH", mesh)))
                if not rows else "the same, per mesh"))
    text = (
        "The joint refinement after the walks (`--polish`: every restart's polish screened for "
        "7 steps, the best 3 polished on, one hop; `--polish-effort thorough`: every restart "
        "polished, up to 3 hops) beside the walk alone, in the setting above, on the same "
        "{n} seeds, one thread, the three alternating in {c} blocks of seeds. The ratio is the "
        "walk's median over the polished one's: the share of a polished episode's time that "
        "the walk alone takes; the mean Q is what the extra time buys."
    ).format(n=ep["episodes"], c=data.run["counts"].get("episode_chunks", 1))
    return Section("Polishing: `--polish` and `--polish-effort thorough` beside the walk alone",
                   text, rows)


def section_simulate(data):
    path = os.path.join(data.json_dir, "simulate.json")
    if not os.path.isfile(path):  # trigrasp-simulate not built (MuJoCo missing)
        return None
    sim = data.load("simulate.json")
    rows = []
    for size in sim["sizes"]:
        rows.append(Row(
            "UV sphere, %s triangles: one grasp" % format(size["triangles"], ","),
            Figure(median(size["seconds"]),
                   note="median of %d (%s prisms; the process: %s wall, %s CPU per grasp)" % (
                       len(size["seconds"]), "-".join(str(p) for p in sorted(set(
                           [min(size["prisms"]), max(size["prisms"])]))),
                       format_seconds(size["process_seconds"]),
                       format_seconds(size["process_cpu_seconds"] / len(size["seconds"])))),
            None, code(sim["command"]) if not rows else "the same, per mesh"))
    text = (
        "`trigrasp simulate` with its defaults (settle 0.3 s, gravity 0.5 s along each of six "
        "directions, 24 random wrench directions and Q's facet's, 8 bisections each; timestep "
        "1 ms) on one thread, of the grasps `trigrasp plan --seed 1 --episodes N` finds on UV "
        "spheres of radius 5 cm; the time is the record's `seconds` (model, settle, gravity and "
        "wrench tests of one grasp), beside it the prisms of the faces a fingertip can reach "
        "and the whole process (the mesh's loading, its mass properties and the prisms' wall "
        "ray casts), its CPU time per grasp beside it: on a shared machine the wall time "
        "includes waiting for a core. MuJoCo has no reference here: no other tool simulates "
        "these grasps.")
    if len(sim["sizes"]) < 3:
        text += (" The run that wrote this section was stopped before the larger spheres (of the "
                 "bench's 1k, 10k and 100k triangles) had finished: only the sizes listed were "
                 "measured.")
    return Section("Grasps in physics: `trigrasp simulate` per grasp", text, rows)


def smooth_shares(mesh_data):
    """The parts of one profiled episode, in % of its instructions, as the page words them."""
    total, parts = mesh_data["instructions"], mesh_data["parts"]
    get = lambda k: parts.get(k, 0)
    own = get("solves") - get("q") - get("check") - get("mumps")
    rest = total - get("solves") - get("projections") - get("walker")
    shares = [("Q and its gradient", get("q")), ("MUMPS (Ipopt's linear algebra)", get("mumps")),
              ("Ipopt's own", own), ("the result again with qhull", get("check")),
              ("projections", get("projections")), ("the walker's starts", get("walker")),
              ("the rest (start-up, loading, output)", rest)]
    return [(label, 100.0 * count / total) for label, count in shares]


def section_smooth(data):
    sm = data.load("smooth.json")
    rows = []
    for mesh in PAPER_MESHES:
        m = sm["meshes"][mesh]
        records = m["records"]
        rows.append(Row(
            "%s: one episode (CPU time); mean Q" % MESH_NAMES[mesh],
            Figure(m["cpu_seconds"] / len(records),
                   note="; Q %.4f; %s evaluations of Q" % (
                       statistics.mean(r["q"] for r in records),
                       format_number(statistics.mean(r["evaluations"] for r in records)))),
            command=code(sm["commands"]["episodes"].replace("MESH", mesh)) if not rows else
            "the same, per mesh"))
    flags = sm["flags"]
    text = (
        "`trigrasp smooth` (the Ipopt baseline on analytic patches) in Table V's setting "
        "(`analysis/table5.py`: {s}; K {k}, R {r}, 4 fingers, Danskin's gradient, at most {it} "
        "Ipopt iterations per restart and the stop rule's defaults), on one thread, seeds 1 to "
        "{n}: Table V's episodes, their mean Q and their mean number of evaluations of Q. The "
        "time is the process's CPU time per episode (user and system, loading and the walker's "
        "run that gives the starts included), so other processes on the machine count little. "
        "No reference is measured here: the next table says what the time is spent on."
    ).format(s=setting_words(sm["setting"]), k=flags[flags.index("--K") + 1],
             r=flags[flags.index("--restarts") + 1], it=sm["max_iter"], n=sm["episodes"])
    return Section("The smooth baseline: an episode on one thread", text, rows)


def section_smooth_profile(data):
    sm = data.load("smooth.json")
    rows = []
    for mesh in PAPER_MESHES:
        m = sm["meshes"][mesh]
        shares = ", ".join("%s %.1f%%" % (label, share) for label, share in smooth_shares(m))
        first = next(r for r in m["records"] if r["seed"] == sm["seed"])
        per_q = m["parts"].get("q", 0) / max(1, first["evaluations"])
        rows.append(Row("%s: one episode (seed %d)" % (MESH_NAMES[mesh], sm["seed"]),
                        Figure(text="%s instructions" % format_number(m["instructions"]),
                               note="; %s; %s instructions per evaluation of Q" % (
                                   shares, format_number(per_q))),
                        command=code(sm["commands"]["profile"].replace("MESH", mesh))
                        if not rows else "the same, per mesh"))
    text = (
        "The first episode of each mesh above run again under callgrind (valgrind), which counts "
        "the instructions every function executes: a count that does not depend on the "
        "machine's load. Each share is a part of the episode's instructions: Q and its gradient "
        "(the evaluations Ipopt asks for, and Q at each restart's start and end; per evaluation, "
        "its instructions over the episode's evaluations: the grasps an optimiser visits are in "
        "force closure with many near-tied facets, dearer than the random grasps of the first "
        "table), MUMPS (the "
        "factorisations and solves of Ipopt's linear systems), Ipopt's own (the rest of the "
        "restarts' solves: its iterations, line search and the solve's set-up), the result "
        "again with qhull (each restart's optimum re-evaluated with the reference), the "
        "projections of the starts onto their patches, the walker's run that gives the starts, "
        "and the rest of the process."
    )
    return Section("The smooth baseline's profile: where an episode's instructions go", text,
                   rows)


SECTIONS = [section_q_evaluation, section_cli_quality, section_loading, section_startup,
            section_python_quality, section_episodes, section_polish, section_smooth,
            section_smooth_profile, section_simulate]


def introduction(data):
    run, m = data.run, data.run["machine"]
    load = "load average (1, 5, 15 minutes) %s at the start and %s at the end" % (
        ", ".join("%.2f" % x for x in run["load_average_start"]),
        ", ".join("%.2f" % x for x in run["load_average_end"]))
    build = run.get("build", {})
    lines = [
        "# Performance",
        "",
        "Every figure on this page is written by `./reproduce bench` from the benchmarks' own "
        "JSON output, none by hand: it builds `build/` in Release with the benchmarks, "
        "`tests/bench/bench.py` runs the benchmark programs and commands and keeps what they "
        "report (Google Benchmark's `--benchmark_out` files and its own JSON, in "
        "`build/bench/`), and `tests/bench/report.py` writes this page from those files. To "
        "regenerate it, run `./reproduce bench` (the benchmarks of the run below took %.1f "
        "minutes); `./reproduce bench --quick` runs the same chain with tiny counts into "
        "`build/bench-quick/`, a smoke test whose figures mean nothing." % (run["seconds"] / 60),
        "",
        "**Side by side in one run.** Each trigrasp figure and its reference are measured by "
        "the same invocation on the same inputs, one after the other or alternating, so that "
        "the machine's state is the same for both. The ratio is the reference's value over "
        "trigrasp's (above 1, trigrasp is faster); it carries across machines better than the "
        "times themselves. The figures vary with the machine's load: other processes slow "
        "both sides, not always alike; the CPU-time figures (the evaluator's, the loader's) "
        "feel it least. The one reference not measured here is the paper's own Table III.",
        "",
        "**Machine.** %s (as `/proc/cpuinfo` names it), %d cores, %s, %s, %s; %s; %s." % (
            m["cpu"], m["cores"], m["os"], m["kernel"], m["arch"],
            "%s build (`%s`)%s" % (build.get("type", "?"), build.get("flags", "?"),
                                   ", " + build["compiler"] if build.get("compiler") else ""),
            load),
        "",
    ]
    # The 15-minute (and the start's 5-minute) averages reach back before the run: the load
    # during it is the 1-minute ones at either end and the 5-minute one at the end.
    during = [run["load_average_start"][0]] + run["load_average_end"][:2]
    if max(during) > m["cores"]:
        lines += ["The machine was shared with other work during this run (a load average above "
                  "its %d cores), so its wall times are longer than on an idle machine, and the "
                  "ratios of wall times noisier." % m["cores"], ""]
    if run.get("quick"):
        lines += ["**This is a `--quick` run: tiny counts, figures that mean nothing.**", ""]
    return "\n".join(lines)


def render(data):
    parts = [introduction(data)]
    for make in SECTIONS:
        section = make(data)
        if section is None:
            continue
        parts.append("## %s\n\n%s\n\n%s\n" % (section.title, section.text, table(section.rows)))
    return "\n".join(parts)


def write(json_dir, out, root):
    text = render(Data(json_dir, root))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json_dir", help="the folder of a bench run's JSON files")
    parser.add_argument("--out", help="the page to write (default ROOT/docs/performance.md)")
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))))
    args = parser.parse_args()
    try:
        write(args.json_dir, args.out or os.path.join(args.root, "docs", "performance.md"),
              args.root)
    except ReportError as e:
        print("trigrasp: error: bench report: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
