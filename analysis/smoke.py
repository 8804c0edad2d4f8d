"""End-to-end smoke test of the pipeline: every target with --quick in a temporary folder.

    python3 analysis/smoke.py --root ROOT --trigrasp build/bin/trigrasp [--keep]

Copies ROOT/paper_figures to a temporary folder, runs every pipeline target that exists, in the
order of `./reproduce`, with --quick --out-dir TMP/paper_figures --results-dir TMP/results, and
checks that each target exits 0 and (re)writes every artifact it owns. A target whose script does
not take --out-dir is skipped (it would write into the tree). Exit code 0 when all pass, 1
otherwise; nothing outside the temporary folder is written.
"""

import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

# Artifacts (glob patterns in the output folder) each target must write.
ARTIFACTS = {
    "table1": ["table1.md", "table1.csv"],
    "fig4": ["fig4*.png"],
    "calibrate": ["calibration.md", "calibration.csv", "calibration.json"],
    "fidelity": ["fidelity.md", "fidelity.json", "fidelity.png"],
    "table2": ["table2.md", "table2.csv", "table2_best.md", "table2_best.csv"],
    "table3": ["table3.md", "table3.csv", "table3_best.md", "table3_best.csv"],
    "table4": ["table4.md", "table4.csv", "table4_best.md", "table4_best.csv"],
    "fig5": ["fig5.png", "fig5.csv", "fig5_best.png", "fig5_best.csv"],
    "fig6": ["fig6.png", "fig6.csv", "fig6.md", "fig6.html"],
    "fig7": ["fig7.png", "fig7.csv", "fig7_summary.csv", "fig7_best.png", "fig7_best.csv",
             "fig7_best_summary.csv"],
    "fig_scaling": ["fig_scaling.png", "fig_scaling.csv"],
    "table5": ["table5.md"],
    "best_known": ["best_known.md", "best_known.json"],
    "fig6b": ["fig6b*.png"],
    "table6": ["table6.md"],
    "grippers": ["grippers.md", "grippers.csv"],
    "physics": ["physics.md", "physics.csv", "physics.png"],
    "label_bench": ["label_bench.md", "label_bench.json", "label_bench.csv"],
    "report": ["REPORT.md"],
}


# Beyond --quick, for the targets that take most of a smoke run under the sanitizers (the
# polished restarts and the smooth baseline of best_known and table5, the clouds of table6): one
# episode per object exercises every step of them.
SMOKE_OPTIONS = {
    "best_known": ["--episodes", "1", "--smooth-episodes", "1"],
    "table5": ["--smooth-episodes", "1"],
    "table6": ["--episodes", "1"],
    "grippers": ["--episodes", "1"],
    "physics": ["--episodes", "1"],
}


def takes_out_dir(script):
    """Whether the script's --help lists --out-dir (and so can write into a temporary folder)."""
    result = subprocess.run([sys.executable, script, "--help"], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    return result.returncode == 0 and "--out-dir" in result.stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    common.add_repository_options(parser)
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args, _ = parser.parse_known_args()
    common.resolve_repository(args)
    root, trigrasp = args.root, args.trigrasp
    tmp = tempfile.mkdtemp(prefix="trigrasp-smoke-")
    out_dir, results_dir = os.path.join(tmp, "paper_figures"), os.path.join(tmp, "results")
    if os.path.isdir(os.path.join(root, "paper_figures")):
        shutil.copytree(os.path.join(root, "paper_figures"), out_dir)
    os.makedirs(out_dir, exist_ok=True)
    failures, ran, skipped = [], [], []
    start_all = time.time()
    for target in common.TARGETS:
        script = os.path.join(root, "analysis", target + ".py")
        if not os.path.isfile(script):
            continue
        if not takes_out_dir(script):
            skipped.append(target)
            print("[smoke] skip %s: its script takes no --out-dir" % target, file=sys.stderr)
            continue
        started = time.time() - 1.0
        cmd = [sys.executable, script, "--root", root, "--trigrasp", trigrasp, "--quick",
               "--threads", str(args.threads), "--out-dir", out_dir, "--results-dir", results_dir,
               *SMOKE_OPTIONS.get(target, [])]
        print("[smoke] %s" % target, file=sys.stderr, flush=True)
        result = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        print("[smoke] %s: %.1f s" % (target, time.time() - 1.0 - started), file=sys.stderr,
              flush=True)
        ran.append(target)
        if result.returncode != 0:
            failures.append("%s exited %d:\n%s" % (target, result.returncode, result.stdout[-3000:]))
            continue
        for pattern in ARTIFACTS.get(target, []):
            found = [p for p in glob.glob(os.path.join(out_dir, pattern))
                     if os.path.getsize(p) > 0 and os.path.getmtime(p) >= started]
            if not found:
                failures.append("%s did not write %s" % (target, pattern))
    print("[smoke] ran %d targets in %.1f s (%s)%s" % (
        len(ran), time.time() - start_all, " ".join(ran),
        "; skipped " + " ".join(skipped) if skipped else ""), file=sys.stderr)
    if args.keep:
        print("[smoke] kept %s" % tmp, file=sys.stderr)
    else:
        shutil.rmtree(tmp, ignore_errors=True)
    if failures:
        for failure in failures:
            print("[smoke] FAIL %s" % failure, file=sys.stderr)
        return 1
    print("[smoke] all artifacts present", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
