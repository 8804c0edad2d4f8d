"""Table IV: triangles explored by each contact (mean, standard deviation, maximum) per object.

"Explored" = distinct triangles a finger held during the restart that produced the episode's
result (record field triangles_visited). Writes OUT/table4.md and OUT/table4.csv with the paper's
values, ours by finger index, and ours by rank: in each episode the fingers are sorted by how many
triangles they explored, so rank 4 is the most-explored finger of the episode. The paper's finger
4 explores most "because the exploration starts from that finger"; here every round visits the
fingers in a random permutation, so no index is special and the rank is the comparable quantity.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402


def rows(args):
    paper = common.paper_values(args.root)["table4"]["rows"]
    out = []
    for obj in common.OBJECTS:
        records = pl.main_episodes(args, obj)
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


if __name__ == "__main__":
    pl.run_target("table4", write, __doc__)
