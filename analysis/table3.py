"""Table III: planning time per episode, and the number of Q evaluations, per object.

Writes OUT/table3.md and OUT/table3.csv: the paper's seconds, ours, the difference and the
speed-up (paper / ours; different machines and an optimised evaluator, see the notes), and our
mean and standard deviation of evaluations (the paper gives only "around 3000", Sec. V-A).
With fidelity.json, also OUT/table3_best.md|csv: the best-supported reading beside the default,
with the time qhull on every evaluation would take under it on this machine.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

MAX_DRAWS = 1000000  # PlannerOptions::max_draws_per_restart


def rows(args, episodes_of=pl.main_episodes):
    paper = common.paper_values(args.root)["table3"]["rows"]
    out = []
    for obj in common.OBJECTS:
        records = episodes_of(args, obj)
        seconds = [r["seconds"] for r in records]
        evaluations = [r["evaluations"] for r in records]
        full = [r.get("full_evaluations", r["evaluations"]) for r in records]
        draws = [sum(x.get("draws", 0) for x in r.get("restarts", [])) for r in records]
        p = paper[obj]
        ours_mean = pl.mean(seconds)
        out.append({"object": obj, "paper_mean_s": p["mean_s"], "paper_std_s": p["std_s"],
                    "mean_s": ours_mean, "std_s": pl.std(seconds),
                    "diff_mean_s": ours_mean - p["mean_s"],
                    "speedup": p["mean_s"] / ours_mean if ours_mean > 0 else float("nan"),
                    "mean_evaluations": pl.mean(evaluations), "std_evaluations": pl.std(evaluations),
                    "mean_full_evaluations": pl.mean(full), "episodes": len(records),
                    "median_s": pl.median(seconds), "median_evaluations": pl.median(evaluations),
                    "max_evaluations": max(evaluations),
                    "draw_share": sum(draws) / sum(evaluations) if sum(evaluations) else 0.0})
    return out


def write(args):
    pl.prefetch(args, pl.main_jobs(args))
    table = rows(args)
    values = common.paper_values(args.root)
    settings = pl.main_settings(args, "joystick")
    header = ["object", "paper_mean_s", "paper_std_s", "mean_s", "std_s", "diff_mean_s",
              "speedup", "mean_evaluations", "std_evaluations", "mean_full_evaluations", "episodes",
              "median_s", "median_evaluations", "max_evaluations", "draw_share"]
    common.write_csv(os.path.join(args.out_dir, "table3.csv"), header,
                     [[r[h] for h in header] for r in table])
    paper_evals = values.get("fig7", {}).get("planner_mean_evaluations")
    md = ["# Table III: planning time per episode\n",
          "Mean and sample standard deviation over %d episodes per object of the wall time of one "
          "episode (K %d random grasps, then R %d restarts; mesh loading excluded), and of the "
          "number of grasp evaluations. Paper: Table III (seconds only).\n"
          % (args.episodes, settings["K"], settings["restarts"]),
          common.markdown_table(
              ["Object", "Paper avg. T (s)", "Ours avg. T (s)", "Paper std. T", "Ours std. T",
               "Speed-up", "Ours avg. evaluations", "Ours std. evaluations", "Fully evaluated"],
              [[common.DISPLAY_NAMES[r["object"]], common.fmt(r["paper_mean_s"], 2),
                common.fmt(r["mean_s"], 4), common.fmt(r["paper_std_s"], 4),
                common.fmt(r["std_s"], 4), "%.0fx" % r["speedup"],
                common.fmt(r["mean_evaluations"], 0), common.fmt(r["std_evaluations"], 0),
                common.fmt(r["mean_full_evaluations"], 0)] for r in table]),
          "\nSpeed-up = paper's mean time / ours. The machines differ (the paper's is a 2012 "
          "single-core run of an unoptimised qhull-based implementation; ours: this machine, "
          "evaluator `%s` with exact pruning, %d episodes in parallel, each on one thread), so "
          "the ratio measures implementation and hardware together, not the algorithm. The "
          "episodes record Fig. 7's curve, so each batch of candidates is evaluated in the "
          "paper's order, not by its bounds: \"Fully evaluated\" and the times count that "
          "order (a few per cent more work than `trigrasp plan` without `--curve`).\n"
          % (settings["evaluator"], args.threads)]
    md.append("Times and evaluation counts are heavy-tailed, ours and (judging by its standard "
              "deviations) the paper's. Each restart draws random grasps until one reaches Thr, "
              "the best of the K initial ones; the draws are exchangeable with those K, so a "
              "restart needs more than d draws with probability K / (K + d), whose mean is "
              "infinite (a safeguard stops at %d draws per restart). Medians and the largest "
              "episode:\n" % MAX_DRAWS)
    md.append(common.markdown_table(
        ["Object", "Median T (s)", "Median evaluations", "Most evaluations in an episode",
         "Share of evaluations that are start draws"],
        [[common.DISPLAY_NAMES[r["object"]], common.fmt(r["median_s"], 4),
          common.fmt(r["median_evaluations"], 0), "%d" % r["max_evaluations"],
          common.pct(r["draw_share"])] for r in table]))
    if paper_evals:
        md.append("The paper reports no evaluation counts in Table III; Sec. V-A says an episode "
                  "took \"around %d grasp evaluations\" on average (joystick and teapot).\n"
                  % paper_evals)
    md.append("Settings: %s.\n" % pl.settings_summary(args, settings))
    common.write_text(os.path.join(args.out_dir, "table3.md"), "\n".join(md))
    if pl.best_reading(args):
        write_best(args, table)


def best_qhull_ms(args, best):
    """qhull's ms per evaluation under the best reading, as fidelity.json measured it."""
    data = common.read_json(os.path.join(args.root, best["source"])) or {}
    for reading in data.get("readings", []):
        if reading.get("cli_options") == best["cli_options"]:
            return reading["qhull"]["ms_per_evaluation"], reading["qhull"]["extrapolated"]
    return None, False


def write_best(args, default):
    """OUT/table3_best.md|csv: time and evaluations under the best reading beside the default,
    with the time a qhull-per-evaluation implementation would take on this machine."""
    best = pl.best_reading(args)
    table = rows(args, pl.best_episodes)
    ms, extrapolated = best_qhull_ms(args, best)
    header = ["object", "paper_mean_s", "best_mean_s", "best_mean_evaluations",
              "best_median_evaluations", "best_qhull_seconds", "best_qhull_median_seconds",
              "default_mean_s", "default_mean_evaluations", "default_median_evaluations",
              "episodes"]
    out = []
    for b, d in zip(table, default):
        out.append([b["object"], b["paper_mean_s"], b["mean_s"], b["mean_evaluations"],
                    b["median_evaluations"],
                    ms * b["mean_evaluations"] / 1000.0 if ms else None,
                    ms * b["median_evaluations"] / 1000.0 if ms else None,
                    d["mean_s"], d["mean_evaluations"], d["median_evaluations"], b["episodes"]])
    common.write_csv(os.path.join(args.out_dir, "table3_best.csv"), header, out)
    md = ["# Table III under the best-supported reading, beside the default\n",
          "Wall time per episode (our fast evaluator) and evaluations per episode over %d "
          "episodes under the best-supported reading (`%s`, see fidelity.md) and the default. "
          "\"qhull time\" = evaluations x qhull's cost per evaluation under that reading on this "
          "machine (%s ms, fidelity.json%s): what an implementation that runs qhull on every "
          "evaluation, as the paper's did, would take here.\n"
          % (args.episodes, " ".join(best["cli_options"]),
             "%.3f" % ms if ms else "not measured", ", extrapolated" if extrapolated else ""),
          common.markdown_table(
              ["Object", "Paper avg. T (s)", "Best avg. T (s)", "Best evaluations (mean / median)",
               "Best qhull time (s, mean / median)", "Default avg. T (s)",
               "Default evaluations (mean / median)"],
              [[common.DISPLAY_NAMES[r[0]], common.fmt(r[1], 2), common.fmt(r[2], 4),
                "%.0f / %.0f" % (r[3], r[4]),
                "%s / %s" % (common.fmt(r[5], 2), common.fmt(r[6], 2)), common.fmt(r[7], 4),
                "%.0f / %.0f" % (r[8], r[9])] for r in out]),
          "\nThe paper: about 3000 evaluations per episode (Sec. V-A).\n",
          "Settings (best): %s.\n" % pl.settings_summary(args, pl.best_settings(args, "joystick"))]
    common.write_text(os.path.join(args.out_dir, "table3_best.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("table3", write, __doc__)
