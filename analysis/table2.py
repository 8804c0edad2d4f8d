"""Table II: mean and standard deviation of Q per object over 100 episodes (K 100, R 10, n 4).

Writes OUT/table2.md and OUT/table2.csv: the paper's value, ours and the difference side by side,
with the fraction of episodes that ended in force closure (Q > 0). When fidelity.json names a
best-supported reading, also OUT/table2_best.md|csv: that reading beside the default, in sigmas.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402


def rows(args, episodes_of=pl.main_episodes):
    paper = common.paper_values(args.root)["table2"]["rows"]
    out = []
    for obj in common.OBJECTS:
        records = episodes_of(args, obj)
        q = [r["q"] for r in records]
        fc = sum(1 for r in records if r.get("force_closure", r["q"] > 0)) / len(records)
        p = paper[obj]
        ours_mean, ours_std = pl.mean(q), pl.std(q)
        out.append({"object": obj, "paper_mean_q": p["mean_q"], "paper_std_q": p["std_q"],
                    "mean_q": ours_mean, "std_q": ours_std,
                    "diff_mean_q": ours_mean - p["mean_q"], "diff_std_q": ours_std - p["std_q"],
                    "min_q": min(q), "max_q": max(q), "force_closure": fc,
                    "episodes": len(records)})
    return out


def write(args):
    pl.prefetch(args, pl.main_jobs(args))
    table = rows(args)
    settings = pl.main_settings(args, "joystick")
    header = ["object", "paper_mean_q", "paper_std_q", "mean_q", "std_q", "diff_mean_q",
              "diff_std_q", "min_q", "max_q", "force_closure_fraction", "episodes"]
    common.write_csv(os.path.join(args.out_dir, "table2.csv"), header,
                     [[r["object"], r["paper_mean_q"], r["paper_std_q"], r["mean_q"], r["std_q"],
                       r["diff_mean_q"], r["diff_std_q"], r["min_q"], r["max_q"],
                       r["force_closure"], r["episodes"]] for r in table])
    md = ["# Table II: grasp quality Q per object\n",
          "Mean and sample standard deviation of Q (L1 Ferrari-Canny) of the planner's result over "
          "%d episodes per object. Paper: Table II (100 episodes). Difference = ours - paper.\n"
          % args.episodes,
          common.markdown_table(
              ["Object", "Paper avg. Q", "Ours avg. Q", "Diff.", "Paper std. Q", "Ours std. Q",
               "Diff.", "Force closure"],
              [[common.DISPLAY_NAMES[r["object"]], common.fmt(r["paper_mean_q"]),
                common.fmt(r["mean_q"]), "%+.4f" % r["diff_mean_q"], common.fmt(r["paper_std_q"]),
                common.fmt(r["std_q"]),
                "%+.4f" % r["diff_std_q"], common.pct(r["force_closure"])]
               for r in table]),
          "\nSettings: %s (calibration: %s).\n"
          % (pl.settings_summary(args, settings), pl.calibration(args)["source"])]
    common.write_text(os.path.join(args.out_dir, "table2.md"), "\n".join(md))
    if pl.best_reading(args):
        write_best(args, table)


def write_best(args, default):
    """OUT/table2_best.md|csv: the best-supported reading (fidelity.json) beside the default."""
    best = pl.best_reading(args)
    table = rows(args, pl.best_episodes)
    header = ["object", "paper_mean_q", "paper_std_q", "best_mean_q", "best_std_q", "best_z",
              "default_mean_q", "default_std_q", "default_z", "best_force_closure", "episodes"]
    out = []
    for b, d in zip(table, default):
        out.append([b["object"], b["paper_mean_q"], b["paper_std_q"], b["mean_q"], b["std_q"],
                    b["diff_mean_q"] / b["paper_std_q"], d["mean_q"], d["std_q"],
                    d["diff_mean_q"] / d["paper_std_q"], b["force_closure"], b["episodes"]])
    common.write_csv(os.path.join(args.out_dir, "table2_best.csv"), header, out)
    md = ["# Table II under the best-supported reading, beside the default\n",
          "Mean and sample standard deviation of Q over %d episodes per object under the "
          "reading that the fidelity study supports (`trigrasp plan MESH %s`, meshes %s; "
          "from %s, see fidelity.md), beside the default setting (table2.md). z = (ours - "
          "paper mean) / paper std. The cube and the sphere identified the reading; the other "
          "three are predictions.\n"
          % (args.episodes, " ".join(best["cli_options"]),
             ", ".join("`%s`" % best["meshes"][o] for o in common.OBJECTS), best["source"]),
          common.markdown_table(
              ["Object", "Paper avg. Q", "Best avg. Q", "z", "Default avg. Q", "z",
               "Paper std. Q", "Best std. Q", "Default std. Q", "Force closure (best)"],
              [[common.DISPLAY_NAMES[r[0]], common.fmt(r[1]), common.fmt(r[3]), "%+.1f" % r[5],
                common.fmt(r[6]), "%+.1f" % r[8], common.fmt(r[2]), common.fmt(r[4]),
                common.fmt(r[7]), common.pct(r[9])] for r in out]),
          "\nSettings (best): %s.\n" % pl.settings_summary(args, pl.best_settings(args, "joystick"))]
    common.write_text(os.path.join(args.out_dir, "table2_best.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("table2", write, __doc__)
