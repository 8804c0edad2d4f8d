"""docs/performance.md's writer (tests/bench/report.py) and the bench run behind it.

The fixture tests/data/bench/ is the JSON of one `./reproduce bench --quick` run (Google
Benchmark's context without its date, host name and executable path; only the median aggregate
kept); the report written from it must have every section and row, every ratio equal to the
reference over trigrasp, and figures equal to those computed here from the JSON directly. With a
build that has the benchmarks (TRIGRASP_BUILD_DIR or build/), a --quick run of the whole chain
must write a complete page too. No timing is asserted.
"""

import json
import os
import re
import shutil
import statistics
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIXTURE = os.path.join(ROOT, "tests", "data", "bench")
REPORT = os.path.join(ROOT, "tests", "bench", "report.py")
BENCH = os.path.join(ROOT, "tests", "bench", "bench.py")
MESHES = ["joystick", "c_shape", "teapot", "cube", "sphere"]

# The sections in the page's order: a word of each title, and the rows each table has.
SECTIONS = [("Q evaluation", 6), ("`trigrasp quality`", 3), ("Loading", 6), ("Start-up", 2),
            ("Python", 5), ("paper-protocol episode", 5), ("Polishing", 10),
            ("smooth baseline: an episode", 5), ("smooth baseline's profile", 5)]
UNITS = {"ns": 1e-9, "µs": 1e-6, "ms": 1e-3, "s": 1.0}
TIME = re.compile(r"^(-?[\d,]+(?:\.\d+)?(?:e[-+]?\d+)?) (ns|µs|ms|s)(?:[\s;)]|$)")


def load(name, folder=FIXTURE):
    with open(os.path.join(folder, name)) as f:
        return json.load(f)


def write_report(json_dir, out):
    return subprocess.run([sys.executable, REPORT, json_dir, "--out", str(out), "--root", ROOT],
                          capture_output=True, text=True)


def seconds(cell):
    """The time a cell starts with, in seconds; None when it starts with none."""
    m = TIME.match(cell)
    return float(m.group(1).replace(",", "")) * UNITS[m.group(2)] if m else None


def sections(text):
    """{title: [row cells]} of the page's tables, in order."""
    found, title = {}, None
    for line in text.splitlines():
        if line.startswith("## "):
            title = line[3:]
            found[title] = []
        elif line.startswith("| ") and title and not line.startswith("| measurement") and \
                not line.startswith("| :---"):
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
            assert len(cells) == 5, line
            found[title].append(cells)
    return found


def check_page(text):
    """Every section with its rows, every ratio the reference over trigrasp; the tables."""
    assert text.startswith("# Performance\n")
    assert "./reproduce bench" in text and "Side by side in one run" in text
    assert re.search(r"\*\*Machine\.\*\* .+, \d+ cores, ", text)
    tables = sections(text)
    titles = list(tables)
    # The physics section is there only when the bench's build has trigrasp-simulate (MuJoCo):
    # one row per sphere size it measured, none with a reference.
    if titles and "Grasps in physics" in titles[-1]:
        physics = tables.pop(titles.pop())
        assert 1 <= len(physics) <= 3, physics
        for measurement, trigrasp, reference, ratio, command in physics:
            assert "triangles" in measurement and seconds(trigrasp) is not None, measurement
            assert reference == "—" and ratio == "—", measurement
    assert len(titles) == len(SECTIONS), titles
    for (word, rows), title in zip(SECTIONS, titles):
        assert word in title, (word, title)
        assert len(tables[title]) == rows, (title, tables[title])
    ratios = 0
    for title, rows in tables.items():
        for measurement, trigrasp, reference, ratio, command in rows:
            assert measurement and trigrasp and command, (title, measurement)
            ours, theirs = seconds(trigrasp), seconds(reference)
            if ours is None or theirs is None:
                assert ratio == "—", (title, measurement, ratio)
                continue
            # Each shown to 3 significant digits: within 1% of the shown values' ratio.
            shown = float(ratio.rstrip("x").replace(",", ""))
            assert shown == pytest.approx(theirs / ours, rel=0.01), (title, measurement)
            ratios += 1
    assert ratios == 5 + 2 + 6 + 2 + 5 + 5 + 10
    return tables


def rows_of(tables, word):
    return next(rows for title, rows in tables.items() if word in title)


def close(cell, value):
    """The cell's leading figure is value, to its 3 significant digits."""
    shown = seconds(cell)
    assert shown is not None, cell
    return shown == pytest.approx(value, rel=0.005)


def test_the_page_from_a_recorded_run(tmp_path):
    out = tmp_path / "performance.md"
    p = write_report(FIXTURE, out)
    assert p.returncode == 0, p.stderr
    text = out.read_text()
    tables = check_page(text)
    # No dates, no commit hashes: the page states what is true of the run, no history.
    assert not re.search(r"\b\d{4}-\d\d-\d\d\b", text)
    assert not re.search(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}\b", text)

    # The figures, computed here from the JSON: the fast evaluator's and qhull's medians ...
    q = {b["run_name"]: b for b in load("q_evaluation.json")["benchmarks"]}
    for mesh, row in zip(MESHES, rows_of(tables, "Q evaluation")):
        b = q["BM_AgreementPaperMesh/%s/iterations:1" % mesh]
        assert close(row[1], b["median_us_fast"] * 1e-6) and close(row[2],
                                                                     b["median_us_qhull"] * 1e-6)
    worst = max(q["BM_AgreementPaperMesh/%s/iterations:1" % m]["max_abs_diff"] for m in MESHES)
    assert rows_of(tables, "Q evaluation")[5][1].startswith("%.2g " % worst)
    # ... the command's time per grasp without its start-up ...
    cli = load("cli_quality.json")
    s, n = cli["seconds"], cli["grasps"]
    start = statistics.median(s["empty"])
    per_grasp = rows_of(tables, "`trigrasp quality`")[0]
    assert close(per_grasp[1], (statistics.median(s["fast"]) - start) / n["fast"])
    assert close(per_grasp[2], (statistics.median(s["qhull"]) - start) / n["qhull"])
    # ... the loaders' CPU time (the median aggregate, not a single repetition) ...
    medians = {b["run_name"]: b for b in load("loading.json")["benchmarks"]
               if b.get("aggregate_name") == "median"}
    for e, row in enumerate(rows_of(tables, "Loading")):
        ours = medians["BM_Load/size:0/encoding:%d" % e]
        ref = medians["BM_LoadReference/size:0/encoding:%d" % e]
        assert close(row[1], ours["cpu_time"] * 1e-3) and close(row[2], ref["cpu_time"] * 1e-3)
    # ... start-up beside /bin/true ...
    st = load("startup.json")["seconds"]
    for label, row in zip(("help", "info"), rows_of(tables, "Start-up")):
        assert close(row[1], statistics.median(st[label]))
        assert close(row[2], statistics.median(st["true"]))
    # ... the Python module beside the C++ loop ...
    py = {m["mesh"]: m for m in load("python_quality.json")["meshes"]}
    for mesh, row in zip(MESHES, rows_of(tables, "Python")):
        assert close(row[1], statistics.median(py[mesh]["python_seconds_per_grasp"]))
        assert close(row[2], statistics.median(py[mesh]["cpp_seconds_per_grasp"]))
    # ... the episodes' mean beside the paper's Table III mean, the median shown too ...
    ep = load("episodes.json")
    with open(os.path.join(ROOT, "analysis", "paper_values.json")) as f:
        paper = json.load(f)["table3"]["rows"]
    for mesh, row in zip(MESHES, rows_of(tables, "paper-protocol episode")):
        walk = [r["seconds"] for r in ep["meshes"][mesh]["walk"]]
        assert close(row[1], statistics.mean(walk))
        assert close(row[1].split("(median ")[1], statistics.median(walk))
        assert close(row[2], paper[mesh]["mean_s"])
    # ... and each polish beside the walk on the same seeds, with the mean Q of both.
    polish = rows_of(tables, "Polishing")
    for i, mesh in enumerate(MESHES):
        records = ep["meshes"][mesh]
        assert [r["seed"] for r in records["polish"]] == [r["seed"] for r in records["walk"]]
        for j, label in enumerate(("polish", "thorough")):
            row = polish[2 * i + j]
            assert close(row[1], statistics.median(r["seconds"] for r in records[label]))
            assert "Q %.4f" % statistics.mean(r["q"] for r in records[label]) in row[1]
            assert close(row[2], statistics.median(r["seconds"] for r in records["walk"]))
            assert "Q %.4f" % statistics.mean(r["q"] for r in records["walk"]) in row[2]
    # The smooth baseline: its CPU time per episode, mean Q and evaluations ...
    sm = load("smooth.json")
    for mesh, row in zip(MESHES, rows_of(tables, "smooth baseline: an episode")):
        m = sm["meshes"][mesh]
        assert close(row[1], m["cpu_seconds"] / len(m["records"]))
        assert "Q %.4f" % statistics.mean(r["q"] for r in m["records"]) in row[1]
        evaluations = statistics.mean(r["evaluations"] for r in m["records"])
        assert "; %s evaluations of Q" % ("%.3g" % evaluations if evaluations < 1000 else
                                          "{:,}".format(int(round(evaluations)))) in row[1]
        assert row[2] == "—"
    # ... and its profile: the instructions and their parts, which add up to the whole.
    for mesh, row in zip(MESHES, rows_of(tables, "smooth baseline's profile")):
        m, parts = sm["meshes"][mesh], sm["meshes"][mesh]["parts"]
        assert row[1].startswith("{:,} instructions; ".format(m["instructions"]))
        shares = [float(x) for x in re.findall(r" (-?\d+\.\d)%", row[1])]
        assert len(shares) == 7 and sum(shares) == pytest.approx(100.0, abs=0.5), row[1]
        assert shares[0] == pytest.approx(100.0 * parts["q"] / m["instructions"], abs=0.05)
        assert shares[1] == pytest.approx(100.0 * parts["mumps"] / m["instructions"], abs=0.05)
        assert all(x >= 0.0 for x in shares), row[1]
        first = next(r for r in m["records"] if r["seed"] == sm["seed"])
        per_q = re.search(r"; ([\d,.e+]+) instructions per evaluation of Q$", row[1])
        assert per_q, row[1]
        assert float(per_q.group(1).replace(",", "")) == pytest.approx(
            parts["q"] / first["evaluations"], rel=0.005)


def test_the_committed_page_is_whole():
    """docs/performance.md has every section of the report, each ratio from its two cells, and
    is a full run's."""
    with open(os.path.join(ROOT, "docs", "performance.md")) as f:
        text = f.read()
    check_page(text)
    assert "This is a `--quick` run" not in text


def test_a_missing_input_is_one_clear_error(tmp_path):
    folder = tmp_path / "json"
    shutil.copytree(FIXTURE, folder)
    os.remove(folder / "episodes.json")
    p = write_report(str(folder), tmp_path / "performance.md")
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("trigrasp: error: bench report: "), p.stderr
    assert "episodes.json" in lines[0]
    assert not (tmp_path / "performance.md").exists()


def bench_build():
    build = os.environ.get("TRIGRASP_BUILD_DIR", os.path.join(ROOT, "build"))
    needed = [os.path.join(build, "bin", n) for n in
              ("trigrasp", "trigrasp-smooth", "bench_fast_quality", "bench_load",
               "bench_batch_quality")]
    has_module = os.path.isdir(os.path.join(build, "python")) and any(
        n.startswith("trigrasp.") for n in os.listdir(os.path.join(build, "python")))
    return build if all(os.access(p, os.X_OK) for p in needed) and has_module else None


@pytest.mark.skipif(bench_build() is None,
                    reason="no build with the benchmarks (-DTRIGRASP_BUILD_BENCHMARKS=ON)")
def test_a_quick_bench_run_writes_the_whole_page(tmp_path):
    p = subprocess.run([sys.executable, BENCH, "--root", ROOT, "--build", bench_build(),
                        "--quick", "--out", str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    text = (tmp_path / "performance.md").read_text()
    check_page(text)
    assert "This is a `--quick` run" in text
    for name in ("run", "q_evaluation", "cli_quality", "loading", "startup", "python_quality",
                 "episodes", "smooth"):
        assert (tmp_path / (name + ".json")).is_file(), name
