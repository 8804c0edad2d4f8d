"""REPORT.md: every table and figure of the paper beside ours, and the paper's claims judged.

Reads the artifacts the other targets wrote into OUT (tables as .md/.csv, figures, calibration),
the cached episodes of the Tables II-IV experiment (for force closure and crossings; it runs only
what is missing) and RESULTS/timings.json (elapsed seconds of each target of the last run).
Tables V (smooth Ipopt baseline) and VI (point clouds) are included from OUT/table5.md and
OUT/table6.md, and the grippers table from OUT/grippers.md, when their targets have written them.
"""

import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

def read_csv(path):
    if not os.path.isfile(path):
        return None
    with open(path) as handle:
        return list(csv.DictReader(handle))


def read_md(args, name, demote=True):
    path = os.path.join(args.out_dir, name)
    if not os.path.isfile(path):
        return None
    with open(path) as handle:
        text = handle.read().strip() + "\n"
    if demote:  # the file's headings become sub-headings of the report
        text = "\n".join("##" + line if line.startswith("# ") or line.startswith("## ")
                         else line for line in text.splitlines()) + "\n"
    return text


def num(row, key):
    value = row.get(key, "")
    return float(value) if value not in ("", None) else float("nan")


def image(args, name, caption):
    if os.path.isfile(os.path.join(args.out_dir, name)):
        return "![%s](%s)\n" % (caption, name)
    return "*(%s not generated: run `./reproduce %s`)*\n" % (name, name.split(".")[0].split("_")[0]
                                                             if not name.startswith("fig_scaling")
                                                             else "fig_scaling")


def crossing_stats(args):
    stats = {}
    for obj in common.OBJECTS:
        records = pl.main_episodes(args, obj)
        has_patches = any("patch_crossings" in r for r in records) and \
            pl.patch_path(pl.mesh_path(args, obj)) is not None

        def col(key):
            return [r.get(key, 0) or 0 for r in records]

        stats[obj] = {
            "episodes": len(records),
            "fc": sum(1 for r in records if r.get("force_closure", r["q"] > 0)) / len(records),
            "min_q": min(r["q"] for r in records),
            "sharp": pl.mean(col("sharp_crossings")),
            "sharp_any": sum(1 for v in col("sharp_crossings") if v > 0) / len(records),
            "sharp_all": pl.mean(col("sharp_crossings_all")),
            "patch": pl.mean(col("patch_crossings")) if has_patches else None,
            "patch_any": (sum(1 for v in col("patch_crossings") if v > 0) / len(records)
                          if has_patches else None),
            "tri": pl.mean([sum(r["triangles_visited"]) for r in records]),
            "tri_all": pl.mean([sum(r.get("triangles_visited_all", r["triangles_visited"]))
                                for r in records]),
        }
    return stats


def timings(args):
    data = common.read_json(pl.timings_path(args), {}) or {}
    rows, total = [], 0.0
    for target in common.TARGETS + sorted(set(data) - set(common.TARGETS)):
        if target in data and target != "report":
            t = data[target]
            total += t["seconds"]
            rows.append([target, "%.1f" % t["seconds"], t.get("episodes_computed", "-"),
                         t.get("episodes_cached", "-"), t.get("finished", "")])
    return rows, total, data


def verdict(ok, partial=False):
    return "**Supported**" if ok else ("**Partly supported**" if partial else "**Not supported**")


def write(args):
    out = args.out_dir
    paper = common.paper_values(args.root)
    chosen = pl.calibration(args)
    settings = pl.main_settings(args, "joystick")
    t2 = read_csv(os.path.join(out, "table2.csv"))
    t3 = read_csv(os.path.join(out, "table3.csv"))
    t4 = read_csv(os.path.join(out, "table4.csv"))
    f7 = read_csv(os.path.join(out, "fig7_summary.csv"))
    fs = read_csv(os.path.join(out, "fig_scaling.csv"))
    cal = common.read_json(os.path.join(out, "calibration.json"))
    stats = crossing_stats(args)
    time_rows, total, _ = timings(args)
    L = common.DISPLAY_NAMES
    md = []
    md.append("# Reproduction report: global grasp planning on triangle meshes\n")
    md.append("Every number below comes from episodes run by `./reproduce` (raw records in "
              "`results/`, cached by setting); the paper's values are typed once in "
              "`analysis/paper_values.json`. Setting of the runs: %s. Calibrated setting from %s.\n"
              % (pl.settings_summary(args, settings), chosen["source"]))
    if args.quick:
        md.append("> **This is a `--quick` smoke run (%d episodes per object): numbers are not "
                  "meaningful.**\n" % args.episodes)

    # Headline
    md.append("## Headline\n")
    if t2 and t3:
        rows = []
        for a, b in zip(t2, t3):
            rows.append([L[a["object"]], "%.4f" % num(a, "paper_mean_q"), "%.4f" % num(a, "mean_q"),
                         "%+.4f" % num(a, "diff_mean_q"),
                         common.pct(num(a, "force_closure_fraction")),
                         "%.2f" % num(b, "paper_mean_s"), "%.4f" % num(b, "mean_s"),
                         "%.0f" % num(b, "mean_evaluations")])
        md.append(common.markdown_table(["Object", "Paper Q", "Ours Q", "Diff.", "Force closure",
                                         "Paper T (s)", "Ours T (s)", "Ours evaluations"], rows))
    md.append("\nTotal time of the pipeline targets in the last run: **%.1f s** (%.1f min; "
              "breakdown at the end).\n" % (total, total / 60))

    # Claims
    md.append("## The paper's claims\n")
    fc_all = all(s["fc"] >= 0.95 for s in stats.values())
    md.append("### (1) Force-closure grasps from a triangle mesh alone\n")
    md.append("%s. Share of episodes whose result is in force closure (Q > 0), from the mesh "
              "file only (no patch, no initial placement):\n"
              % verdict(fc_all, any(s["fc"] > 0.5 for s in stats.values())))
    md.append(common.markdown_table(["Object", "Episodes", "Force closure", "Min Q"],
                                    [[L[o], s["episodes"], common.pct(s["fc"]),
                                      "%.4f" % s["min_q"]] for o, s in stats.items()]))
    md.append("")
    md.append("### (2) Contacts cross between surfaces and across sharp edges\n")
    joy = stats["joystick"]
    crosses = (joy["patch_any"] or 0) > 0 and joy["sharp_any"] > 0
    md.append("%s. Per episode, in the restart that produced the result: accepted moves of a "
              "contact across an edge whose dihedral angle exceeds 30 degrees (sharp), moves "
              "onto a face of another patch of the object's patch file (patch; the joystick's "
              "patches are its 6 box planes, cylinder and sphere), and triangles visited; 'all "
              "restarts' sums the ten restarts.\n" % verdict(crosses, joy["sharp_any"] > 0))
    md.append(common.markdown_table(
        ["Object", "Sharp crossings / episode", "Episodes with one", "Sharp, all restarts",
         "Patch crossings / episode", "Episodes with one", "Triangles (4 contacts)",
         "Triangles, all restarts"],
        [[L[o], "%.2f" % s["sharp"], common.pct(s["sharp_any"]), "%.2f" % s["sharp_all"],
          "%.2f" % s["patch"] if s["patch"] is not None else "-",
          common.pct(s["patch_any"]) if s["patch_any"] is not None else "-",
          "%.2f" % s["tri"], "%.2f" % s["tri_all"]] for o, s in stats.items()]))
    md.append("\nFig. 6 below draws one such joystick episode. Objects without a patch file show "
              "'-' for patch crossings.\n")
    md.append("### (3) Time grows slowly with the number of triangles\n")
    if fs:
        exps = {r["family"]: num(r, "fitted_exponent") for r in fs}
        slow = all(e < 0.25 for e in exps.values() if not math.isnan(e))
        ranges = []
        for fam in ("sphere", "joystick"):
            fr = [r for r in fs if r["family"] == fam]
            if fr:
                ranges.append("%s: %d -> %d triangles (x%.0f), time %.4f -> %.4f s (x%.2f), "
                              "fitted exponent %.3f"
                              % (fam, int(num(fr[0], "triangles")), int(num(fr[-1], "triangles")),
                                 num(fr[-1], "triangles") / num(fr[0], "triangles"),
                                 num(fr[0], "mean_s"), num(fr[-1], "mean_s"),
                                 num(fr[-1], "mean_s") / num(fr[0], "mean_s"), exps[fam]))
        md.append("%s. Planning time per episode against mesh size (time ~ triangles^a, least "
                  "squares in log-log):\n\n%s\n" % (verdict(slow), "\n".join("- " + r for r in ranges)))
        md.append(image(args, "fig_scaling.png", "scaling"))
    else:
        md.append("*(fig_scaling not generated: run `./reproduce fig_scaling`)*\n")
    md.append("### (4) The planner beats the random sampler at equal evaluations\n")
    if f7:
        beats = all(num(r, "gap_at_planner_mean_evaluations") > 0 for r in f7)
        md.append("%s. Mean best-so-far Q (Fig. 7 data) of the planner at the end of its episodes "
                  "and of the sampler after the planner's mean number of evaluations, and at "
                  "5000:\n" % verdict(beats, any(num(r, "gap_at_planner_mean_evaluations") > 0
                                                 for r in f7)))
        md.append(common.markdown_table(
            ["Object", "Planner evaluations (mean)", "Planner Q", "Sampler Q at that count",
             "Gap", "Sampler Q at 5000", "Gap", "Planner episodes above sampler mean"],
            [[L[r["object"]], "%.0f" % num(r, "planner_mean_evaluations"),
              "%.4f" % num(r, "planner_mean_q"),
              "%.4f" % num(r, "sampler_mean_q_at_planner_mean_evaluations"),
              "%+.4f" % num(r, "gap_at_planner_mean_evaluations"),
              "%.4f" % num(r, "sampler_mean_q_at_end"), "%+.4f" % num(r, "gap_vs_sampler_end"),
              "%d / %d" % (int(num(r, "planner_episodes_above_sampler_mean_at_equal_evaluations")),
                           int(num(r, "episodes")))] for r in f7]))
        md.append("")
    else:
        md.append("*(fig7 not generated: run `./reproduce fig7`)*\n")

    # Tables and figures, in the paper's order
    md.append("## Tables and figures\n")
    md.append("### Table I and Fig. 4 (meshes)\n")
    md.append(read_md(args, "table1.md") or "*Table I not generated yet (`./reproduce table1`).*\n")
    fig4 = sorted(f for f in os.listdir(out) if f.startswith("fig4") and f.endswith(".png"))
    md.append("".join("![Fig. 4](%s)\n" % f for f in fig4) or "*Fig. 4 not generated yet.*\n")
    for name in ("table2", "table3", "table4"):
        md.append(read_md(args, name + ".md") or "*%s not generated (`./reproduce %s`).*\n"
                  % (name, name))
        md.append(read_md(args, name + "_best.md") or "")
    md.append("### Fig. 5: Q per episode, joystick and teapot\n")
    md.append("The paper's Fig. 5 shows Q of 100 episodes per object; its means and deviations "
              "are Table II's (dashed line and band). Ours: the same episodes as Table II.\n")
    md.append(image(args, "fig5.png", "Fig. 5"))
    if os.path.isfile(os.path.join(out, "fig5_best.png")):
        md.append("Under the best-supported reading (fidelity.md):\n")
        md.append(image(args, "fig5_best.png", "Fig. 5, best reading"))
    md.append("### Fig. 6: contact paths on the joystick\n")
    md.append(image(args, "fig6.png", "Fig. 6"))
    if os.path.isfile(os.path.join(out, "fig6.html")):
        md.append("The same episode to turn in a browser: [fig6.html](fig6.html) (one file, "
                  "offline: the mesh, the contacts with their normals and friction cones, the "
                  "paths; drag to orbit, w / c / p toggle wireframe, cones, paths).\n")
    md.append((read_md(args, "fig6.md") or "").replace("### Fig. 6: the episode drawn", ""))
    md.append("### Fig. 7: planner vs random sampler\n")
    fig7_paper = paper.get("fig7", {})
    if f7:
        md.append("Paper (Sec. V-A): the planner needed \"around %s\" evaluations on average; "
                  "ours: %s. The paper's curves are not tabulated, so only the shape (red above "
                  "blue, curves overlapping during the first K = 100 random grasps) can be "
                  "compared.\n" % (fig7_paper.get("planner_mean_evaluations", "3000"),
                                  ", ".join("%s %.0f" % (L[r["object"]],
                                                         num(r, "planner_mean_evaluations"))
                                            for r in f7)))
    md.append(image(args, "fig7.png", "Fig. 7"))
    if os.path.isfile(os.path.join(out, "fig7_best.png")):
        md.append("Under the best-supported reading (planner and sampler on its meshes and "
                  "Q convention):\n")
        md.append(image(args, "fig7_best.png", "Fig. 7, best reading"))
    md.append("### Beyond the paper: Table V (smooth Ipopt baseline), Table VI (point clouds), "
              "grippers (a parallel jaw)\n")
    md.append(read_md(args, "table5.md") or "*Table V (patch-restricted smooth baseline on Ipopt) "
              "has not been generated in this run (`./reproduce table5`).*\n")
    if os.path.isfile(os.path.join(out, "fig6b.png")):
        md.append("![Fig. 6b](fig6b.png)\n")
    md.append(read_md(args, "table6.md") or "*Table VI (the planner on point clouds) has not been "
              "generated in this run (`./reproduce table6`).*\n")
    md.append(read_md(args, "grippers.md") or "*The grippers table (plan-jaw beside the 4-finger "
              "planner) has not been generated in this run (`./reproduce grippers`).*\n")

    # Calibration
    md.append("## Calibration (mu, m, torque scaling)\n")
    if cal:
        md.append("Chosen: mu %g, m %d, torque scale %s; RMS of the five mean-Q residuals %.4f "
                  "over %d episodes per setting. The grid, every setting's residuals and the "
                  "sensitivity of Tables II-IV: [calibration.md](calibration.md).\n"
                  % (cal["chosen"]["mu"], cal["chosen"]["cone_edges"],
                     cal["chosen"]["torque_scale"], cal["rms_mean_q"], cal["episodes_per_setting"]))
    else:
        md.append("Not run; the fallback mu 0.5, m 8, max_radius was used.\n")

    md.append(discussion(args, t2, t3, t4, f7, stats))
    md.append(AMBIGUITIES)
    md.append("## Time of the run\n")
    md.append("Elapsed seconds of each target (RESULTS/timings.json; 'computed' episodes were run, "
              "'cached' ones read back). Build and dataset generation are not included.\n")
    md.append(common.markdown_table(["Target", "Seconds", "Episodes computed", "Episodes cached",
                                     "Finished"], time_rows))
    md.append("\nTotal: %.1f s on %d threads.\n" % (total, args.threads))
    common.write_text(os.path.join(out, "REPORT.md"), "\n".join(md))


def discussion(args, t2, t3, t4, f7, stats):
    L = common.DISPLAY_NAMES
    md = ["## Where we differ from the paper, and why we think so\n"]
    if t2:
        worst = max(t2, key=lambda r: abs(num(r, "diff_mean_q")))
        md.append("- **Table II (Q).** Largest mean-Q difference: %s, %+.4f (%+.0f%% of the paper's "
                  "value). mu, m and the torque scaling are not stated in the paper and were "
                  "calibrated on these very means, so agreement on average is by construction; "
                  "what is evidence is the per-object pattern under one shared setting. The meshes "
                  "are regenerated from the paper's description (Table I counts), not the "
                  "authors' files, and Q is sensitive to the exact shape (the teapot most)."
                  % (L[worst["object"]], num(worst, "diff_mean_q"),
                     100 * num(worst, "diff_mean_q") / num(worst, "paper_mean_q")))
        md.append("- **Spread of Q.** Ours std vs paper's: %s."
                  % ", ".join("%s %.4f vs %.4f" % (L[r["object"]], num(r, "std_q"),
                                                    num(r, "paper_std_q")) for r in t2))
    if t3:
        md.append("- **Table III (time).** Ours is %s faster per episode. Three causes, in "
                  "decreasing weight: the exact fast evaluator with pruning instead of a qhull "
                  "hull per grasp (qhull alone costs 3-8 ms per 32-wrench grasp here, design.md), "
                  "compiled and run on a different machine, and the paper's own note that its "
                  "implementation is \"in no-way optimized\". The ratio does not measure the "
                  "algorithm. The paper's large deviations (std up to 1.5x the mean) suggest "
                  "occasional very long restarts (waiting for a random grasp above Thr)."
                  % " / ".join("%s %.0fx" % (L[r["object"]], num(r, "speedup"))
                               for r in t3))
    if t4:
        top = [r for r in t4 if r["contact"] == "4"]
        md.append("- **Table IV (triangles).** The paper's contact 4 explores most because its "
                  "search starts from that finger; ours visits the fingers in a random permutation "
                  "each round, so by index all four are alike, and our per-episode rank 4 (the "
                  "most-explored contact) is the comparable number: %s (paper contact 4 first)."
                  % ", ".join("%s %.2f vs ours %.2f" % (L[r["object"]],
                                                       num(r, "paper_mean"), num(r, "rank_mean"))
                              for r in top))
    if f7:
        md.append("- **Fig. 7 (evaluations).** The paper counts \"around 3000\" evaluations per "
                  "episode; we count every grasp the paper would evaluate, including those our "
                  "pruning proves cannot win (they cost no hull here but would in the paper's "
                  "implementation): %s." % ", ".join(
                      "%s %.0f" % (L[r["object"]], num(r, "planner_mean_evaluations"))
                      for r in f7))
    md.append(fidelity_discussion(args))
    md.append("")
    return "\n".join(md) + "\n"


def fidelity_discussion(args):
    """Which reading of the paper the evidence supports (fidelity.json, table2_best.csv,
    table4_best.csv), how strongly, and what remains unexplained."""
    L = common.DISPLAY_NAMES
    data = common.read_json(os.path.join(args.out_dir, "fidelity.json"))
    if not data:
        return ("- **Which reading?** The identification study has not been run "
                "(`./reproduce fidelity`).")
    readings = data["readings"]
    best = next(x for x in readings if x["cli_options"] == data["best_reading"]["cli_options"])
    fitting = [x for x in readings if x["fits_within_one_sigma"]]
    md = ["- **Which reading of the paper? ([fidelity.md](fidelity.md))** %d readings were fitted "
          "on the cube and the sphere alone (mu free, %d episodes at the fitted mu); %s fit both "
          "within one paper sigma%s. The evidence supports **%s** (%s), mu %g: cube %.3f "
          "(%+.1f sigma), sphere %.3f (%+.1f sigma); `trigrasp plan MESH %s` on %s."
          % (len(readings), best["fit"]["cube"]["episodes"], len(fitting) or "none",
             ": " + ", ".join("%s (chi2 %.2f)" % (x["name"], x["fit_chi2"]) for x in fitting)
             if fitting else "",
             best["name"], best["label"], best["mu"], best["fit"]["cube"]["mean_q"],
             best["fit"]["cube"]["z"], best["fit"]["sphere"]["mean_q"], best["fit"]["sphere"]["z"],
             " ".join(best["cli_options"]), ", ".join("`%s`" % p for p in
                                                     best["meshes"].values()))]
    linf = [x for x in readings if "--metric" in x["cli_options"]
            and x["cli_options"][x["cli_options"].index("--metric") + 1] == "linf"]
    printed = [x for x in readings if "--step-scope" in x["cli_options"]]
    others = [x for x in readings if not x["fits_within_one_sigma"]]
    if others:
        md.append("  Not fitting: %s." % "; ".join(
            "%s cube %+.1f, sphere %+.1f sigma at mu %g" % (x["name"], x["fit"]["cube"]["z"],
                                                              x["fit"]["sphere"]["z"], x["mu"])
            for x in others))
    md.append("  How strongly: the predictions of the other three objects (%d episodes; residuals "
              "in paper sigmas) are %s under it; the rivals that also fit predict %s. qhull costs "
              "%.2f ms per evaluation under it here (paper: %.2f ms), %.1f s per episode at our "
              "mean evaluation count, %.1f s at the median (paper: about 8.5 s for about 3000). "
              "The Minkowski-sum readings cost qhull %s ms per evaluation here, %s times the "
              "paper's, which its Table III rules out; Algorithm 1 as printed needs only %s "
              "evaluations per episode (median), against the paper's about 3000."
              % (best["predictions"]["joystick"]["episodes"],
                 ", ".join("%s %.3f (%+.1f)" % (L[o], best["predictions"][o]["mean_q"],
                                               best["predictions"][o]["z"])
                           for o in ("joystick", "c_shape", "teapot")),
                 "; ".join("%s: %s" % (x["name"], ", ".join(
                     "%+.1f" % x["predictions"][o]["z"] for o in ("joystick", "c_shape", "teapot")))
                     for x in fitting if x is not best) or "nothing (no rival fits)",
                 best["qhull"]["ms_per_evaluation"], best["paper_ms_per_evaluation"],
                 best["qhull_episode_seconds"], best["qhull_median_episode_seconds"],
                 ", ".join("%s %.0f%s" % (x["name"], x["qhull"]["ms_per_evaluation"],
                                          " (extrapolated)" if x["qhull"]["extrapolated"] else "")
                           for x in linf),
                 ", ".join("%.0f" % (1.0 / x["timing_ratio"]) for x in linf),
                 ", ".join("%s %.0f" % (x["name"], pl.mean(
                     [x["fit"][o]["median_evaluations"] for o in ("cube", "sphere")]))
                     for x in printed)))
    rivals = [x for x in fitting if x is not best]
    if rivals:
        md.append("  In short: the cube and the sphere alone do not separate %s from %s (chi2 "
                  "%.2f vs %s); %s. The support for %s is therefore by elimination, and its "
                  "predictions for the reconstructed objects are only as good as the guessed "
                  "native frames (below)."
                  % (best["name"], ", ".join(x["name"] for x in rivals), best["fit_chi2"],
                     ", ".join("%.2f" % x["fit_chi2"] for x in rivals),
                     "timing rules out %s" % ", ".join(x["name"] for x in rivals
                                                       if not x["timing_consistent"])
                     if any(not x["timing_consistent"] for x in rivals)
                     else "no rival is ruled out by timing", best["name"]))
    t2 = read_csv(os.path.join(args.out_dir, "table2_best.csv"))
    if t2:
        md.append("  Table II under it (100 episodes, table2_best.md): %s."
                  % ", ".join("%s %.3f (%+.1f sigma; default %+.1f)" % (
                      L[r["object"]], num(r, "best_mean_q"), num(r, "best_z"), num(r, "default_z"))
                      for r in t2))
    curves = best.get("scale_curves")
    if curves:
        md.append("  What remains unexplained: the reconstructed objects' Q under this reading "
                  "depends on the authors' unknown file size and origin; the paper's means are met "
                  "at file scales %s; the committed native files are one guess among these."
                  % "; ".join("%s %s" % (name, ", ".join("%g" % v for v in c["matching_scales"])
                                         or "none tested")
                              for name, c in curves.items()
                              if c["object"] in ("joystick", "c_shape", "teapot")))
    t4 = read_csv(os.path.join(args.out_dir, "table4_best.csv"))
    if t4:
        verdict = []
        for obj in common.OBJECTS:
            rows = {int(r["contact"]): num(r, "best_mean") for r in t4 if r["object"] == obj}
            verdict.append((obj, rows[4], max(v for k, v in rows.items() if k != 4)))
        above = [o for o, a, b in verdict if a > b]
        md.append("  Table IV with finger 4 first in every round: finger 4's mean is above "
                  "fingers 1-3 on %d of 5 objects (%s); the paper's finger 4 explores about 3x "
                  "the others, ours less (table4_best.md). What makes the first finger the "
                  "explorer is the step schedule: only it walks with S = 0.5, S shrinks with "
                  "each improvement, and most restarts end in their first round by the step; "
                  "under the fixed order 4,1,2,3 finger 1, second in every round, explores more "
                  "than fingers 2 and 3."
                  % (len(above), ", ".join("%s %.2f vs %.2f" % (L[o], a, b)
                                           for o, a, b in verdict)))
    return "\n".join(md)


AMBIGUITIES = """## Paper ambiguities, and the reading taken

- **K**: 90 in Sec. IV, 100 in Sec. V and Fig. 7. We use K = 100 (the experiments' value).
- **Convergence of Algorithm 1**: the pseudo-code sets Converged at the first finger that fails,
  the text says the process "repeats until no further improvements are possible". We run rounds
  over a random permutation of the fingers until a whole round improves nothing
  (`--convergence rounds`); the literal reading is `--convergence literal`.
- **Step update**: S' = S (v - b)/|v| after each improvement of the best value b; S = 0.5 at the
  start of every restart, capped at 0.5.
- **Leaving a triangle**: a candidate outside the current triangle becomes a uniform random point
  in the neighbour across the edge its segment crosses; through a vertex, one of its two edges at
  random; across a boundary edge of an open mesh it is dropped.
- **Eq. 4** omits v1; the contact point is p = v1 + a1 (v2 - v1) + a2 (v3 - v1).
- **mu, m, torque scaling**: not stated; calibrated against Table II (see Calibration).
- **Finger order (Table IV)**: the paper's contact 4 is where its search starts; ours has no
  distinguished finger, so Table IV also gives the per-episode ranking.
- **Time (Table III)**: wall time of planning one episode, mesh loading excluded; episodes run in
  parallel, each on one thread.
- **Standard deviations**: sample (n - 1) deviations over the episodes.
- **Fig. 7 averaging**: a planner episode that has finished keeps its final value in the mean.

"""


if __name__ == "__main__":
    pl.run_target("report", write, __doc__)
