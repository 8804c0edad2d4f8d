"""Calibration of the three settings the paper does not state: mu, m and the torque scaling.

Grid (documented, small): mu in {0.3, 0.5, 0.7, 1.0} x m in {4, 6, 8, 12} cone edges x torque
scale in {max_radius, mean_radius, unit}:
- max_radius (trigrasp's default; docs/design.md, "Torque conventions"): torque / rho, rho =
  the largest distance from the centre of mass to a vertex, so Q does not change when the object
  is scaled;
- mean_radius: rho = the mean distance from the centre of mass to the vertices (another common
  scale-free normalisation);
- unit: rho = 1, raw torques in the mesh's units, what a reader of the paper (which names no
  scaling) might assume from a plain Ferrari-Canny implementation; Q then depends on the size of
  the object.
For each setting, CAL_EPISODES episodes (default 20) per object with K 100, R 10, n 4. The
criterion is the RMS over the five objects of (our mean Q - the paper's mean Q, Table II); the
setting with the smallest RMS is chosen (ties: the earlier in grid order). Writes
OUT/calibration.md, OUT/calibration.csv and OUT/calibration.json, and RESULTS/calibration.json,
which every other target reads (fallback: mu 0.5, m 8, max_radius). The episodes of the chosen
setting are the first episodes of the Tables II-IV experiment (same cache key).
"""

import itertools
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

# The grid is sized so that calibration takes a few minutes on a 2-core machine: 16 settings x
# 5 objects x 8 episodes. m = 6 and 12 and the mean-radius scaling are left out to fit that
# budget (trigrasp plan --cone-edges / --torque-scale mean_radius run them); pass --cal-episodes
# for a finer estimate of each setting.
MUS = [0.3, 0.5, 0.7, 1.0]
CONE_EDGES = [4, 8]
TORQUE_SCALES = ["max_radius", "unit"]
CAL_EPISODES = 8
QUICK_GRID = ([0.5], [4, 8], ["max_radius"])
QUICK_CAL_EPISODES = 2


def add_options(parser):
    parser.add_argument("--cal-episodes", type=int, default=None,
                        help="episodes per object and setting (default %d; %d with --quick)"
                        % (CAL_EPISODES, QUICK_CAL_EPISODES))


def grid(args):
    mus, edges, scales = QUICK_GRID if args.quick else (MUS, CONE_EDGES, TORQUE_SCALES)
    return list(itertools.product(mus, edges, scales))


def evaluate(args, mu, m, scale, count, paper):
    per_object = {}
    for obj in common.OBJECTS:
        settings = pl.planner_settings(args, obj, mu, m, scale)
        records = pl.episodes(args, "plan", settings, count,
                              label="calibrate mu %g m %d %s %s" % (mu, m, scale, obj))
        q = [r["q"] for r in records]
        tri = [r["triangles_visited"] for r in records]
        per_object[obj] = {
            "mean_q": pl.mean(q), "std_q": pl.std(q),
            "residual": pl.mean(q) - paper[obj]["mean_q"],
            "force_closure": sum(1 for r in records if r["q"] > 0) / len(records),
            "mean_s": pl.mean([r["seconds"] for r in records]),
            "mean_evaluations": pl.mean([r["evaluations"] for r in records]),
            "mean_triangles": pl.mean([sum(v) / len(v) for v in tri]),
            "mean_triangles_top": pl.mean([max(v) for v in tri]),
        }
    rms = math.sqrt(sum(v["residual"] ** 2 for v in per_object.values()) / len(per_object))
    rms_std = math.sqrt(sum((v["std_q"] - paper[o]["std_q"]) ** 2 for o, v in per_object.items())
                        / len(per_object))
    return {"mu": mu, "cone_edges": m, "torque_scale": scale, "rms": rms, "rms_std": rms_std,
            "objects": per_object}


def write(args):
    count = args.cal_episodes or (QUICK_CAL_EPISODES if args.quick else CAL_EPISODES)
    paper = common.paper_values(args.root)["table2"]["rows"]
    results = [evaluate(args, mu, m, s, count, paper) for mu, m, s in grid(args)]
    best = min(results, key=lambda r: r["rms"])  # min keeps the first on ties
    chosen = {"mu": best["mu"], "cone_edges": best["cone_edges"],
              "torque_scale": best["torque_scale"]}
    summary = {"chosen": chosen, "rms_mean_q": best["rms"], "episodes_per_setting": count,
               "criterion": "min RMS over the five objects of (mean Q - paper Table II mean Q)",
               "grid": {"mu": sorted({r["mu"] for r in results}),
                        "cone_edges": sorted({r["cone_edges"] for r in results}),
                        "torque_scale": sorted({r["torque_scale"] for r in results})},
               "code": pl.trigrasp_version(args), "quick": bool(args.quick)}
    results_copy, out_copy = pl.calibration_paths(args)
    common.write_json(results_copy, summary)
    common.write_json(out_copy, summary)

    header = ["mu", "cone_edges", "torque_scale", "rms_mean_q", "rms_std_q", "object",
              "episodes", "mean_q", "std_q", "paper_mean_q", "residual_mean_q",
              "force_closure_fraction", "mean_s", "mean_evaluations", "mean_triangles_per_finger",
              "mean_triangles_top_finger", "chosen"]
    rows = []
    for r in results:
        for obj in common.OBJECTS:
            o = r["objects"][obj]
            rows.append([r["mu"], r["cone_edges"], r["torque_scale"], r["rms"], r["rms_std"], obj,
                         count, o["mean_q"], o["std_q"], paper[obj]["mean_q"], o["residual"],
                         o["force_closure"], o["mean_s"], o["mean_evaluations"],
                         o["mean_triangles"], o["mean_triangles_top"], int(r is best)])
    common.write_csv(os.path.join(args.out_dir, "calibration.csv"), header, rows)

    def q_cells(r):
        return ["%.3f (%+.3f)" % (r["objects"][o]["mean_q"], r["objects"][o]["residual"])
                for o in common.OBJECTS]

    ranked = sorted(results, key=lambda r: r["rms"])
    grid_rows = [[("**%g**" if r is best else "%g") % r["mu"], r["cone_edges"], r["torque_scale"],
                  "%.4f" % r["rms"], "%.4f" % r["rms_std"]] + q_cells(r) for r in ranked]

    def near(r):
        diffs = sum([r["mu"] != best["mu"], r["cone_edges"] != best["cone_edges"],
                     r["torque_scale"] != best["torque_scale"]])
        return diffs <= 1

    def agg(r, key):
        return pl.mean([r["objects"][o][key] for o in common.OBJECTS])

    sens_rows = []
    for factor in ("mu", "cone_edges", "torque_scale"):
        for r in [x for x in results if near(x)]:
            others_fixed = all(r[k] == best[k] for k in ("mu", "cone_edges", "torque_scale")
                               if k != factor)
            if not others_fixed:
                continue
            sens_rows.append(["%s = %s%s" % ({"mu": "mu", "cone_edges": "m",
                                               "torque_scale": "torque"}[factor], r[factor],
                                              " (chosen)" if r is best else ""),
                              "%.4f" % r["rms"]]
                             + ["%.3f" % r["objects"][o]["mean_q"] for o in common.OBJECTS]
                             + [common.pct(agg(r, "force_closure")),
                                "%.1f" % (1000 * agg(r, "mean_s")),
                                "%.0f" % agg(r, "mean_evaluations"),
                                "%.2f" % agg(r, "mean_triangles"),
                                "%.2f" % agg(r, "mean_triangles_top")])
    labels = [common.DISPLAY_NAMES[o] for o in common.OBJECTS]
    md = ["# Calibration of mu, m and the torque scaling against Table II\n",
          "The paper states neither the friction coefficient mu, nor the number m of cone edges, "
          "nor how torques are scaled. Grid: mu in {%s}, m in {%s}, torque scale in {%s}; %d "
          "episodes per object and setting (K 100, R 10, n 4, seeds %d..%d). Criterion: RMS over "
          "the five objects of (our mean Q - paper's mean Q).\n"
          % (", ".join("%g" % v for v in summary["grid"]["mu"]),
             ", ".join(str(v) for v in summary["grid"]["cone_edges"]),
             ", ".join(summary["grid"]["torque_scale"]), count, args.seed, args.seed + count - 1),
          "Torque scales: `max_radius` divides torques by the largest distance from the centre of "
          "mass to a vertex (trigrasp's default, docs/design.md \"Torque conventions\"; Q is "
          "scale-free); `mean_radius` by the mean "
          "distance; `unit` leaves raw torques in mesh units, which is what a reader might assume "
          "from a plain Ferrari-Canny implementation when the paper names no scaling (Q then "
          "depends on the object's size).\n",
          "**Chosen: mu %g, m %d, torque scale %s** (RMS of mean-Q residuals %.4f). All other "
          "targets use it.\n" % (best["mu"], best["cone_edges"], best["torque_scale"], best["rms"]),
          "## Sensitivity of Tables II-IV (one factor varied, the others at the chosen value)\n",
          "Mean Q per object (Table II); force-closure share, time per episode in ms and "
          "evaluations per episode (Table III, averaged over the objects); triangles explored per "
          "contact and by the most-explored contact (Table IV, averaged over the objects).\n",
          common.markdown_table(["Setting", "RMS"] + labels + ["FC", "ms", "Evals", "Tri/contact",
                                                          "Tri top"], sens_rows),
          "\n## Every setting, best first\n",
          "Each object's cell: our mean Q (our mean - paper's mean). Paper: %s.\n"
          % ", ".join("%s %.4f" % (common.DISPLAY_NAMES[o], paper[o]["mean_q"])
                      for o in common.OBJECTS),
          common.markdown_table(["mu", "m", "Torque", "RMS mean", "RMS std"] + labels, grid_rows)]
    common.write_text(os.path.join(args.out_dir, "calibration.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("calibrate", write, __doc__, extra=add_options)
