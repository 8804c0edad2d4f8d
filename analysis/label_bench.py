"""Labelling a real data set: `trigrasp label` on the meshes of CGAL's own data (a benchmark).

The meshes of Debian's libcgal-demo (/usr/share/doc/libcgal-dev/data.tar.gz: every .off, .obj,
.stl and .ply in it, about 150) are extracted into RESULTS/label_bench/meshes and listed in a
manifest that scales each to a hand's size (a bounding-box diagonal of 12 cm; a file `trigrasp
info` cannot read is listed unscaled, and is refused). They are labelled by the jaw
(`trigrasp label MANIFEST --planner plan-jaw --max-width 0.08 --robust 20 --grasps 40`), from
scratch, three ways: on 1 thread, on 2 threads, and as a 2-task Slurm array (datasets/label.sbatch,
one CPU per task) on a one-node cluster this script starts and stops by its daemons' process ids
(analysis/slurm_node.py; needs root and Debian's Slurm packages, else that row says why it did
not run). Writes OUT/label_bench.md, OUT/label_bench.json and OUT/label_bench.csv (per object):
objects per minute and grasps per second per configuration, the share of positives and
negatives, grasps per object, and the refused meshes with the loader's reasons. Not part of
`all` (a few minutes); `./reproduce label_bench`. --quick: 12 meshes, 4 grasps of 2 samples.
"""

import json
import math
import os
import platform
import shutil
import subprocess
import sys
import tarfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402
import slurm_node  # noqa: E402

ARCHIVE = "/usr/share/doc/libcgal-dev/data.tar.gz"
EXTENSIONS = (".off", ".obj", ".stl", ".ply")
DIAGONAL = 0.12  # metres: a hand-sized object
MAX_WIDTH = 0.08
GRASPS, ROBUST = 40, 20
QUICK_GRASPS, QUICK_ROBUST, QUICK_MESHES = 4, 2, 12


def extract(args):
    folder = os.path.join(args.results_dir, "label_bench", "meshes")
    if not os.path.isfile(ARCHIVE):
        common.fail("%s is missing: install Debian's libcgal-demo (in ./reproduce's packages)"
                    % ARCHIVE)
    if os.path.isdir(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)
    with tarfile.open(ARCHIVE) as archive:
        members = sorted((m for m in archive.getmembers()
                          if m.isfile() and m.name.lower().endswith(EXTENSIONS)),
                         key=lambda m: m.name)
        if args.quick:
            members = members[:QUICK_MESHES]
        for m in members:
            m.name = m.name.split("/", 1)[1] if "/" in m.name else m.name  # drop "data/"
            archive.extract(m, folder)
    return folder, [m.name for m in members]


def write_manifest(args, folder, names):
    """MANIFEST: each mesh with the scale that makes its bounding-box diagonal DIAGONAL."""
    lines = []
    for name in names:
        info = subprocess.run([args.trigrasp, "info", os.path.join(folder, name)],
                              capture_output=True, text=True)
        scale = None
        if info.returncode == 0:
            box = json.loads(info.stdout)["bbox"]
            diagonal = math.dist(box["min"], box["max"])
            if diagonal > 0:
                scale = DIAGONAL / diagonal
        lines.append(name if scale is None else "%s %r" % (name, scale))
    path = os.path.join(folder, "manifest.txt")
    common.write_text(path, "# each mesh scaled to a %g m bounding-box diagonal\n" % DIAGONAL
                      + "\n".join(lines) + "\n")
    return path


def label_options(args):
    grasps, robust = (QUICK_GRASPS, QUICK_ROBUST) if args.quick else (GRASPS, ROBUST)
    return ["--planner", "plan-jaw", "--max-width", str(MAX_WIDTH), "--robust", str(robust),
            "--grasps", str(grasps)]


def run_local(args, manifest, out, threads):
    cmd = [args.trigrasp, "label", manifest, "--out", out, "--threads", str(threads),
           *label_options(args)]
    pl.log("label_bench: %s" % " ".join(cmd))
    start = time.time()
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seconds = time.time() - start
    if done.returncode != 0:
        common.fail("trigrasp label failed: %s" % done.stderr.strip().splitlines()[-1])
    return seconds


def run_slurm(args, manifest, out, tasks):
    """The wall time of `sbatch --wait` of the array and the merge, or (None, why not)."""
    why = slurm_node.available()
    if why:
        return None, why
    folder = os.path.join(args.results_dir, "label_bench", "slurm")
    if os.path.isdir(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)
    script = os.path.join(args.root, "datasets", "label.sbatch")
    with slurm_node.Cluster(folder) as env:
        env = dict(env, TRIGRASP=os.path.abspath(args.trigrasp))
        cmd = ["sbatch", "--wait", "--array=0-%d" % (tasks - 1), "--cpus-per-task=1",
               "--output=%s/task-%%a.log" % folder, script, manifest, out, *label_options(args)]
        pl.log("label_bench: %s" % " ".join(cmd))
        start = time.time()
        done = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if done.returncode != 0:
            logs = "".join(open(os.path.join(folder, f)).read()[-500:]
                           for f in sorted(os.listdir(folder)) if f.startswith("task-"))
            common.fail("the Slurm array failed: %s %s" % (done.stderr.strip(), logs))
        merged = subprocess.run([args.trigrasp, "label", "--merge", out], capture_output=True,
                                text=True)
        seconds = time.time() - start
        if merged.returncode != 0:
            common.fail("trigrasp label --merge failed: %s" % merged.stderr.strip())
    return seconds, ""


def summary(out, seconds):
    lines = [json.loads(l) for l in open(os.path.join(out, "index.jsonl"))]
    labelled = [l for l in lines if l["status"] == "labelled"]
    grasps = sum(l["grasps"] for l in labelled)
    positives = sum(l["positives"] for l in labelled)
    per_object = sorted(l["grasps"] for l in labelled)
    return {
        "seconds": seconds,
        "objects": len(lines),
        "labelled": len(labelled),
        "refused": len(lines) - len(labelled),
        "grasps": grasps,
        "positives": positives,
        "negatives": grasps - positives,
        "objects_per_minute": 60.0 * len(lines) / seconds,
        "grasps_per_second": grasps / seconds,
        "positive_share": positives / grasps if grasps else None,
        "negative_share": (grasps - positives) / grasps if grasps else None,
        "grasps_per_object": {
            "mean": grasps / len(labelled) if labelled else None,
            "min": per_object[0] if per_object else None,
            "median": per_object[len(per_object) // 2] if per_object else None,
            "max": per_object[-1] if per_object else None,
        },
    }, lines


def reason(line, meshes):
    """The loader's reason without the machine's folder: "b9.ply: no faces"."""
    return line["error"].replace(meshes + os.sep, "").replace("|", "\\|")


def write(args):
    meshes, names = extract(args)
    manifest = write_manifest(args, meshes, names)
    options = label_options(args)
    base = os.path.join(args.results_dir, "label_bench")
    load_start = os.getloadavg()
    configurations = []
    lines = None
    for title, threads in (("1 thread", 1), ("2 threads", 2)):
        out = os.path.join(base, "labels-%d" % threads)
        if os.path.isdir(out):
            shutil.rmtree(out)
        seconds = run_local(args, manifest, out, threads)
        result, lines = summary(out, seconds)
        configurations.append(dict(result, configuration=title))
    out = os.path.join(base, "labels-slurm")
    if os.path.isdir(out):
        shutil.rmtree(out)
    seconds, why = run_slurm(args, manifest, out, 2)
    if seconds is None:
        pl.log("label_bench: no Slurm run: %s" % why)
        configurations.append({"configuration": "Slurm array, 2 tasks", "not_run": why})
    else:
        result, _ = summary(out, seconds)
        configurations.append(dict(result, configuration="Slurm array, 2 tasks"))
    load_end = os.getloadavg()
    # The labels do not depend on the threads or the shards: the runs' indexes agree.
    indexes = [[{k: v for k, v in json.loads(l).items() if k != "seconds"}
                for l in open(os.path.join(base, folder, "index.jsonl"))]
               for folder in ("labels-1", "labels-2", "labels-slurm")
               if os.path.isfile(os.path.join(base, folder, "index.jsonl"))]
    same = all(i == indexes[0] for i in indexes)

    # A refused mesh's triangle count is missing (null).
    rows = [[l["object"], l["status"], "" if l.get("triangles") is None else l["triangles"],
             l["grasps"],
             l.get("positives", ""), l.get("negatives", ""), "%.3f" % l["seconds"],
             reason(l, meshes) if "error" in l else ""] for l in lines]
    common.write_csv(os.path.join(args.out_dir, "label_bench.csv"),
                     ["object", "status", "triangles", "grasps", "positives", "negatives",
                      "seconds", "error"], rows)
    machine = "%s, %d cores" % (platform.processor() or platform.machine(), os.cpu_count() or 1)
    command = "trigrasp label MANIFEST --out LABELS %s" % " ".join(options)
    common.write_json(os.path.join(args.out_dir, "label_bench.json"), {
        "archive": ARCHIVE, "meshes": len(names), "diagonal": DIAGONAL,
        "command": command, "machine": machine, "load_average_start": load_start,
        "load_average_end": load_end, "same_labels": same, "configurations": configurations})

    def cell(c, key, form):
        return form % c[key] if c.get(key) is not None else ""

    table = []
    for c in configurations:
        if "not_run" in c:
            table.append([c["configuration"], "not run: %s" % c["not_run"]] + [""] * 7)
            continue
        g = c["grasps_per_object"]
        table.append([c["configuration"], cell(c, "seconds", "%.1f"),
                      cell(c, "objects_per_minute", "%.1f"), cell(c, "grasps_per_second", "%.1f"),
                      c["grasps"], "%.1f / %d / %d" % (g["mean"], g["min"], g["max"]),
                      cell(c, "positive_share", "%.2f"), cell(c, "negative_share", "%.2f"),
                      "%d / %d" % (c["labelled"], c["refused"])])
    refused = [l for l in lines if l["status"] == "refused"]
    md = ["# Labelling a real data set: CGAL's demo meshes\n",
          "`%s` over the %d meshes (.off, .obj, .stl, .ply) of Debian's libcgal-demo data (%s), "
          "each scaled by the manifest to a %g m bounding-box diagonal, from scratch, on this "
          "machine (%s): on 1 thread, on 2 threads, and as a 2-task Slurm array "
          "(datasets/label.sbatch, one CPU per task, on a one-node cluster; its time includes "
          "the scheduling and the merge). Grasps are the labelled ones (positives: in force "
          "closure, collision-free for the whole gripper, pfc at least 0.5 under the robust "
          "perturbations; negatives the rest). Load average (1, 5, 15 minutes) %s at the start "
          "and %s at the end.\n"
          % (command, len(names), ARCHIVE, DIAGONAL, machine,
             ", ".join("%.2f" % x for x in load_start), ", ".join("%.2f" % x for x in load_end)),
          common.markdown_table(
              ["Configuration", "Wall time (s)", "Objects per minute", "Grasps per second",
               "Grasps", "Grasps per object (mean / min / max)", "Positives", "Negatives",
               "Labelled / refused"], table),
          "\nThe runs' labels are %s (index.jsonl but the timings). An object gives fewer "
          "grasps than asked when it gives too few candidates: a flat patch (a triangle, a "
          "plane) none, as no closing line meets it twice; another when too few are left once "
          "no two may be closer than `--min-distance`. The refused meshes and the loader's "
          "reasons (each is recorded in index.jsonl and the run goes on):\n"
          % ("the same" if same else "NOT the same"),
          common.markdown_table(["Mesh", "Reason"],
                                [[l["object"], reason(l, meshes)] for l in refused], ["l", "l"])
          if refused else "none\n"]
    common.write_text(os.path.join(args.out_dir, "label_bench.md"), "\n".join(md))
    for c in configurations:
        if "not_run" not in c:
            pl.log("label_bench: %s: %d objects in %.1f s (%.1f per minute, %.1f grasps/s)"
                   % (c["configuration"], c["objects"], c["seconds"], c["objects_per_minute"],
                      c["grasps_per_second"]))


if __name__ == "__main__":
    pl.run_target("label_bench", write, __doc__)
