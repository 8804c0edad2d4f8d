"""The joint polish's cost beside the walk, side by side in one run (a benchmark, not a target).

    python3 analysis/polish_cost.py [build/bin/trigrasp]

Per paper mesh, 20 seeds on one thread, in Table V's setting (mu 1, m 8, torques / largest
radius): `trigrasp plan` and `trigrasp plan --polish`; the median episode time, mean Q and mean
evaluations of each, and the ratio of the medians. Run from the repository root.
"""
import json, subprocess, statistics as st, sys
B = sys.argv[1] if len(sys.argv) > 1 else "build/bin/trigrasp"
for obj in ["joystick", "c_shape", "teapot", "cube", "sphere"]:
    row = {}
    for label, extra in (("walker", []), ("polish", ["--polish"])):
        out = subprocess.run([B, "plan", "datasets/meshes/%s.off" % obj, "--mu", "1",
                              "--seed", "1", "--episodes", "20", "--threads", "1"] + extra,
                             capture_output=True, text=True, check=True).stdout
        recs = [json.loads(l) for l in out.splitlines()]
        row[label] = (st.median(r["seconds"] for r in recs), st.mean(r["q"] for r in recs),
                      st.mean(r["evaluations"] for r in recs))
    w, p = row["walker"], row["polish"]
    print("%-9s walker %.1f ms q %.4f evals %.0f | polish %.1f ms q %.4f evals %.0f | %.1fx time"
          % (obj, 1000 * w[0], w[1], w[2], 1000 * p[0], p[1], p[2], p[0] / w[0]))
