"""Table IV: triangles explored by each contact (mean, standard deviation, maximum) per object.

"Explored" = distinct triangles a finger held during the restart that produced the episode's
result (record field triangles_visited). Writes OUT/table4.md and OUT/table4.csv with the paper's
values, ours by finger index, and ours by rank: in each episode the fingers are sorted by how many
triangles they explored, so rank 4 is the most-explored finger of the episode. The paper's finger
4 explores most "because the exploration starts from that finger"; here every round visits the
fingers in a random permutation, so no index is special and the rank is the comparable quantity.
With fidelity.json, also OUT/table4_best.md|csv: by finger index under the best-supported
reading's fixed finger order (4 first), and whether finger 4's mean is above fingers 1-3.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402


def rows(args, episodes_of=pl.main_episodes):
    paper = common.paper_values(args.root)["table4"]["rows"]
    out = []
    for obj in common.OBJECTS:
        records = episodes_of(args, obj)
        per_finger = [r["triangles_visited"] for r in records]
        fingers = len(per_finger[0])
        ranked = [sorted(v) for v in per_finger]
        for finger in range(fingers):
            values = [v[finger] for v in per_finger]
            rvalues = [v[finger] for v in ranked]
            p = paper[obj][finger] if finger < len(paper[obj]) else {}
            out.append({"object": obj, "contact": finger + 1,
                        "paper_mean": p.get("mean"), "paper_std": p.get("std"),
                        "paper_max": p.get("max"),
                        "mean": pl.mean(values), "std": pl.std(values), "max": max(values),
                        "diff_mean": pl.mean(values) - p["mean"] if p else None,
                        "rank_mean": pl.mean(rvalues), "rank_std": pl.std(rvalues),
                        "rank_max": max(rvalues),
                        "diff_rank_mean": pl.mean(rvalues) - p["mean"] if p else None,
                        "episodes": len(records)})
    return out


def write(args):
    table = rows(args)
    settings = pl.main_settings(args, "joystick")
    header = ["object", "contact", "paper_mean", "paper_std", "paper_max", "mean", "std", "max",
              "diff_mean", "rank_mean", "rank_std", "rank_max", "diff_rank_mean", "episodes"]
    common.write_csv(os.path.join(args.out_dir, "table4.csv"), header,
                     [[r[h] for h in header] for r in table])
    md_rows = []
    for r in table:
        label = common.DISPLAY_NAMES[r["object"]] if r["contact"] == 1 else ""
        md_rows.append([label, r["contact"],
                        "%s / %s / %s" % (common.fmt(r["paper_mean"], 2),
                                          common.fmt(r["paper_std"], 2),
                                          common.fmt(r["paper_max"])),
                        "%s / %s / %d" % (common.fmt(r["mean"], 2), common.fmt(r["std"], 2),
                                          r["max"]),
                        "%+.2f" % r["diff_mean"] if r["diff_mean"] is not None else "-",
                        "%s / %s / %d" % (common.fmt(r["rank_mean"], 2),
                                          common.fmt(r["rank_std"], 2), r["rank_max"]),
                        "%+.2f" % r["diff_rank_mean"] if r["diff_rank_mean"] is not None else "-"])
    md = ["# Table IV: triangles explored by each contact\n",
          "Average / standard deviation / maximum number N of distinct triangles each contact "
          "held during the restart that produced the result, over %d episodes per object. "
          "Paper: Table IV (100 runs). \"By rank\": per episode the four counts sorted ascending, "
          "so rank 4 is the most-explored contact of the episode (the paper's contact 4 is the one "
          "its search starts from; ours visits fingers in a random order each round).\n"
          % args.episodes,
          common.markdown_table(["Object", "Contact", "Paper N (avg / std / max)",
                                 "Ours by index", "Diff. avg.", "Ours by rank", "Diff. avg."],
                                md_rows, ["l", "r", "r", "r", "r", "r", "r"]),
          "\nSettings: %s.\n" % pl.settings_summary(args, settings)]
    common.write_text(os.path.join(args.out_dir, "table4.md"), "\n".join(md))
    if pl.best_reading(args):
        write_best(args, table)


def finger4_verdict(table):
    """Per object: finger 4's mean, the largest mean of the other fingers, and whether 4 is above."""
    verdict = {}
    for obj in common.OBJECTS:
        by_finger = {r["contact"]: r["mean"] for r in table if r["object"] == obj}
        others = max(v for k, v in by_finger.items() if k != 4)
        verdict[obj] = (by_finger[4], others, by_finger[4] > others)
    return verdict


def write_best(args, default):
    """OUT/table4_best.md|csv: by finger index under the best reading's fixed finger order
    (finger 4 first, as the paper's sentence implies), beside the default's ranks."""
    best = pl.best_reading(args)
    table = rows(args, pl.best_episodes)
    header = ["object", "contact", "paper_mean", "paper_std", "paper_max", "best_mean",
              "best_std", "best_max", "best_diff_mean", "default_rank_mean", "episodes"]
    common.write_csv(os.path.join(args.out_dir, "table4_best.csv"), header,
                     [[b["object"], b["contact"], b["paper_mean"], b["paper_std"], b["paper_max"],
                       b["mean"], b["std"], b["max"], b["diff_mean"], d["rank_mean"],
                       b["episodes"]] for b, d in zip(table, default)])
    md_rows = []
    for b, d in zip(table, default):
        md_rows.append([common.DISPLAY_NAMES[b["object"]] if b["contact"] == 1 else "",
                        b["contact"],
                        "%s / %s / %s" % (common.fmt(b["paper_mean"], 2),
                                          common.fmt(b["paper_std"], 2), common.fmt(b["paper_max"])),
                        "%s / %s / %d" % (common.fmt(b["mean"], 2), common.fmt(b["std"], 2),
                                          b["max"]),
                        "%+.2f" % b["diff_mean"] if b["diff_mean"] is not None else "-",
                        "%s / %s / %d" % (common.fmt(d["rank_mean"], 2),
                                          common.fmt(d["rank_std"], 2), d["rank_max"])])
    verdict = finger4_verdict(table)
    above = [o for o, v in verdict.items() if v[2]]
    order = dict(zip(best["cli_options"][::2], best["cli_options"][1::2])).get("--finger-order",
                                                                              "random")
    md = ["# Table IV under the best-supported reading, by finger index\n",
          "Triangles each contact held during the restart that produced the result (average / "
          "std / maximum over %d episodes) under the best-supported reading (`%s`, see "
          "fidelity.md), whose rounds visit the fingers in the fixed order %s, so that finger "
          "indices are comparable with the paper's; beside the default setting's per-episode "
          "ranks (table4.md).\n" % (args.episodes, " ".join(best["cli_options"]), order),
          common.markdown_table(["Object", "Contact", "Paper N (avg / std / max)",
                                 "Best reading by index", "Diff. avg.", "Default by rank"],
                                md_rows, ["l", "r", "r", "r", "r", "r"]),
          "\n**Finger 4's mean above fingers 1-3 on %s of %d objects%s.** Finger 4 vs the "
          "largest of fingers 1-3: %s.\n"
          % ("all" if len(above) == len(verdict) else "%d" % len(above), len(verdict),
             "" if len(above) == len(verdict) else " (not on %s)" % ", ".join(
                 common.DISPLAY_NAMES[o] for o in verdict if o not in above),
             ", ".join("%s %.2f vs %.2f" % (common.DISPLAY_NAMES[o], v[0], v[1])
                       for o, v in verdict.items())),
          "Settings (best): %s.\n" % pl.settings_summary(args, pl.best_settings(args, "joystick"))]
    common.write_text(os.path.join(args.out_dir, "table4_best.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("table4", write, __doc__)
