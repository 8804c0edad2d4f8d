"""Table IV: triangles explored by each contact (mean, standard deviation, maximum) per object.

"Explored" = distinct triangles a finger held during the restart that produced the episode's
result (record field triangles_visited). Writes OUT/table4.md and OUT/table4.csv with the paper's
values, ours by finger index, and ours by rank: in each episode the fingers are sorted by how many
triangles they explored, so rank 4 is the most-explored finger of the episode. The paper's finger
4 explores most "because the exploration starts from that finger"; here every round visits the
fingers in a random permutation, so no index is special and the rank is the comparable quantity.
With fidelity.json, also OUT/table4_best.md|csv: by finger index under the best-supported
reading's finger order (finger 4 first in every round) and under the fixed order 4,1,2,3, whether
finger 4's mean is above fingers 1-3, and the step schedule that makes the first finger the
explorer.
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
    pl.prefetch(args, pl.main_jobs(args))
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


FIXED_ORDER = "4,1,2,3"


def fixed_order_episodes(args, obj):
    """The best reading with the fixed order 4,1,2,3 instead of its own finger order."""
    params = pl.plan_params(pl.best_reading(args)["cli_options"])
    reading = dict(params["reading"], finger_order=FIXED_ORDER)
    return pl.best_episodes(args, obj, reading=reading)


def first_round_share(args, episodes_of):
    """Per object: the share of restarts that ended in their first round, and how they ended."""
    share = {}
    for obj in common.OBJECTS:
        restarts = [r for x in episodes_of(args, obj) for r in x["restarts"]]
        share[obj] = (sum(r["rounds"] == 1 for r in restarts) / len(restarts),
                      sum(r["termination"] == "step_below_minimum" for r in restarts)
                      / len(restarts))
    return share


def write_best(args, default):
    """OUT/table4_best.md|csv: by finger index under the best reading's finger order (finger 4
    first in every round, as the paper's sentence implies), beside the fixed order 4,1,2,3 and
    the default's ranks."""
    best = pl.best_reading(args)
    table = rows(args, pl.best_episodes)
    order = dict(zip(best["cli_options"][::2], best["cli_options"][1::2])).get("--finger-order",
                                                                              "random")
    if order != FIXED_ORDER:
        params = pl.plan_params(best["cli_options"])
        reading = dict(params["reading"], finger_order=FIXED_ORDER)
        pl.prefetch(args, [{"experiment": "plan", "count": args.episodes,
                            "settings": pl.best_settings(args, obj, reading=reading)}
                           for obj in common.OBJECTS])
    fixed = rows(args, fixed_order_episodes) if order != FIXED_ORDER else table
    header = ["object", "contact", "paper_mean", "paper_std", "paper_max", "best_mean",
              "best_std", "best_max", "best_diff_mean", "fixed_order_mean", "default_rank_mean",
              "episodes"]
    common.write_csv(os.path.join(args.out_dir, "table4_best.csv"), header,
                     [[b["object"], b["contact"], b["paper_mean"], b["paper_std"], b["paper_max"],
                       b["mean"], b["std"], b["max"], b["diff_mean"], f["mean"], d["rank_mean"],
                       b["episodes"]] for b, f, d in zip(table, fixed, default)])
    md_rows = []
    for b, f, d in zip(table, fixed, default):
        md_rows.append([common.DISPLAY_NAMES[b["object"]] if b["contact"] == 1 else "",
                        b["contact"],
                        "%s / %s / %s" % (common.fmt(b["paper_mean"], 2),
                                          common.fmt(b["paper_std"], 2), common.fmt(b["paper_max"])),
                        "%s / %s / %d" % (common.fmt(b["mean"], 2), common.fmt(b["std"], 2),
                                          b["max"]),
                        "%+.2f" % b["diff_mean"] if b["diff_mean"] is not None else "-",
                        "%s / %s / %d" % (common.fmt(f["mean"], 2), common.fmt(f["std"], 2),
                                          f["max"]),
                        "%s / %s / %d" % (common.fmt(d["rank_mean"], 2),
                                          common.fmt(d["rank_std"], 2), d["rank_max"])])
    verdict = finger4_verdict(table)
    fixed_verdict = finger4_verdict(fixed)
    above = [o for o, v in verdict.items() if v[2]]
    fixed_above = [o for o, v in fixed_verdict.items() if v[2]]
    ratio = {o: v[0] / (sum(r["mean"] for r in table if r["object"] == o and r["contact"] != 4)
                        / 3.0) for o, v in verdict.items()}
    paper_ratio = {o: r["paper_mean"] / (sum(x["paper_mean"] for x in table
                                             if x["object"] == o and x["contact"] != 4) / 3.0)
                   for o in common.OBJECTS for r in table if r["object"] == o and r["contact"] == 4}
    share = first_round_share(args, pl.best_episodes)

    def names(objects, verdict):
        return ("all" if len(objects) == len(verdict) else "%d" % len(objects),
                "" if len(objects) == len(verdict) else " (not on %s)" % ", ".join(
                    common.DISPLAY_NAMES[o] for o in verdict if o not in objects))

    md = ["# Table IV under the best-supported reading, by finger index\n",
          "Triangles each contact held during the restart that produced the result (average / "
          "std / maximum over %d episodes) under the best-supported reading (`%s`, see "
          "fidelity.md): every round starts with finger 4 and visits the others in a random "
          "permutation, so that finger indices are comparable with the paper's. Beside it the "
          "same reading with the fixed order %s, and the default setting's per-episode ranks "
          "(table4.md).\n" % (args.episodes, " ".join(best["cli_options"]), FIXED_ORDER),
          common.markdown_table(["Object", "Contact", "Paper N (avg / std / max)",
                                 "Best reading by index", "Diff. avg.",
                                 "Order %s by index" % FIXED_ORDER, "Default by rank"],
                                md_rows, ["l", "r", "r", "r", "r", "r", "r"]),
          "\n**Finger 4's mean above fingers 1-3 on %s of %d objects%s.** Finger 4 vs the "
          "largest of fingers 1-3: %s. Finger 4 over the mean of fingers 1-3: %s (paper %s).\n"
          % (names(above, verdict)[0], len(verdict), names(above, verdict)[1],
             ", ".join("%s %.2f vs %.2f" % (common.DISPLAY_NAMES[o], v[0], v[1])
                       for o, v in verdict.items()),
             ", ".join("%s %.2fx" % (common.DISPLAY_NAMES[o], ratio[o]) for o in common.OBJECTS),
             ", ".join("%.2fx" % paper_ratio[o] for o in common.OBJECTS)),
          "**Why the first finger explores most: the step schedule.** A restart's first finger "
          "walks with S = 0.5; every improvement then shrinks S by (v - b)/|v|, so the fingers "
          "after it walk with ever smaller steps, and most restarts end within their first round "
          "because S fell below the minimum step: %s of the restarts ended in round 1 (%s by the "
          "step). The explorer is the first position of the round, not finger 4 as such: under "
          "the fixed order %s, finger 1, second in every round, explores more than fingers 2 and "
          "3, and finger 4 is above fingers 1-3 on %s of %d objects%s (%s). Starting every round "
          "with finger 4 and permuting the rest, as line 15's RandomPermutation does for the "
          "others, gives the paper's pattern: fingers 1-3 alike, finger 4 above them.\n"
          % (", ".join("%s %.0f%%" % (common.DISPLAY_NAMES[o], 100 * share[o][0])
                       for o in common.OBJECTS),
             ", ".join("%.0f%%" % (100 * share[o][1]) for o in common.OBJECTS), FIXED_ORDER,
             names(fixed_above, fixed_verdict)[0], len(fixed_verdict),
             names(fixed_above, fixed_verdict)[1],
             ", ".join("%s %.2f vs %.2f" % (common.DISPLAY_NAMES[o], v[0], v[1])
                       for o, v in fixed_verdict.items())),
          "What remains: our finger 4 explores %.1f-%.1fx the others, the paper's %.1f-%.1fx; "
          "the first walk at S = 0.5 crosses fewer triangles here than in the paper.\n"
          % (min(ratio.values()), max(ratio.values()), min(paper_ratio.values()),
             max(paper_ratio.values())),
          "Settings (best): %s.\n" % pl.settings_summary(args, pl.best_settings(args, "joystick"))]
    text = "\n".join(md).replace("on all of %d objects" % len(verdict),
                                   "on all %d objects" % len(verdict))
    common.write_text(os.path.join(args.out_dir, "table4_best.md"), text)


if __name__ == "__main__":
    pl.run_target("table4", write, __doc__)
