"""REPORT.md: the paper's claims judged, its tables and figures beside ours, and what goes beyond.

One account in four parts:
1. the paper's four claims, each judged on the evidence of the runs (under the default setting
   and, where it was run, the best-supported reading of the paper);
2. Tables I-IV and Figs. 4-7, each as the paper | the default setting | the best-supported reading
   (fidelity.json's; its tables are OUT/table2_best.csv etc.), then where we differ and why;
3. what goes beyond the paper: Table V (the polish and the smooth Ipopt baseline), Table VI (point
   clouds), grippers, the scaling figure, label_bench and Fig. 6b, included from their .md files;
4. the calibration, the paper's ambiguities and the time of each target.

Every number is computed here from what the other targets wrote into OUT (.csv, .json, .md), the
cached episodes of the Tables II-IV experiment and of the best reading (for force closure and
crossings; it runs only what is missing) and RESULTS/timings.json. Nothing in it names a code
version or a date: the report states the results the files hold.
"""

import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

L = common.DISPLAY_NAMES


def read_csv(path):
    if not os.path.isfile(path):
        return None
    with open(path) as handle:
        return list(csv.DictReader(handle))


def read_md(args, name, demote=True, drop_title=False):
    """OUT/name, its headings one level down (or its title dropped); None when absent."""
    path = os.path.join(args.out_dir, name)
    if not os.path.isfile(path):
        return None
    with open(path) as handle:
        lines = handle.read().strip().splitlines()
    if drop_title and lines and lines[0].startswith("# "):
        lines = lines[1:]
    if demote:  # the file's headings become sub-headings of the report
        lines = ["##" + line if line.startswith("# ") or line.startswith("## ") else line
                 for line in lines]
    return "\n".join(lines).strip() + "\n"


def num(row, key):
    value = row.get(key, "") if row else ""
    return float(value) if value not in ("", None) else float("nan")


def by_object(rows):
    return {r["object"]: r for r in rows} if rows else {}


def image(args, name, caption):
    if os.path.isfile(os.path.join(args.out_dir, name)):
        return "![%s](%s)\n" % (caption, name)
    return "*(%s not generated)*\n" % name


def names(objs):
    return ", ".join(L[o] for o in objs) or "none"


def verdict(ok, partial=False):
    return "**Supported**" if ok else ("**Partly supported**" if partial else "**Not supported**")


def span(values, form="%.2f"):
    """'a-b' of the smallest and the largest value (one value when they agree)."""
    values = [v for v in values if v == v]
    lo, hi = form % min(values), form % max(values)
    return lo if lo == hi else "%s-%s" % (lo, hi)


# ----------------------------------------------------------------------------------------------
# What the episodes show beyond the tables


def crossing_stats(records, has_patches):
    def col(key):
        return [r.get(key, 0) or 0 for r in records]

    n = len(records)
    return {
        "episodes": n,
        "fc": sum(1 for r in records if r.get("force_closure", r["q"] > 0)) / n,
        "min_q": min(r["q"] for r in records),
        "sharp": pl.mean(col("sharp_crossings")),
        "sharp_any": sum(1 for v in col("sharp_crossings") if v > 0) / n,
        "sharp_all": pl.mean(col("sharp_crossings_all")),
        "patch": pl.mean(col("patch_crossings")) if has_patches else None,
        "patch_any": (sum(1 for v in col("patch_crossings") if v > 0) / n
                      if has_patches else None),
        "tri": pl.mean([sum(r["triangles_visited"]) for r in records]),
        "tri_all": pl.mean([sum(r.get("triangles_visited_all", r["triangles_visited"]))
                            for r in records]),
    }


def default_stats(args):
    stats = {}
    for obj in common.OBJECTS:
        records = pl.main_episodes(args, obj)
        has = (pl.patch_path(pl.mesh_path(args, obj)) is not None
               and any("patch_crossings" in r for r in records))
        stats[obj] = crossing_stats(records, has)
    return stats


def best_stats(args, best):
    if best is None:
        return None
    stats = {}
    for obj in common.OBJECTS:
        mesh = os.path.join(args.root, best["meshes"][obj])
        records = pl.best_episodes(args, obj)
        has = pl.patch_path(mesh) is not None and any("patch_crossings" in r for r in records)
        stats[obj] = crossing_stats(records, has)
    return stats


def patch_kinds(args, obj):
    """'6 plane, 1 cylinder, 1 sphere' of the object's patch file ('' without one)."""
    _, labels = pl.load_patches(pl.mesh_path(args, obj))
    if not labels:
        return ""
    kinds = {}
    for label in labels:
        kind = label.split(":")[0]
        kinds[kind] = kinds.get(kind, 0) + 1
    return ", ".join("%d %s" % (n, k) for k, n in kinds.items())


def timings(args):
    data = common.read_json(pl.timings_path(args), {}) or {}
    rows, total, cpu = [], 0.0, 0.0
    for target in common.TARGETS + sorted(set(data) - set(common.TARGETS)):
        if target in data and target != "report":
            t = data[target]
            total += t["seconds"]
            cpu += t.get("cpu_seconds", 0.0)
            rows.append([target, "%.1f" % t["seconds"],
                         "%.1f" % t["cpu_seconds"] if "cpu_seconds" in t else "-",
                         t.get("episodes_computed", "-"), t.get("episodes_cached", "-")])
    return rows, total, cpu


def best_choice(data):
    """fidelity.json's best reading, and the rule that chose it (fidelity.py's choose)."""
    readings = data["readings"]
    best = next(x for x in readings if x["cli_options"] == data["best_reading"]["cli_options"])
    qualified = [x for x in readings if x["fits_within_one_sigma"] and x["timing_consistent"]]
    if qualified:
        rule = ("of the readings that fit and whose qhull cost is within the study's factor of "
                "the paper's, the one with the smallest prediction chi2")
    elif any(x["fits_within_one_sigma"] for x in readings):
        rule = ("no reading both fits and has a qhull cost within the study's factor of the "
                "paper's; of those that fit, the one with the smallest prediction chi2")
    else:
        rule = "no reading fits; the one with the smallest cube/sphere chi2"
    return best, rule


# ----------------------------------------------------------------------------------------------
# The report


def write(args):
    out = args.out_dir
    paper = common.paper_values(args.root)
    chosen = pl.calibration(args)
    settings = pl.main_settings(args, "joystick")
    best = pl.best_reading(args)
    fidelity = common.read_json(os.path.join(out, "fidelity.json"))
    csvs = {name: read_csv(os.path.join(out, name + ".csv")) for name in (
        "table1", "table2", "table2_best", "table3", "table3_best", "table4", "table4_best",
        "fig5", "fig5_best", "fig7_summary", "fig7_best_summary", "fig_scaling")}
    stats = default_stats(args)
    bstats = best_stats(args, best) if csvs["table2_best"] else None
    md = ["# Reproduction report: global grasp planning on triangle meshes\n"]
    md.append(
        "Three columns run through this report: **the paper** (its values typed once in "
        "`analysis/paper_values.json`), **the default setting** (trigrasp's defaults with the "
        "friction, cone and torque scaling that `./reproduce calibrate` fitted to Table II: %s; "
        "calibration from %s) and **the best-supported reading** of the paper (the Q convention "
        "and reading of Algorithm 1 that the fidelity study supports, fidelity.md: %s). Every "
        "number comes from the episodes `./reproduce` ran (raw records in `results/`, cached by "
        "setting).\n"
        % (pl.settings_summary(args, settings), chosen["source"],
           "`trigrasp plan MESH %s` on the files %s" % (
               " ".join(best["cli_options"]),
               ", ".join("`%s`" % p for p in sorted(best["meshes"].values())))
           if best else "not run"))
    if args.quick:
        md.append("> **This is a `--quick` smoke run (%d episodes per object): numbers are not "
                  "meaningful.**\n" % args.episodes)
    md.append(claims(args, csvs, stats, bstats, best))
    md.append(paper_items(args, paper, csvs, best))
    md.append(discussion(args, csvs, fidelity))
    md.append(beyond(args, csvs))
    md.append(calibration_section(args))
    md.append(AMBIGUITIES)
    time_rows, total, cpu = timings(args)
    md.append("## Time of the run\n")
    md.append("Elapsed seconds of each target as last run, and its CPU seconds (user + system, "
              "the target's and its commands'), which other work on the machine inflates less "
              "(RESULTS/timings.json; 'computed' episodes were run, 'cached' ones read back). "
              "Build and dataset generation are not included.\n")
    md.append(common.markdown_table(["Target", "Seconds", "CPU seconds", "Episodes computed",
                                     "Episodes cached"], time_rows))
    md.append("\nTotal: %.1f s (%.1f min), %.1f CPU s, on %d threads.\n"
              % (total, total / 60, cpu, args.threads))
    common.write_text(os.path.join(out, "REPORT.md"), "\n".join(md))


# ----------------------------------------------------------------------------------------------
# 1. The claims


def claims(args, csvs, stats, bstats, best):
    md = ["## The paper's four claims\n"]
    fs, f7, f7b = csvs["fig_scaling"], csvs["fig7_summary"], csvs["fig7_best_summary"]

    # (1)
    fc_all = all(s["fc"] >= 0.95 for s in stats.values())
    fc_best = bstats and all(s["fc"] >= 0.95 for s in bstats.values())
    md.append("### (1) Force-closure grasps from a triangle mesh alone\n")
    md.append("%s. Share of episodes whose grasp is in force closure (Q > 0), planned from the "
              "mesh file alone (no patch, no initial placement), and the smallest Q:\n"
              % verdict(fc_all and (fc_best is None or fc_best),
                        any(s["fc"] > 0.5 for s in stats.values())))
    rows = []
    for o, s in stats.items():
        b = bstats[o] if bstats else None
        rows.append([L[o], s["episodes"], common.pct(s["fc"]), "%.4f" % s["min_q"],
                     common.pct(b["fc"]) if b else "-", "%.4f" % b["min_q"] if b else "-"])
    md.append(common.markdown_table(["Object", "Episodes", "Default: force closure",
                                     "Default: min Q", "Best reading: force closure",
                                     "Best reading: min Q"], rows))
    md.append("")

    # (2)
    joy = stats["joystick"]
    crosses = (joy["patch_any"] or 0) > 0 and joy["sharp_any"] > 0
    md.append("### (2) Contacts cross between surfaces and across sharp edges\n")
    md.append("%s. Per episode, in the restart that produced the grasp: accepted moves of a "
              "contact across an edge whose dihedral angle exceeds %g degrees (sharp), moves onto "
              "a face of another patch of the object's patch file (patch; the joystick's patches: "
              "%s), and triangles visited by the four contacts; 'all restarts' sums the %d "
              "restarts. The best reading's files have no patch files ('-').\n"
              % (verdict(crosses, joy["sharp_any"] > 0), common.SHARP_ANGLE_DEG,
                 patch_kinds(args, "joystick") or "none", pl.PAPER_R))
    rows = []
    for o, s in stats.items():
        b = bstats[o] if bstats else None
        rows.append([L[o], "%.2f (%s)" % (s["sharp"], common.pct(s["sharp_any"])),
                     "%.2f" % s["sharp_all"],
                     "%.2f (%s)" % (s["patch"], common.pct(s["patch_any"]))
                     if s["patch"] is not None else "-",
                     "%.2f / %.2f" % (s["tri"], s["tri_all"]),
                     "%.2f (%s)" % (b["sharp"], common.pct(b["sharp_any"])) if b else "-",
                     "%.2f / %.2f" % (b["tri"], b["tri_all"]) if b else "-"])
    md.append(common.markdown_table(
        ["Object", "Default: sharp crossings / episode (episodes with one)",
         "Default: sharp, all restarts", "Default: patch crossings / episode (episodes with one)",
         "Default: triangles (all restarts)", "Best reading: sharp crossings (episodes with one)",
         "Best reading: triangles (all restarts)"], rows))
    md.append("\nFig. 6 below draws one such joystick episode.\n")

    # (3)
    md.append("### (3) Time grows slowly with the number of triangles\n")
    if fs:
        exps = {r["family"]: num(r, "fitted_exponent") for r in fs}
        slow = all(e < 0.25 for e in exps.values() if not math.isnan(e))
        lines = []
        for fam in sorted(exps):
            fr = [r for r in fs if r["family"] == fam]
            lines.append("- %s: %d -> %d triangles (x%.0f), mean time %.4f -> %.4f s (x%.2f), "
                         "fitted exponent %.3f"
                         % (fam, int(num(fr[0], "triangles")), int(num(fr[-1], "triangles")),
                            num(fr[-1], "triangles") / num(fr[0], "triangles"),
                            num(fr[0], "mean_s"), num(fr[-1], "mean_s"),
                            num(fr[-1], "mean_s") / num(fr[0], "mean_s"), exps[fam]))
        md.append("%s (default setting). Planning time per episode against mesh size, time ~ "
                  "triangles^a fitted by least squares in log-log (fig_scaling, under Beyond the "
                  "paper):\n\n%s\n" % (verdict(slow), "\n".join(lines)))
    else:
        md.append("*(fig_scaling not generated: run `./reproduce fig_scaling`)*\n")

    # (4)
    md.append("### (4) The planner beats the random sampler at equal evaluations\n")
    if f7:
        both = [("default", r) for r in f7] + [("best reading", r) for r in f7b or []]
        matched = lambda r: num(r, "planner_mean_q") - num(r, "sampler_mean_q_matched_per_episode")
        at_mean = lambda r: num(r, "gap_at_planner_mean_evaluations")
        ok = all(matched(r) > 0 and at_mean(r) > 0 for _, r in both)
        medians = {"default": by_object(csvs["table3"]), "best reading": {
            o: {"median_evaluations": r["best_median_evaluations"]}
            for o, r in by_object(csvs["table3_best"]).items()}}
        behind = ["%s (%s: mean %.0f, median %.0f evaluations)"
                  % (L[r["object"]], name, num(r, "planner_mean_evaluations"),
                     num(medians[name].get(r["object"]), "median_evaluations"))
                  for name, r in both if at_mean(r) <= 0]
        md.append("%s. Fig. 7's data: the planner's mean Q at the end of its episodes against the "
                  "sampler's mean best-so-far Q, matched per episode (each planner episode "
                  "against the sampler after as many evaluations as that episode made) and after "
                  "the planner's mean evaluation count%s.\n"
                  % (verdict(ok, any(matched(r) > 0 for _, r in both)),
                     "; at the mean count the sampler is level or ahead on %s, a mean that a few "
                     "very long episodes make far larger than the median" % ", ".join(behind)
                     if behind else ""))
        md.append(common.markdown_table(
            ["Object", "Setting", "Planner evaluations (mean)", "Planner Q",
             "Sampler Q matched per episode", "Sampler Q at the mean count",
             "Planner episodes above the sampler at their count"],
            [[L[r["object"]], name, "%.0f" % num(r, "planner_mean_evaluations"),
              "%.4f" % num(r, "planner_mean_q"),
              "%.4f (%+.4f)" % (num(r, "sampler_mean_q_matched_per_episode"), matched(r)),
              "%.4f (%+.4f)" % (num(r, "sampler_mean_q_at_planner_mean_evaluations"), at_mean(r)),
              "%d / %d" % (int(num(r, "planner_episodes_above_sampler_mean_at_equal_evaluations")),
                           int(num(r, "episodes")))] for name, r in both]))
        md.append("")
    else:
        md.append("*(fig7 not generated: run `./reproduce fig7`)*\n")
    return "\n".join(md)


# ----------------------------------------------------------------------------------------------
# 2. Tables I-IV and Figs. 4-7


def paper_items(args, paper, csvs, best):
    md = ["## Tables I-IV and Figs. 4-7: the paper, the default, the best-supported reading\n",
          "Each item in three columns; the full tables are table*.md (default) and "
          "table*_best.md (best-supported reading).\n"]
    md.append(table1_item(args, paper, csvs, best))
    md.append(fig4_item(args))
    md.append(table2_item(csvs))
    md.append(table3_item(csvs, paper))
    md.append(table4_item(csvs))
    md.append(fig5_item(args, csvs))
    md.append(fig6_item(args))
    md.append(fig7_item(args, paper, csvs))
    return "\n".join(md)


def native_frames(args):
    return common.read_json(os.path.join(args.root, "datasets", "meshes", "native",
                                         "native_frames.json"), {}) or {}


def table1_item(args, paper, csvs, best):
    md = ["### Table I: triangles in the meshes\n"]
    t1 = csvs["table1"]
    if not t1:
        return md[0] + "*Table I not generated (`./reproduce table1`).*\n"
    frames = {v["file"]: v for v in native_frames(args).values()}
    rows = []
    for obj, r in zip(common.OBJECTS, t1):
        cell = "-"
        if best:
            path = best["meshes"][obj]
            _, faces = common.read_off(os.path.join(args.root, path))
            frame = frames.get(path)
            cell = "%d (`%s`%s)" % (len(faces), os.path.basename(path),
                                    ", x%g" % frame["scale"] if frame else "")
        rows.append([L[obj], paper["table1"]["triangles"][obj],
                     "%s (%s, closed %s, %s sharp edges)" % (r["triangles"], r["match"] == "yes"
                                                             and "matches" or "differs",
                                                             r["closed"], r["sharp_edges"]),
                     cell])
    md.append(common.markdown_table(["Object", "Paper", "Default mesh (datasets/meshes)",
                                     "Best reading's file (scale of the default mesh)"], rows))
    md.append("\nThe meshes are built from the paper's description (`build_meshes`), not the "
              "authors' files; the best reading's files are the same triangles scaled and moved "
              "into a guessed native frame (datasets/meshes/native/native_frames.json). Details: "
              "table1.md.\n")
    return "\n".join(md)


def fig4_item(args):
    fig4 = sorted(f for f in os.listdir(args.out_dir)
                  if f.startswith("fig4") and f.endswith(".png"))
    return ("### Fig. 4: the objects\n\nPaper: renderings of the joystick, the C shape and the "
            "teapot. Default: below. Best reading: the same triangles in other frames, so the "
            "same pictures.\n\n" + ("".join("![Fig. 4](%s)\n" % f for f in fig4)
                                     or "*Fig. 4 not generated.*\n"))


def table2_item(csvs):
    md = ["### Table II: grasp quality Q\n"]
    t2, t2b = csvs["table2"], by_object(csvs["table2_best"])
    if not t2:
        return md[0] + "*Table II not generated (`./reproduce table2`).*\n"
    rows = []
    for r in t2:
        b = t2b.get(r["object"])
        z = (num(r, "mean_q") - num(r, "paper_mean_q")) / num(r, "paper_std_q")
        rows.append([L[r["object"]], "%.4f ± %.4f" % (num(r, "paper_mean_q"),
                                                      num(r, "paper_std_q")),
                     "%.4f ± %.4f (%+.1f)" % (num(r, "mean_q"), num(r, "std_q"), z),
                     "%.4f ± %.4f (%+.1f)" % (num(b, "best_mean_q"), num(b, "best_std_q"),
                                              num(b, "best_z")) if b else "-"])
    md.append("Mean ± sample standard deviation of Q over %d episodes per object; in brackets "
              "z = (ours - paper mean) / paper std. Under the best reading the cube and the "
              "sphere identified the reading (and its mu); the other three are predictions.\n"
              % int(num(t2[0], "episodes")))
    md.append(common.markdown_table(["Object", "Paper", "Default", "Best reading"], rows))
    md.append("")
    return "\n".join(md)


def table3_item(csvs, paper):
    md = ["### Table III: planning time per episode\n"]
    t3, t3b = csvs["table3"], by_object(csvs["table3_best"])
    if not t3:
        return md[0] + "*Table III not generated (`./reproduce table3`).*\n"
    rows = []
    for r in t3:
        b = t3b.get(r["object"])
        rows.append([L[r["object"]], "%.2f ± %.2f" % (num(r, "paper_mean_s"),
                                                      num(r, "paper_std_s")),
                     "%.4f (median %.4f); %.0f / %.0f evaluations"
                     % (num(r, "mean_s"), num(r, "median_s"), num(r, "mean_evaluations"),
                        num(r, "median_evaluations")),
                     "%.4f; %.0f / %.0f evaluations; with qhull %.1f / %.1f s"
                     % (num(b, "best_mean_s"), num(b, "best_mean_evaluations"),
                        num(b, "best_median_evaluations"), num(b, "best_qhull_seconds"),
                        num(b, "best_qhull_median_seconds")) if b else "-"])
    md.append("Seconds per episode (mesh loading excluded); evaluations per episode as mean / "
              "median. The paper reports seconds only, and about %d evaluations per episode "
              "(Sec. V-A). Ours run the exact fast evaluator with pruning, one thread per "
              "episode; \"with qhull\" is the best reading's evaluations times qhull's cost per "
              "evaluation on this machine (fidelity.json), mean / median: what an implementation "
              "that builds a hull per grasp, as the paper's did, would take here.\n"
              % paper["fig7"]["planner_mean_evaluations"])
    md.append(common.markdown_table(["Object", "Paper (s)", "Default (s)", "Best reading (s)"],
                                    rows))
    md.append("")
    return "\n".join(md)


def table4_item(csvs):
    md = ["### Table IV: triangles explored by each contact\n"]
    t4, t4b = csvs["table4"], csvs["table4_best"]
    if not t4:
        return md[0] + "*Table IV not generated (`./reproduce table4`).*\n"
    best = {(r["object"], r["contact"]): r for r in t4b or []}
    rows = []
    for r in t4:
        b = best.get((r["object"], r["contact"]))
        rows.append([L[r["object"]] if r["contact"] == "1" else "", r["contact"],
                     "%.2f / %.2f / %d" % (num(r, "paper_mean"), num(r, "paper_std"),
                                           num(r, "paper_max")),
                     "%.2f" % num(r, "mean"), "%.2f" % num(r, "rank_mean"),
                     "%.2f / %.2f / %d" % (num(b, "best_mean"), num(b, "best_std"),
                                           num(b, "best_max")) if b else "-"])
    md.append("Distinct triangles each contact held in the restart that produced the grasp "
              "(average / std / maximum over the episodes). The default visits the fingers in a "
              "random permutation each round, so its contacts are alike by index; its \"by rank\" "
              "sorts each episode's four counts (rank 4: the most-explored contact). The best "
              "reading starts every round with finger 4 (`--finger-order 4`), as the paper's "
              "search starts from it.\n")
    md.append(common.markdown_table(["Object", "Contact", "Paper", "Default by index",
                                     "Default by rank", "Best reading by index"], rows))
    md.append("")
    return "\n".join(md)


def fig5_item(args, csvs):
    md = ["### Fig. 5: Q of every episode, joystick and teapot\n"]
    parts = []
    for name, rows in (("default", csvs["fig5"]), ("best reading", csvs["fig5_best"])):
        if rows:
            cells = []
            for obj in ("joystick", "teapot"):
                q = [float(r["q_" + obj]) for r in rows]
                cells.append("%s %.4f-%.4f" % (L[obj], min(q), max(q)))
            parts.append("%s %s" % (name, ", ".join(cells)))
    md.append("Paper: Q of its 100 episodes per object, with Table II's means and deviations. "
              "Ours: the episodes of Table II, the paper's mean and band dashed. Range of Q: %s.\n"
              % "; ".join(parts))
    md.append("| Default | Best reading |\n| :---: | :---: |\n| %s | %s |\n"
              % (image(args, "fig5.png", "Fig. 5").strip(),
                 image(args, "fig5_best.png", "Fig. 5, best reading").strip()))
    return "\n".join(md)


def fig6_item(args):
    md = ["### Fig. 6: contact paths on the joystick\n",
          "Paper: one episode's contact paths on the joystick. Default: below (the best reading "
          "is not drawn; Fig. 6b, under Beyond the paper, draws the smooth baseline's).\n"]
    md.append(image(args, "fig6.png", "Fig. 6"))
    if os.path.isfile(os.path.join(args.out_dir, "fig6.html")):
        md.append("The same episode to turn in a browser: [fig6.html](fig6.html) (one offline "
                  "file: the mesh, the contacts with their normals and friction cones, the paths; "
                  "drag to orbit, w / c / p toggle wireframe, cones, paths).\n")
    md.append(read_md(args, "fig6.md", drop_title=True) or "")
    return "\n".join(md)


def fig7_item(args, paper, csvs):
    md = ["### Fig. 7: planner vs random sampler\n"]
    f7, f7b = by_object(csvs["fig7_summary"]), by_object(csvs["fig7_best_summary"])
    if f7:
        rows = []
        for obj in f7:
            cells = [L[obj], "about %d evaluations; red above blue"
                     % paper["fig7"]["planner_mean_evaluations"]]
            for r in (f7[obj], f7b.get(obj)):
                cells.append("%.0f evaluations; planner %.4f, sampler %.4f / %.4f"
                             % (num(r, "planner_mean_evaluations"), num(r, "planner_mean_q"),
                                num(r, "sampler_mean_q_matched_per_episode"),
                                num(r, "sampler_mean_q_at_planner_mean_evaluations"))
                             if r else "-")
            rows.append(cells)
        md.append("Mean best-so-far Q against evaluations over %d episodes. Cells: the planner's "
                  "mean evaluation count; its mean Q, and the sampler's matched per episode / at "
                  "the planner's mean count (claim 4). The paper's curves are not tabulated: only "
                  "their shape compares.\n"
                  % int(num(next(iter(f7.values())), "episodes")))
        md.append(common.markdown_table(["Object", "Paper", "Default", "Best reading"], rows))
        md.append("")
    md.append("| Default | Best reading |\n| :---: | :---: |\n| %s | %s |\n"
              % (image(args, "fig7.png", "Fig. 7").strip(),
                 image(args, "fig7_best.png", "Fig. 7, best reading").strip()))
    return "\n".join(md)


# ----------------------------------------------------------------------------------------------
# Where we differ


def discussion(args, csvs, fidelity):
    md = ["## Where we differ from the paper, and why we think so\n"]
    t2, t2b = csvs["table2"], csvs["table2_best"]
    t3, t3b = csvs["table3"], csvs["table3_best"]
    t4, t4b = csvs["table4"], csvs["table4_best"]
    f7 = csvs["fig7_summary"]
    cal = common.read_json(os.path.join(args.out_dir, "calibration.json"))
    if t2:
        worst = max(t2, key=lambda r: abs(num(r, "diff_mean_q")))
        md.append("- **Table II (Q), default.** mu, m and the torque scaling are not in the paper "
                  "and were fitted to these five means%s, so agreement on average is by "
                  "construction; the per-object pattern under one shared setting is the "
                  "evidence. Largest difference: %s, %+.4f (%+.0f%% of the paper's value). The "
                  "meshes are built from the paper's description, not the authors' files, and Q "
                  "depends on the exact shape. Standard deviations, ours vs the paper's: %s."
                  % (" (RMS residual %.4f)" % cal["rms_mean_q"] if cal else "",
                     L[worst["object"]], num(worst, "diff_mean_q"),
                     100 * num(worst, "diff_mean_q") / num(worst, "paper_mean_q"),
                     ", ".join("%s %.4f vs %.4f" % (L[r["object"]], num(r, "std_q"),
                                                     num(r, "paper_std_q")) for r in t2)))
    if t2b:
        fitted = [r for r in t2b if r["object"] in ("cube", "sphere")]
        predicted = [r for r in t2b if r["object"] not in ("cube", "sphere")]
        md.append("- **Table II, best reading.** On the cube and the sphere, which identified it, "
                  "z %s; on the three reconstructed objects, predictions, z %s: %s."
                  % (", ".join("%s %+.1f" % (L[r["object"]], num(r, "best_z")) for r in fitted),
                     ", ".join("%s %+.1f" % (L[r["object"]], num(r, "best_z")) for r in predicted),
                     "more than one sigma above the paper on %s"
                     % names([r["object"] for r in predicted if num(r, "best_z") > 1])
                     if any(num(r, "best_z") > 1 for r in predicted)
                     else "within about one sigma"))
    if t3:
        qhull = ""
        if fidelity:
            l1 = [x for x in fidelity["readings"] if x["qhull"]["hull_points"] == 32
                  and "per_object" in x["qhull"]]
            if l1:
                per = [v for x in l1 for v in x["qhull"]["per_object"].values()]
                qhull = (" (qhull costs %s ms per grasp of 32 wrenches on this machine, "
                         "fidelity.md)" % span(per, "%.1f"))
        md.append("- **Table III (time).** The default is %s times faster per episode (paper's "
                  "mean over ours). Causes: the exact fast evaluator with pruning instead of a "
                  "qhull hull per grasp%s, another machine, and an implementation the paper "
                  "calls \"in no-way optimized\"; the ratio does not measure the algorithm. Times "
                  "are heavy-tailed in both (the paper's standard deviation up to %.1f times its "
                  "mean; our median %s s, mean %s s): a restart draws until a random grasp beats "
                  "Thr, and %s of our evaluations are such draws."
                  % (" / ".join("%s %.0f" % (L[r["object"]], num(r, "speedup")) for r in t3),
                     qhull, max(num(r, "paper_std_s") / num(r, "paper_mean_s") for r in t3),
                     span([num(r, "median_s") for r in t3], "%.3f"),
                     span([num(r, "mean_s") for r in t3], "%.3f"),
                     span([100 * num(r, "draw_share") for r in t3], "%.0f%%")))
    if t3b and fidelity:
        best, _ = best_choice(fidelity)
        md.append("- **Table III, best reading.** Were every evaluation a qhull hull, as in the "
                  "paper, an episode would take %s s here at the median evaluation count (paper: "
                  "%s s): qhull costs %.2f ms per evaluation here under this reading, the paper's "
                  "timing implies %.2f ms."
                  % (span([num(r, "best_qhull_median_seconds") for r in t3b], "%.1f"),
                     span([num(r, "paper_mean_s") for r in t3b], "%.1f"),
                     best["qhull"]["ms_per_evaluation"], best["paper_ms_per_evaluation"]))
    if t4 and t4b:
        idx = {}
        for r in t4:
            idx.setdefault(r["object"], []).append(num(r, "mean"))
        top = [r for r in t4 if r["contact"] == "4"]
        verdicts = []
        for obj in common.OBJECTS:
            rows = {int(r["contact"]): num(r, "best_mean") for r in t4b if r["object"] == obj}
            others = [v for k, v in rows.items() if k != 4]
            paper_rows = [r for r in t4 if r["object"] == obj]
            paper_ratio = (num(paper_rows[3], "paper_mean")
                           / pl.mean([num(x, "paper_mean") for x in paper_rows[:3]]))
            verdicts.append((obj, rows[4], max(others), rows[4] / pl.mean(others), paper_ratio))
        above = [o for o, a, b, _, _ in verdicts if a > b]
        md.append("- **Table IV (triangles).** The paper's contact 4 explores most because its "
                  "search starts from that finger. The default visits the fingers in a random "
                  "permutation each round, so by index the four are alike (finger 4's mean %s, "
                  "fingers 1-3 %s) and the per-episode rank 4 is the comparable number: %s. "
                  "Under the best-supported reading finger 4 starts every round "
                  "(`--finger-order 4`), which is why finger 4 explores most there: its mean is "
                  "above fingers 1-3 on %d of %d objects (%s), %s times the mean of the others "
                  "(paper %s): the first finger of a round walks with the largest step, which "
                  "shrinks with each improvement (table4_best.md)."
                  % (span([v[3] for v in idx.values()]),
                     span([x for v in idx.values() for x in v[:3]]),
                     ", ".join("%s %.2f vs ours %.2f" % (L[r["object"]], num(r, "paper_mean"),
                                                        num(r, "rank_mean")) for r in top),
                     len(above), len(verdicts), names(above),
                     span([v[3] for v in verdicts], "%.1f"), span([v[4] for v in verdicts],
                                                                 "%.1f")))
    if f7 and t3:
        t3o = by_object(t3)
        md.append("- **Evaluations per episode (Fig. 7).** The paper: about 3000. Ours count every "
                  "grasp the paper's planner would evaluate, those our pruning settles without a "
                  "hull included: mean %s, median %s. The mean is the heavy tail's (Table III)."
                  % (", ".join("%s %.0f" % (L[r["object"]], num(r, "planner_mean_evaluations"))
                               for r in f7),
                     ", ".join("%s %.0f" % (L[r["object"]],
                                            num(t3o[r["object"]], "median_evaluations"))
                               for r in f7)))
    md.append(fidelity_discussion(args, fidelity))
    md.append("")
    return "\n".join(md) + "\n"


def fidelity_discussion(args, data):
    """Which reading of the paper the evidence supports (fidelity.json), how strongly, and what
    remains unexplained."""
    if not data:
        return ("- **Which reading?** The identification study has not been run "
                "(`./reproduce fidelity`).")
    readings = data["readings"]
    best, rule = best_choice(data)
    fitting = [x for x in readings if x["fits_within_one_sigma"]]
    timed = [x for x in readings if x["timing_consistent"]]
    md = ["- **Which reading of the paper? ([fidelity.md](fidelity.md))** %d readings were "
          "fitted on the cube and the sphere alone (mu free, %d episodes at the fitted mu). %s "
          "fit both within one paper sigma; %s have a qhull cost per evaluation within the "
          "study's factor of the paper's. The choice, %s: **%s** (%s), mu %g: cube %.3f (%+.1f "
          "sigma), sphere %.3f (%+.1f sigma), prediction chi2 %.1f (%s)."
          % (len(readings), best["fit"]["cube"]["episodes"],
             ", ".join("%s (chi2 %.2f)" % (x["name"], x["fit_chi2"]) for x in fitting) or "None",
             ", ".join(x["name"] for x in timed) or "none", rule, best["name"], best["label"],
             best["mu"], best["fit"]["cube"]["mean_q"], best["fit"]["cube"]["z"],
             best["fit"]["sphere"]["mean_q"], best["fit"]["sphere"]["z"],
             best["prediction_chi2"],
             "; ".join("%s %.1f" % (x["name"], x["prediction_chi2"]) for x in fitting
                       if x is not best) or "no rival fits")]
    md.append("  How strongly: its qhull cost is %.2f ms per evaluation here, %.1f times the "
              "paper's %.2f ms (%s); the rivals that fit cost %s times the paper's. Its "
              "predictions of the other three objects (%d episodes, in paper sigmas): %s; the "
              "rivals': %s."
              % (best["qhull"]["ms_per_evaluation"], 1.0 / best["timing_ratio"],
                 best["paper_ms_per_evaluation"],
                 "within the study's factor" if best["timing_consistent"] else
                 "beyond the study's factor, though by far the nearest of the readings that fit",
                 ", ".join("%s %.0f" % (x["name"], 1.0 / x["timing_ratio"]) for x in fitting
                           if x is not best) or "-",
                 best["predictions"]["joystick"]["episodes"],
                 ", ".join("%s %+.1f" % (L[o], best["predictions"][o]["z"])
                           for o in ("joystick", "c_shape", "teapot")),
                 "; ".join("%s %s" % (x["name"], ", ".join(
                     "%+.1f" % x["predictions"][o]["z"] for o in ("joystick", "c_shape",
                                                                  "teapot")))
                     for x in fitting if x is not best) or "none"))
    printed = [x for x in readings if "--step-scope" in x["cli_options"]]
    if printed:
        md.append("  Algorithm 1 as printed (S and Best per episode, restarts continue) needs a "
                  "median of %s evaluations per episode on the cube and the sphere, against the "
                  "paper's about 3000."
                  % ", ".join("%.0f (%s)" % (pl.mean([x["fit"][o]["median_evaluations"]
                                                      for o in ("cube", "sphere")]), x["name"])
                              for x in printed))
    curves = best.get("scale_curves")
    if curves:
        md.append("  What remains unexplained: under this reading the reconstructed objects' Q "
                  "depends on the authors' unknown file size and origin; the paper's means are "
                  "met at file scales %s (1: the files used here)."
                  % "; ".join("%s %s" % (name, ", ".join("%g" % v for v in c["matching_scales"])
                                         or "none tested")
                              for name, c in curves.items()
                              if c["object"] in ("joystick", "c_shape", "teapot")))
    return "\n".join(md)


# ----------------------------------------------------------------------------------------------
# 3. Beyond the paper


def beyond(args, csvs):
    md = ["## Beyond the paper\n"]
    md.append(read_md(args, "table5.md") or "*Table V (the polish and the patch-restricted smooth "
              "baseline on Ipopt) not generated (`./reproduce table5`).*\n")
    if os.path.isfile(os.path.join(args.out_dir, "fig6b.png")):
        md.append("### Fig. 6b: the smooth baseline's paths on the joystick\n")
        md.append(image(args, "fig6b.png", "Fig. 6b"))
    md.append(read_md(args, "table6.md") or "*Table VI (the planner on point clouds) not "
              "generated (`./reproduce table6`).*\n")
    md.append(read_md(args, "grippers.md") or "*The grippers table (plan-jaw beside the 4-finger "
              "planner) not generated (`./reproduce grippers`).*\n")
    md.append(read_md(args, "physics.md") or "*The physics table (does Q predict what holds in "
              "MuJoCo?) not generated (`./reproduce physics`).*\n")
    fs = csvs["fig_scaling"]
    md.append("### Scaling: episode time against mesh size\n")
    if fs:
        md.append("Default setting, %s episodes per mesh (claim 3 above).\n"
                  % span([num(r, "episodes") for r in fs], "%.0f"))
        md.append(common.markdown_table(
            ["Family", "Triangles", "Mean s", "Median s", "Mean evaluations", "us / evaluation",
             "Mean Q"],
            [[r["family"], r["triangles"], "%.4f" % num(r, "mean_s"), "%.4f" % num(r, "median_s"),
              "%.0f" % num(r, "mean_evaluations"), "%.1f" % num(r, "mean_us_per_evaluation"),
              "%.4f" % num(r, "mean_q")] for r in fs]))
        md.append("")
    md.append(image(args, "fig_scaling.png", "scaling"))
    md.append(read_md(args, "label_bench.md") or "*label_bench (`trigrasp label` on CGAL's demo "
              "meshes) not generated (`./reproduce label_bench`).*\n")
    return "\n".join(md)


def calibration_section(args):
    cal = common.read_json(os.path.join(args.out_dir, "calibration.json"))
    md = ["## Calibration (mu, m, torque scaling)\n"]
    if cal:
        se = cal.get("rms_mean_q_se")
        md.append("Chosen by a coarse-to-fine search: mu %g, m %d, torque scale %s; RMS of the "
                  "five mean-Q residuals %.4f%s over %d episodes per object. The search, every "
                  "setting's residuals, their uncertainty and the sensitivity of Tables II-IV: "
                  "[calibration.md](calibration.md).\n"
                  % (cal["chosen"]["mu"], cal["chosen"]["cone_edges"],
                     cal["chosen"]["torque_scale"], cal["rms_mean_q"],
                     " ± %.4f" % se if se is not None else "", cal["episodes_per_setting"]))
    else:
        md.append("Not run; the fallback mu %g, m %d, %s was used.\n"
                  % (pl.FALLBACK_CALIBRATION["mu"], pl.FALLBACK_CALIBRATION["cone_edges"],
                     pl.FALLBACK_CALIBRATION["torque_scale"]))
    return "\n".join(md)


AMBIGUITIES = """## Paper ambiguities, and the reading taken

The choices below are defined in docs/design.md ("Algorithm 1 and the paper's ambiguities"); each one that can
change results is a `trigrasp plan` option, and the fidelity study tries the alternatives.

- **K**: 90 in Sec. IV, 100 in Sec. V and Fig. 7. We use K = 100 (the experiments' value).
- **Convergence of Algorithm 1**: the pseudo-code sets Converged at the first finger that fails,
  the text says the process "repeats until no further improvements are possible". We run rounds
  until a whole round improves nothing (`--convergence rounds`); the literal reading is
  `--convergence literal`.
- **Finger order**: by default each round visits the fingers in a random permutation
  (`--finger-order random`), so no finger is distinguished and Table IV also ranks the contacts
  per episode; `--finger-order 4` starts every round with finger 4, the paper's first finger
  (the best-supported reading).
- **Step update**: S' = S (v - b)/|v| after each improvement of the best value b; S = 0.5 at the
  start of every restart (`--step-scope restart`; Algorithm 1 as printed keeps S and Best over
  the episode, `--step-scope episode --restart-start continue`), capped at 0.5.
- **Leaving a triangle**: a candidate outside the current triangle becomes a uniform random point
  in the neighbour across the edge its segment crosses; through a vertex, one of its two edges at
  random; across a boundary edge of an open mesh it is dropped.
- **Eq. 4** omits v1; the contact point is p = v1 + a1 (v2 - v1) + a2 (v3 - v1).
- **mu, m, torque scaling and origin**: not stated; calibrated against Table II for the default
  (see Calibration), identified on the cube and the sphere for the best reading (fidelity.md).
- **Time (Table III)**: wall time of planning one episode, mesh loading excluded; episodes run in
  parallel, each on one thread.
- **Standard deviations**: sample (n - 1) deviations over the episodes.
- **Fig. 7 averaging**: a planner episode that has finished keeps its final value in the mean.
"""


if __name__ == "__main__":
    pl.run_target("report", write, __doc__)
