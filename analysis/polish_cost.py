"""The polish's cost beside the walk, side by side in one run (a benchmark, not a target).

    python3 analysis/polish_cost.py [build/bin/trigrasp] [--before OTHER_TRIGRASP] [--seeds N]
                                    [--runs R] [--variant LABEL=FLAGS]
                                    [--before-variant LABEL=FLAGS]

Per paper mesh, N seeds (default 20) on one thread, in Table V's setting (mu 1, m 8, torques /
largest radius): `trigrasp plan` (the walk), `trigrasp plan --polish` (the fast polish: every
restart's walk polished for at most 7 steps, the best 3 polished on with one hop),
`trigrasp plan --polish-effort thorough` (every restart polished, up to 3 hops), each --variant
(a label and further flags of `trigrasp plan`, e.g. "span=--polish --max-span 0.1") and, with
--before, another build's `--polish` and each --before-variant (LABEL=FLAGS, run with that build),
run one after the other per object, R times over (default 3; this machine's timings of one binary
vary by up to 30% between runs); the median over the runs of each run's median episode time, the
mean Q and mean evaluations of each (the same in every run: the walker's per episode, the
polish's own for the others), and each variant's time over the walker's. Run from the repository
root.
"""
import argparse, json, statistics as st, subprocess

parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("trigrasp", nargs="?", default="build/bin/trigrasp")
parser.add_argument("--before", help="another trigrasp whose --polish is measured beside")
parser.add_argument("--seeds", type=int, default=20)
parser.add_argument("--runs", type=int, default=3)
parser.add_argument("--variant", action="append", default=[], metavar="LABEL=FLAGS")
parser.add_argument("--before-variant", action="append", default=[], metavar="LABEL=FLAGS",
                    help="as --variant, run with the --before build")
args = parser.parse_args()

variants = [("walker", args.trigrasp, []), ("polish", args.trigrasp, ["--polish"]),
            ("thorough", args.trigrasp, ["--polish-effort", "thorough"])]
for v in args.variant:
    label, _, flags = v.partition("=")
    if not flags.strip():
        parser.error("--variant %r: expected LABEL=FLAGS" % v)
    variants.append((label, args.trigrasp, flags.split()))
if args.before:
    variants.append(("polish before", args.before, ["--polish"]))
for v in args.before_variant:
    label, _, flags = v.partition("=")
    if not args.before:
        parser.error("--before-variant needs --before")
    if not flags.strip():
        parser.error("--before-variant %r: expected LABEL=FLAGS" % v)
    variants.append((label, args.before, flags.split()))
print("| Object | " + " | ".join("%s Q | %s ms | %s evaluations" % (v, v, v) for v, _, _ in variants)
      + " | " + " | ".join("%s / walker" % v for v, _, _ in variants[1:]) + " |")
print("| :--- " + "| ---: " * (4 * len(variants) - 1) + "|")
for obj in ["joystick", "c_shape", "teapot", "cube", "sphere"]:
    times = {label: [] for label, _, _ in variants}
    row = {}
    for run in range(args.runs):
        for label, binary, extra in variants:
            out = subprocess.run([binary, "plan", "datasets/meshes/%s.off" % obj, "--mu", "1",
                                  "--seed", "1", "--episodes", str(args.seeds), "--threads", "1"]
                                 + extra, capture_output=True, text=True, check=True).stdout
            recs = [json.loads(l) for l in out.splitlines()]
            times[label].append(st.median(r["seconds"] for r in recs))
            own = [sum(rr["polish"]["evaluations"] for rr in r["restarts"] if "polish" in rr)
                   for r in recs] if extra else [r["evaluations"] for r in recs]
            row[label] = (st.median(times[label]), st.mean(r["q"] for r in recs), st.mean(own))
    walker = row["walker"][0]
    print("| %s | " % obj + " | ".join("%.4f | %.1f | %.0f" % (row[v][1], 1000 * row[v][0], row[v][2])
                                      for v, _, _ in variants)
          + " | " + " | ".join("%.1fx" % (row[v][0] / walker) for v, _, _ in variants[1:]) + " |",
          flush=True)
