"""Labelling a real data set: `trigrasp label` on the meshes of CGAL's own data (a benchmark).

The meshes of Debian's libcgal-demo (/usr/share/doc/libcgal-dev/data.tar.gz: every .off, .obj,
.stl and .ply in it, about 150) are extracted into RESULTS/label_bench/meshes and labelled with
10 grasps each (`trigrasp label --grasps 10`, the planner's defaults, all cores), from scratch.
Writes OUT/label_bench.md and OUT/label_bench.csv: objects per minute and grasps per second on
this machine, how many objects were labelled and how many refused, and each refused mesh with
the loader's reason. Not part of `all` (a few minutes); `./reproduce label_bench`.
"""

import json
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

ARCHIVE = "/usr/share/doc/libcgal-dev/data.tar.gz"
EXTENSIONS = (".off", ".obj", ".stl", ".ply")
GRASPS = 10


def extract(args):
    folder = os.path.join(args.results_dir, "label_bench", "meshes")
    if not os.path.isfile(ARCHIVE):
        common.fail("%s is missing: install Debian's libcgal-demo (in ./reproduce's packages)"
                    % ARCHIVE)
    if os.path.isdir(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)
    with tarfile.open(ARCHIVE) as archive:
        members = [m for m in archive.getmembers()
                   if m.isfile() and m.name.lower().endswith(EXTENSIONS)]
        if args.quick:
            members = members[:12]
        for m in members:
            m.name = m.name.split("/", 1)[1] if "/" in m.name else m.name  # drop "data/"
            archive.extract(m, folder)
    return folder, len(members)


def reason(line, meshes):
    """The loader's reason without the machine's folder: "b9.ply: no faces"."""
    return line["error"].replace(meshes + os.sep, "").replace("|", "\\|")


def write(args):
    meshes, count = extract(args)
    out = os.path.join(args.results_dir, "label_bench", "labels")
    if os.path.isdir(out):
        shutil.rmtree(out)
    grasps = 2 if args.quick else GRASPS
    cmd = [args.trigrasp, "label", meshes, "--out", out, "--grasps", str(grasps),
           "--threads", str(args.threads)]
    pl.log("label_bench: %d meshes, %d grasps each: %s" % (count, grasps, " ".join(cmd)))
    start = time.time()
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seconds = time.time() - start
    if done.returncode != 0:
        common.fail("trigrasp label failed: %s" % done.stderr.strip().splitlines()[-1])
    lines = [json.loads(l) for l in open(os.path.join(out, "index.jsonl"))]
    labelled = [l for l in lines if l["status"] == "labelled"]
    refused = [l for l in lines if l["status"] == "refused"]
    held = sum(l["force_closure"] for l in labelled)
    triangles = sum(l["triangles"] for l in labelled)
    # A refused mesh's triangle count is missing (null).
    rows = [[l["object"], l["status"], "" if l.get("triangles") is None else l["triangles"],
             l["grasps"],
             l.get("force_closure", ""), "%.3f" % l["seconds"],
             reason(l, meshes) if "error" in l else ""]
            for l in lines]
    common.write_csv(os.path.join(args.out_dir, "label_bench.csv"),
                     ["object", "status", "triangles", "grasps", "force_closure", "seconds",
                      "error"], rows)
    per_minute = 60.0 * len(lines) / seconds
    md = ["# Labelling a real data set: CGAL's demo meshes\n",
          "`%s` over the %d meshes (.off, .obj, .stl, .ply) of Debian's libcgal-demo data "
          "(%s), %d grasps each (the planner's defaults: 4 hard fingers, K 100, R 10), on this "
          "machine (%s, %d threads), from scratch.\n"
          % ("trigrasp label MESHES --out LABELS --grasps %d --threads %d" % (grasps, args.threads),
             len(lines), ARCHIVE, grasps, platform.processor() or platform.machine(),
             args.threads),
          common.markdown_table(
              ["Objects", "Labelled", "Refused", "Triangles labelled", "Grasps",
               "In force closure", "Wall time (s)", "Objects per minute", "Grasps per second"],
              [[len(lines), len(labelled), len(refused), triangles, grasps * len(labelled),
                held, "%.1f" % seconds, "%.1f" % per_minute,
                "%.1f" % (grasps * len(labelled) / seconds)]]),
          "\nThe refused meshes and the loader's reasons (each is recorded in index.jsonl and "
          "the run goes on):\n",
          common.markdown_table(["Mesh", "Reason"],
                                [[l["object"], reason(l, meshes)] for l in refused], ["l", "l"])
          if refused else "none\n"]
    common.write_text(os.path.join(args.out_dir, "label_bench.md"), "\n".join(md))
    pl.log("label_bench: %d objects in %.1f s (%.1f per minute), %d refused"
           % (len(lines), seconds, per_minute, len(refused)))


if __name__ == "__main__":
    pl.run_target("label_bench", write, __doc__)
