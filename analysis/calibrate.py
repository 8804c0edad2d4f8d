"""Calibration of the three settings the paper does not state: mu, m and the torque scaling.

The domain: mu in [0.3, 1], m in {4, 8} cone edges, torque scale in {max_radius, unit}:
- max_radius (trigrasp's default; docs/design.md, "Torque conventions"): torque / rho, rho =
  the largest distance from the centre of mass to a vertex, so Q does not change when the object
  is scaled;
- unit: rho = 1, raw torques in the mesh's units, what a reader of the paper (which names no
  scaling) might assume from a plain Ferrari-Canny implementation; Q then depends on the size of
  the object.
(`trigrasp plan --torque-scale mean_radius` and other m run the settings left out.)

The criterion is the RMS over the five objects of (our mean Q - the paper's mean Q, Table II),
each setting's episodes K 100, R 10, n 4, seeds S, S+1, ... The search, coarse to fine:
1. coarse: every setting of mu in {0.3, 0.5, 0.7, 1} x m x torque scale;
2. fine: mu halfway between the best coarse setting's mu and each of its neighbours, at the best
   setting's m and torque scale (the RMS is smooth in mu, a step of m or of the scale is not);
3. in each stage the settings race: all start with EPISODES[0] episodes per object, and a
   setting goes on to the next count of EPISODES only while its RMS is within t standard errors
   (of the difference; t Student's 0.975 quantile for n - 1 degrees of freedom) of the best
   one's at the same count n; the episodes go where the decision needs them. The best at the
   largest count the race reached is chosen (ties: the earlier).
The standard error of an RMS is the delta method's over the five per-object means (the
residuals' sample deviations / sqrt(n)). The chosen setting is then evaluated over the episodes
of Tables II-IV (--episodes, 100), which they run anyway: calibration.md states its residuals
with their standard errors, and its margin over the runner-up. Writes OUT/calibration.md, OUT/calibration.csv and
OUT/calibration.json, and RESULTS/calibration.json, which every other target reads (fallback: mu
0.5, m 8, max_radius). The episodes are those of the Tables II-IV experiment's records
(pipeline.RECORD), so the chosen setting's are the first episodes of Tables II-IV (same cache
key).
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

MUS = [0.3, 0.5, 0.7, 1.0]
CONE_EDGES = [4, 8]
TORQUE_SCALES = ["max_radius", "unit"]
# Episodes per object of a setting still in the race, in turn.
EPISODES = [4, 8, 16]
QUICK_GRID = ([0.5], [4, 8], ["max_radius"])
QUICK_EPISODES = [2]


def critical(df):
    """Student's t 0.975 quantile for df degrees of freedom (Cornish-Fisher expansion about the
    normal's 1.96; within 1% of the exact value from df 3 on): a setting whose RMS is more than
    this many standard errors of the difference above the best one's leaves the race."""
    z = 1.959964
    return (z + (z ** 3 + z) / (4 * df) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * df ** 2)
            + (3 * z ** 7 + 19 * z ** 5 + 17 * z ** 3 - 15 * z) / (384 * df ** 3))


def add_options(parser):
    parser.add_argument("--cal-episodes", type=int, default=None,
                        help="the largest episode count per object and setting of the race "
                        "(default %d; %d with --quick)" % (EPISODES[-1], QUICK_EPISODES[-1]))


def schedule(args):
    counts = QUICK_EPISODES if args.quick else EPISODES
    if args.cal_episodes is None:
        return list(counts)
    if args.cal_episodes < 1:
        common.fail("--cal-episodes must be at least 1, got %d" % args.cal_episodes)
    return [n for n in counts if n < args.cal_episodes] + [args.cal_episodes]


def setting_settings(args, obj, mu, m, scale):
    return pl.planner_settings(args, obj, mu, m, scale, **pl.RECORD)


def evaluate(args, mu, m, scale, count, paper):
    """The setting's residuals over its first `count` episodes per object, the RMS and its
    standard error."""
    per_object = {}
    for obj in common.OBJECTS:
        records = pl.episodes(args, "plan", setting_settings(args, obj, mu, m, scale), count,
                              label="calibrate mu %g m %d %s %s" % (mu, m, scale, obj))
        q = [r["q"] for r in records]
        tri = [r["triangles_visited"] for r in records]
        std = pl.std(q) if count > 1 else float("nan")
        per_object[obj] = {
            "mean_q": pl.mean(q), "std_q": std,
            "residual": pl.mean(q) - paper[obj]["mean_q"],
            "residual_se": std / math.sqrt(count),
            "force_closure": sum(1 for r in records if r["q"] > 0) / len(records),
            "mean_s": pl.mean([r["seconds"] for r in records]),
            "mean_evaluations": pl.mean([r["evaluations"] for r in records]),
            "mean_triangles": pl.mean([sum(v) / len(v) for v in tri]),
            "mean_triangles_top": pl.mean([max(v) for v in tri]),
        }
    n = len(per_object)
    rms = math.sqrt(sum(v["residual"] ** 2 for v in per_object.values()) / n)
    # Delta method: d RMS / d r_o = r_o / (n RMS).
    rms_se = (math.sqrt(sum((v["residual"] / (n * rms)) ** 2 * v["residual_se"] ** 2
                            for v in per_object.values())) if rms > 0 else float("nan"))
    rms_std = math.sqrt(sum((v["std_q"] - paper[o]["std_q"]) ** 2 for o, v in per_object.items())
                        / n) if count > 1 else float("nan")
    return {"mu": mu, "cone_edges": m, "torque_scale": scale, "episodes": count, "rms": rms,
            "rms_se": rms_se, "rms_std": rms_std, "objects": per_object}


def separated(r, best):
    """Whether r's RMS is more than critical(n - 1) standard errors of the difference above
    best's, both over n episodes per object."""
    se = math.hypot(r["rms_se"], best["rms_se"])
    n = r["episodes"]
    return n > 1 and not math.isnan(se) and r["rms"] - best["rms"] > critical(n - 1) * se


def race(args, candidates, counts, paper, stage, log):
    """Runs the settings (mu, m, scale) through the episode counts; returns the results of each
    at the last count it reached, in the candidates' order, each with "stage" and "left_at"
    (the count at which it left the race, or None)."""
    alive = list(candidates)
    last = {}
    for count in counts:
        pl.prefetch(args, [{"experiment": "plan", "count": count,
                            "settings": setting_settings(args, obj, *c)}
                           for c in alive for obj in common.OBJECTS])
        results = {c: evaluate(args, *c, count, paper) for c in alive}
        best = min((results[c] for c in alive), key=lambda r: r["rms"])
        for c in alive:
            last[c] = dict(results[c], stage=stage, left_at=None)
        out = [c for c in alive if separated(results[c], best)]
        for c in out:
            last[c]["left_at"] = count
        alive = [c for c in alive if c not in out]
        log.append("%s, %d episodes per object: %d settings, best mu %g m %d %s (RMS %.4f +- %.4f)"
                   ", %d left" % (stage, count, len(results), best["mu"], best["cone_edges"],
                                  best["torque_scale"], best["rms"], best["rms_se"], len(out)))
        if len(alive) == 1:
            break
    return [last[c] for c in candidates]


def fine_mus(mu, levels):
    """mu halfway to each neighbour of mu among the coarse levels."""
    i = levels.index(mu)
    return [round(0.5 * (mu + levels[j]), 6) for j in (i - 1, i + 1) if 0 <= j < len(levels)]


def search(args, paper):
    """The coarse-to-fine search: (every result, the chosen one, the log)."""
    mus, edges, scales = QUICK_GRID if args.quick else (MUS, CONE_EDGES, TORQUE_SCALES)
    counts = schedule(args)
    log = []
    coarse = [(mu, m, s) for mu in mus for m in edges for s in scales]
    results = race(args, coarse, counts, paper, "coarse", log)

    def leader(rs):
        top = max(r["episodes"] for r in rs)
        return min((r for r in rs if r["episodes"] == top), key=lambda r: r["rms"])

    best = leader(results)
    fine = [(mu, best["cone_edges"], best["torque_scale"]) for mu in fine_mus(best["mu"], mus)]
    if fine:
        raced = race(args, [setting(best)] + fine, counts, paper, "fine", log)
        winner = leader(raced)
        if setting(winner) != setting(best) or winner["episodes"] > best["episodes"]:
            results = [winner if setting(r) == setting(winner) else r for r in results]
        best = next(r for r in results if setting(r) == setting(winner)) \
            if setting(winner) == setting(best) else winner
        results += raced[1:]
    return results, best, log


def setting(r):
    return (r["mu"], r["cone_edges"], r["torque_scale"])


def write(args):
    paper = common.paper_values(args.root)["table2"]["rows"]
    results, best, log = search(args, paper)
    for line in log:
        pl.log("calibrate: " + line)
    if args.episodes > best["episodes"]:  # the chosen over Tables II-IV's episodes
        pl.prefetch(args, [{"experiment": "plan", "count": args.episodes,
                            "settings": setting_settings(args, obj, *setting(best))}
                           for obj in common.OBJECTS])
        final = dict(evaluate(args, *setting(best), args.episodes, paper), stage=best["stage"],
                     left_at=None)
        results = [final if r is best else r for r in results]
        best = final
    chosen = {"mu": best["mu"], "cone_edges": best["cone_edges"],
              "torque_scale": best["torque_scale"]}
    # The runner-up: the lowest RMS of the others at the largest count they reached.
    others = [r for r in results if r is not best]
    runner = min(others, key=lambda r: (-r["episodes"], r["rms"])) if others else None
    margin = None
    if runner is not None:
        margin = {"setting": {"mu": runner["mu"], "cone_edges": runner["cone_edges"],
                              "torque_scale": runner["torque_scale"]},
                  "episodes": runner["episodes"], "rms": runner["rms"],
                  "difference": runner["rms"] - best["rms"],
                  "se": math.hypot(runner["rms_se"], best["rms_se"])}
    counts = schedule(args)
    summary = {"chosen": chosen, "rms_mean_q": best["rms"], "rms_mean_q_se": best["rms_se"],
               "episodes_per_setting": best["episodes"],
               "residuals": {o: {"mean": v["residual"], "se": v["residual_se"]}
                             for o, v in best["objects"].items()},
               "runner_up": margin,
               "criterion": "min RMS over the five objects of (mean Q - paper Table II mean Q)",
               "search": {"coarse_mu": sorted({r["mu"] for r in results if r["stage"] == "coarse"}),
                          "fine_mu": sorted({r["mu"] for r in results if r["stage"] == "fine"}),
                          "cone_edges": sorted({r["cone_edges"] for r in results}),
                          "torque_scale": sorted({r["torque_scale"] for r in results}),
                          "episodes": counts,
                          "episodes_run": sum(len(common.OBJECTS) * r["episodes"]
                                              for r in results)},
               "code": pl.trigrasp_version(args), "quick": bool(args.quick)}
    results_copy, out_copy = pl.calibration_paths(args)
    common.write_json(results_copy, summary)
    common.write_json(out_copy, summary)

    header = ["stage", "mu", "cone_edges", "torque_scale", "rms_mean_q", "rms_mean_q_se",
              "rms_std_q", "left_race_at", "object", "episodes", "mean_q", "std_q",
              "paper_mean_q", "residual_mean_q", "residual_se", "force_closure_fraction",
              "mean_s", "mean_evaluations", "mean_triangles_per_finger",
              "mean_triangles_top_finger", "chosen"]
    rows = []
    for r in results:
        for obj in common.OBJECTS:
            o = r["objects"][obj]
            rows.append([r["stage"], r["mu"], r["cone_edges"], r["torque_scale"], r["rms"],
                         r["rms_se"], r["rms_std"], r["left_at"], obj, r["episodes"], o["mean_q"],
                         o["std_q"], paper[obj]["mean_q"], o["residual"], o["residual_se"],
                         o["force_closure"], o["mean_s"], o["mean_evaluations"],
                         o["mean_triangles"], o["mean_triangles_top"], int(r is best)])
    common.write_csv(os.path.join(args.out_dir, "calibration.csv"), header, rows)

    def q_cells(r):
        return ["%.3f (%+.3f)" % (r["objects"][o]["mean_q"], r["objects"][o]["residual"])
                for o in common.OBJECTS]

    def left(r):
        return "chosen" if r is best else ("left at %d" % r["left_at"] if r["left_at"]
                                           else "still in at %d" % r["episodes"])

    ranked = sorted(results, key=lambda r: (-r["episodes"], r["rms"]))
    grid_rows = [[("**%g**" if r is best else "%g") % r["mu"], r["cone_edges"], r["torque_scale"],
                  r["stage"], r["episodes"], "%.4f ± %.4f" % (r["rms"], r["rms_se"]), left(r)]
                 + q_cells(r) for r in ranked]

    def near(r):
        diffs = sum([r["mu"] != best["mu"], r["cone_edges"] != best["cone_edges"],
                     r["torque_scale"] != best["torque_scale"]])
        return diffs <= 1

    def agg(r, key):
        return pl.mean([r["objects"][o][key] for o in common.OBJECTS])

    sens_rows = []
    for factor in ("mu", "cone_edges", "torque_scale"):
        for r in sorted([x for x in results if near(x)], key=lambda x: x[factor]):
            others_fixed = all(r[k] == best[k] for k in ("mu", "cone_edges", "torque_scale")
                               if k != factor)
            if not others_fixed:
                continue
            sens_rows.append(["%s = %s%s" % ({"mu": "mu", "cone_edges": "m",
                                               "torque_scale": "torque"}[factor], r[factor],
                                              " (chosen)" if r is best else ""),
                              r["episodes"], "%.4f" % r["rms"]]
                             + ["%.3f" % r["objects"][o]["mean_q"] for o in common.OBJECTS]
                             + [common.pct(agg(r, "force_closure")),
                                "%.1f" % (1000 * agg(r, "mean_s")),
                                "%.0f" % agg(r, "mean_evaluations"),
                                "%.2f" % agg(r, "mean_triangles"),
                                "%.2f" % agg(r, "mean_triangles_top")])
    labels = [common.DISPLAY_NAMES[o] for o in common.OBJECTS]
    searched = summary["search"]
    n_best = best["episodes"]
    uncertainty = ("Per object, our mean Q minus the paper's, ± its standard error (the sample "
                   "deviation of Q / sqrt(%d)): %s. The RMS is %.4f ± %.4f (delta method over the "
                   "five means; the RMS of noisy residuals is biased up by about their mean "
                   "variance, here %.2g in RMS^2)."
                   % (n_best, ", ".join("%s %+.3f ± %.3f" % (common.DISPLAY_NAMES[o],
                                                             v["residual"], v["residual_se"])
                                        for o, v in best["objects"].items()),
                      best["rms"], best["rms_se"],
                      pl.mean([v["residual_se"] ** 2 for v in best["objects"].values()])))
    if margin:
        uncertainty += (" The runner-up, mu %g, m %d, %s (%d episodes per object), is %.4f ± "
                        "%.4f above it (%.1f standard errors)."
                        % (margin["setting"]["mu"], margin["setting"]["cone_edges"],
                           margin["setting"]["torque_scale"], margin["episodes"],
                           margin["difference"], margin["se"],
                           margin["difference"] / margin["se"] if margin["se"] > 0
                           else float("inf")))
    edge = ""
    if not args.quick and best["mu"] == max(MUS):
        edge = (" The chosen mu is the domain's upper end: the RMS still falls as mu rises to 1, "
                "so a friction coefficient above 1 would fit Table II's means closer; the domain "
                "stops at 1.")
    md = ["# Calibration of mu, m and the torque scaling against Table II\n",
          "The paper states neither the friction coefficient mu, nor the number m of cone edges, "
          "nor how torques are scaled. Criterion: RMS over the five objects of (our mean Q - "
          "paper's mean Q), K 100, R 10, n 4, seeds %d, %d, ... A coarse-to-fine search: "
          "(1) coarse, every setting of mu in {%s}, m in {%s}, torque scale in {%s}; (2) fine, "
          "mu in {%s}, halfway from the best coarse mu to its neighbours, at the best m and "
          "scale. In each stage the settings race: all start at %d episodes per object, and "
          "only those whose RMS is within t standard errors (of the difference; t Student's "
          "0.975 quantile for n - 1 degrees of freedom at n episodes) of the best one's go on%s, "
          "so that the episodes go where the decision needs them: %d episodes "
          "in all, the chosen setting's over the %d episodes of Tables II-IV among them.\n"
          % (args.seed, args.seed + 1, ", ".join("%g" % v for v in searched["coarse_mu"]),
             ", ".join(str(v) for v in searched["cone_edges"]),
             ", ".join(searched["torque_scale"]),
             ", ".join("%g" % v for v in searched["fine_mu"]) or "none",
             counts[0], ", to %s episodes" % ", ".join(str(c) for c in counts[1:])
             if len(counts) > 1 else "",
             searched["episodes_run"], best["episodes"]),
          "Torque scales: `max_radius` divides torques by the largest distance from the centre of "
          "mass to a vertex (trigrasp's default, docs/design.md \"Torque conventions\"; Q is "
          "scale-free); `unit` leaves raw torques in mesh units, which is what a reader might "
          "assume from a plain Ferrari-Canny implementation when the paper names no scaling (Q "
          "then depends on the object's size).\n",
          "**Chosen: mu %g, m %d, torque scale %s** (RMS of mean-Q residuals %.4f ± %.4f over %d "
          "episodes per object). All other targets use it.\n"
          % (best["mu"], best["cone_edges"], best["torque_scale"], best["rms"], best["rms_se"],
             n_best),
          "## Uncertainty\n",
          uncertainty + edge + "\n",
          "## Sensitivity of Tables II-IV (one factor varied, the others at the chosen value)\n",
          "Mean Q per object (Table II); force-closure share, time per episode in ms and "
          "evaluations per episode (Table III, averaged over the objects); triangles explored per "
          "contact and by the most-explored contact (Table IV, averaged over the objects); each "
          "over the episodes the setting reached in the race.\n",
          common.markdown_table(["Setting", "Episodes", "RMS"] + labels
                                + ["FC", "ms", "Evals", "Tri/contact", "Tri top"], sens_rows),
          "\n## Every setting the search ran\n",
          "Most episodes first, then by RMS. Each object's cell: our mean Q (our mean - paper's "
          "mean). Paper: %s.\n"
          % ", ".join("%s %.4f" % (common.DISPLAY_NAMES[o], paper[o]["mean_q"])
                      for o in common.OBJECTS),
          common.markdown_table(["mu", "m", "Torque", "Stage", "Episodes", "RMS ± SE", "Race"]
                                + labels, grid_rows)]
    common.write_text(os.path.join(args.out_dir, "calibration.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("calibrate", write, __doc__, extra=add_options)
