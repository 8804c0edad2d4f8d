"""Table V (beyond the paper): the triangle walker against the patch-restricted smooth baseline.

    python3 analysis/table5.py --root ROOT --trigrasp build/bin/trigrasp [--episodes N --threads N
                               --quick --out-dir D --results-dir R --smooth-episodes M]

Per object, over the same episodes (seeds S..S+M-1):
- walker: `trigrasp plan` in the Tables II-IV setting (calibrated mu, m, torque scale; K 100,
  R 10, 4 fingers), the episodes Table II uses (shared cache results/plan/);
- walker + polish: `trigrasp plan --polish`, the same seeds (so the same restart starts and
  walks): every restart's walk polished for at most 7 steps, the 3 highest after that polished on
  to a local optimum of Q on the mesh, each ascent followed by at most one hop;
- walker + thorough polish: `trigrasp plan --polish-effort thorough`, the same seeds, every
  restart's walk polished to its end with up to 3 hops (best_known's setting: these episodes are
  the first of its cache); in the gap tables;
- smooth: `trigrasp smooth` (baselines/smooth_ipopt): each restart starts from the walker's restart
  start of the same seed (the random grasp that passed Thr), each contact projected onto its face's
  patch and held there while Ipopt maximises Q (L-BFGS; Danskin's gradient of Q through the
  patch's Jacobian, or with --smooth-gradient fd central differences of Q), each restart ending
  by `trigrasp smooth`'s stop rule (once its best Q has risen by at most --stall-tol over
  --stall-iter iterations; the records carry both, and the caption states them) or at
  --smooth-max-iter Ipopt iterations (default SMOOTH_MAX_ITER, a safeguard the stop rule ends
  restarts well before); its episode is the best of the R restarts. The
  record carries the walker's q of the same seed, which must equal the cached walker episode (the
  pairing is checked, not assumed); "moved onto the mesh" is its grasp with each contact at the
  nearest point of its patch's faces;
- sampler: `trigrasp sample --evaluations E`, E the walker's mean evaluation count on the object
  over these episodes.
Mean and sample standard deviation of Q, the mean time per episode, and the paired differences
polish - smooth (on its patches and moved onto the mesh) and walker - smooth: the mean of the
per-episode difference and how often the first is ahead, level, behind. Times: the walker's and
the sampler's whole episode; the smooth baseline's projection and Ipopt solves (its starts come
from the walker's K phase, not counted).

M is --smooth-episodes, by default min(--episodes, SMOOTH_EPISODES): Ipopt run to its stall costs
hundreds of walker episodes per episode, and the full table must run in minutes on two cores. The caption says M.
Raw smooth episodes are cached in RESULTS/smooth/<object>-<settings-hash>.jsonl (`trigrasp smooth
--episodes N --out FILE` resumes them). With best_known.json (OUT's, else the committed one), every
method's mean gap to the best known Q. Writes OUT/table5.md and OUT/table5.csv (every column of
the .md and more: standard deviations of the times and differences, evaluation counts, Ipopt's
iterations).
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

SMOOTH_EPISODES = 10
# A restart ends by the command's stop rule at Q's non-smooth optimum (its best Q no longer
# rising), or converges; MAX_ITER is the safeguard.
SMOOTH_MAX_ITER = 300
SMOOTH_TOL = 1e-6
SMOOTH_GRADIENT = "analytic"
QUICK_MAX_ITER = 20
# Two Q values closer than this count as level in the paired comparison.
TIE = 1e-9


def polish_settings(args, obj):
    """The walker + polish: Table II's setting with `--polish`."""
    return pl.main_settings(args, obj, polish=True)


def thorough_settings(args, obj):
    """The walker + thorough polish: Table II's setting with `--polish-effort thorough` (also
    best_known's)."""
    return pl.main_settings(args, obj, polish=True, polish_effort="thorough")


def extra_options(parser):
    parser.add_argument("--smooth-episodes", type=int, default=None,
                        help="episodes per object for all three methods (default: min(--episodes, "
                             "%d))" % SMOOTH_EPISODES)
    parser.add_argument("--smooth-gradient", choices=["analytic", "fd"], default=SMOOTH_GRADIENT,
                        help="the smooth baseline's gradient (default %s; fd with "
                             "--smooth-max-iter 20 is the first Table V's column)"
                             % SMOOTH_GRADIENT)
    parser.add_argument("--smooth-max-iter", type=int, default=SMOOTH_MAX_ITER,
                        help="Ipopt iterations per restart (default %d)" % SMOOTH_MAX_ITER)


def smooth_settings(args, obj):
    """The smooth baseline paired with the Table II setting of the walker."""
    walker = pl.main_settings(args, obj)
    settings = {k: walker[k] for k in (
        "object", "mesh", "mesh_sha256", "patches_sha256", "fingers", "K", "restarts", "mu",
        "cone_edges", "metric", "evaluator", "convergence", "torque_scale", "prune", "first_seed",
        "quick", "code")}
    if settings["patches_sha256"] is None:
        common.fail("%s has no patch file: the smooth baseline needs one" % settings["mesh"])
    max_iter = getattr(args, "smooth_max_iter", SMOOTH_MAX_ITER)
    if args.quick:  # a smoke run checks the plumbing, not Ipopt's stall
        max_iter = min(max_iter, QUICK_MAX_ITER)
    settings.update({"command": "smooth", "max_iter": max_iter,
                     "tol": SMOOTH_TOL, "trace": False})
    gradient = getattr(args, "smooth_gradient", SMOOTH_GRADIENT)
    if gradient != "fd":  # part of the key only when not the first table's fd
        settings["gradient"] = gradient
    return settings


def smooth_command(args, settings, count, out, trace=False):
    mesh = os.path.join(args.root, settings["mesh"])
    cmd = [args.trigrasp, "smooth", mesh,
           "--K", str(settings["K"]), "--restarts", str(settings["restarts"]),
           "--convergence", settings["convergence"]]
    cmd += pl.grasp_flags(settings)
    cmd += ["--gradient", settings.get("gradient", "fd")]
    cmd += ["--max-iter", str(settings["max_iter"]), "--tol", repr(float(settings["tol"])),
            "--seed", str(settings["first_seed"]), "--threads", str(args.threads)]
    if count is not None:
        cmd += ["--episodes", str(count)]
    cmd += ["--out", out]
    if not settings["prune"]:
        cmd.append("--no-prune")
    if trace or settings.get("trace"):
        cmd.append("--trace")
    return cmd


def smooth_episodes(args, settings, count):
    """The records of the wanted seeds, running only the missing ones (the command resumes)."""
    return pl.episodes(args, "smooth", settings, count, label="table5 smooth %s" % settings["object"],
                       command=smooth_command)


def episode_count(args):
    count = args.smooth_episodes if args.smooth_episodes is not None else min(args.episodes,
                                                                              SMOOTH_EPISODES)
    if count < 1:
        common.fail("--smooth-episodes must be at least 1, got %d" % count)
    return count


def best_known(args):
    """best_known.json's objects: OUT's copy, then the committed one; None when not run. A
    --quick file never serves a full run."""
    for path in (os.path.join(args.out_dir, "best_known.json"),
                 os.path.join(args.root, "paper_figures", "best_known.json")):
        data = common.read_json(path)
        if data and (args.quick or data.get("episodes", 0) >= 100):
            return data["objects"]
    return None


def gap(mean_q, best):
    """The mean gap to the best known Q, in % of it."""
    return 100.0 * (best - mean_q) / best if best else float("nan")


def paired(mine, theirs):
    """Mean and std of the paired differences, and the ahead / level / behind shares."""
    d = [a - b for a, b in zip(mine, theirs)]
    return {"mean": pl.mean(d), "std": pl.std(d),
            "ahead": sum(1 for x in d if x > TIE) / len(d),
            "level": sum(1 for x in d if abs(x) <= TIE) / len(d),
            "behind": sum(1 for x in d if x < -TIE) / len(d)}


def rows(args):
    count = episode_count(args)
    known = best_known(args)
    calibrated = pl.calibrated(args)
    jobs = []
    for obj in common.OBJECTS:
        walker = pl.episodes(args, "plan", pl.main_settings(args, obj), count)
        evaluations = int(round(pl.mean(r["evaluations"] for r in walker)))
        jobs += [{"experiment": "smooth", "settings": smooth_settings(args, obj), "count": count,
                  "command": smooth_command},
                 {"experiment": "plan", "settings": polish_settings(args, obj), "count": count},
                 {"experiment": "plan", "settings": thorough_settings(args, obj), "count": count},
                 {"experiment": "sample", "count": count,
                  "settings": pl.sampler_settings(args, obj, evaluations=evaluations,
                                                  **calibrated)}]
    pl.prefetch(args, jobs)
    out = []
    for obj in common.OBJECTS:
        # The walker: Table II's episodes (the first `count` seeds of its cache).
        walker = pl.episodes(args, "plan", pl.main_settings(args, obj), count)
        smooth = smooth_episodes(args, smooth_settings(args, obj), count)
        # The polished walkers: the same seeds, hence the same restart starts and walks.
        polished = pl.episodes(args, "plan", polish_settings(args, obj), count,
                               label="table5 walker + polish %s" % obj)
        thorough = pl.episodes(args, "plan", thorough_settings(args, obj), count,
                               label="table5 walker + thorough polish %s" % obj)
        for w, s in zip(walker, smooth):
            if int(w["seed"]) != int(s["seed"]) or abs(w["q"] - s["walker"]["q"]) > 1e-12:
                common.fail("%s seed %s: the smooth run's walker has q %r, the cached walker %r: "
                            "the episodes are not paired (settings differ?)"
                            % (obj, w["seed"], s["walker"]["q"], w["q"]))
        evaluations = int(round(pl.mean(r["evaluations"] for r in walker)))
        sampler = pl.episodes(
            args, "sample",
            pl.sampler_settings(args, obj, evaluations=evaluations, **calibrated), count,
            label="table5 sampler %s" % obj)
        wq = [r["q"] for r in walker]
        pq = [r["q"] for r in polished]
        tq = [r["q"] for r in thorough]
        sq = [r["q"] for r in smooth]
        sm = [r.get("q_mesh", float("nan")) for r in smooth]
        rq = [r["q"] for r in sampler]
        statuses = {}
        for r in smooth:
            for restart in r["restarts"]:
                statuses[restart["status"]] = statuses.get(restart["status"], 0) + 1
        restarts = sum(statuses.values())
        row = {"object": obj, "episodes": count}
        for method, q, records in (("walker", wq, walker), ("polish", pq, polished),
                                   ("thorough", tq, thorough), ("smooth", sq, smooth),
                                   ("sampler", rq, sampler)):
            row.update({method + "_mean_q": pl.mean(q), method + "_std_q": pl.std(q),
                        method + "_mean_s": pl.mean(r["seconds"] for r in records),
                        method + "_std_s": pl.std(r["seconds"] for r in records),
                        method + "_mean_evaluations": pl.mean(r["evaluations"] for r in records)})
        row.update({"smooth_mean_q_mesh": pl.mean(sm), "smooth_std_q_mesh": pl.std(sm)})
        # Paired differences: PREFIX_diff_mean_q, _diff_std_q, _ahead, _level, _behind.
        for prefix, mine, theirs in (("walker", wq, sq), ("walker_mesh", wq, sm),
                                     ("polish", pq, sq), ("polish_mesh", pq, sm),
                                     ("thorough", tq, sq), ("thorough_mesh", tq, sm)):
            d = paired(mine, theirs)
            row.update({prefix + "_diff_mean_q": d["mean"], prefix + "_diff_std_q": d["std"],
                        prefix + "_ahead": d["ahead"], prefix + "_level": d["level"],
                        prefix + "_behind": d["behind"]})
        row.update({
            "smooth_mean_start_q": pl.mean(r["restarts"][r["best_restart"]]["start_q"]
                                           for r in smooth),
            "smooth_mean_iterations": pl.mean(x["iterations"] for r in smooth
                                              for x in r["restarts"]),
            "smooth_converged": statuses.get("converged", 0) / restarts,
            "smooth_stalled": statuses.get("stalled", 0) / restarts,
            "smooth_iteration_limit": statuses.get("iteration_limit", 0) / restarts,
            # The stop rule the records were run with (trigrasp smooth's --stall-iter, --stall-tol).
            "smooth_stop_rule": sorted({(r["settings"].get("stall_iter", 0),
                                         r["settings"].get("stall_tol", 0.0)) for r in smooth}),
            "smooth_failed": (statuses.get("infeasible", 0)
                              + statuses.get("failure", 0)) / restarts,
            "sampler_evaluations": evaluations,
            "max_projection_distance": max(r.get("max_projection_distance", 0.0) for r in smooth),
        })
        # The best known Q on any surface (the smooth baseline's patches included), and on the
        # mesh, the surface the walker plans on (the best polished grasp, or the best smooth grasp
        # moved onto the mesh): the mesh methods' gap to the second is their optimiser's; the
        # difference of the two is the cost of the discretisation.
        entry = known.get(obj, {}) if known else {}
        nan = float("nan")
        row["best_known_restarts"] = entry.get("polished_restarts")
        row["best_known_q"] = max([entry.get("q", nan)] + pq + tq + sq) if known else nan
        row["best_known_mesh_q"] = (max([entry.get("mesh_q", entry.get("q", nan))] + pq + tq + wq
                                        + [x for x in sm if x == x]) if known else nan)
        for method in ("walker", "polish", "thorough", "smooth", "sampler"):
            row[method + "_gap"] = gap(row[method + "_mean_q"], row["best_known_q"])
            row[method + "_mesh_gap"] = gap(row[method + "_mean_q"], row["best_known_mesh_q"])
        row["smooth_mesh_gap"] = gap(row["smooth_mean_q_mesh"], row["best_known_q"])
        row["smooth_mesh_mesh_gap"] = gap(row["smooth_mean_q_mesh"], row["best_known_mesh_q"])
        out.append(row)
    return out


METHODS = ("walker", "polish", "thorough", "smooth", "sampler")
PAIRS = ("walker", "walker_mesh", "polish", "polish_mesh", "thorough", "thorough_mesh")
HEADER = (["object", "episodes"]
          + ["%s_%s" % (m, k) for m in METHODS
             for k in ("mean_q", "std_q", "mean_s", "std_s", "mean_evaluations")]
          + ["smooth_mean_q_mesh", "smooth_std_q_mesh"]
          + ["%s_%s" % (p, k) for p in PAIRS
             for k in ("diff_mean_q", "diff_std_q", "ahead", "level", "behind")]
          + ["smooth_mean_start_q", "smooth_mean_iterations", "smooth_converged",
             "smooth_stalled", "smooth_iteration_limit", "smooth_failed", "sampler_evaluations",
             "max_projection_distance", "best_known_q", "best_known_mesh_q"]
          + ["%s_gap" % m for m in METHODS] + ["smooth_mesh_gap"]
          + ["%s_mesh_gap" % m for m in METHODS] + ["smooth_mesh_mesh_gap"])


def names(rows):
    return ", ".join(common.DISPLAY_NAMES[r["object"]] for r in rows) or "none"


def finding(table):
    """A few sentences stating what the comparison shows, from the numbers."""
    n = len(table)
    pairs = sum(r["episodes"] for r in table)
    cost = lambda m: pl.mean(r[m + "_mean_s"] / r["walker_mean_s"] for r in table
                             if r["walker_mean_s"] > 0)
    level = lambda p: [r for r in table if r[p + "_diff_mean_q"] >= -TIE]
    count = lambda key: sum(round(r[key] * r["episodes"]) for r in table)
    text = []
    for method, flag in (("polish", "`--polish`"), ("thorough", "`--polish-effort thorough`")):
        on, mesh = level(method), level(method + "_mesh")
        text.append("With %s the walker's mean Q is level with or above the smooth baseline's on "
                    "%d of %d objects (%s) and with or above its grasps moved onto the mesh on %d "
                    "of %d (%s), at %.1f times the walk's time per episode (mean over the objects)."
                    % (flag, len(on), n, names(on), len(mesh), n, names(mesh), cost(method)))
    text.append("The walk alone is ahead of the smooth baseline in %d of %d paired episodes and "
                "behind in %d; its mean Q is above the sampler's at equal evaluations on %d of %d "
                "objects. A smooth episode takes %.0f times a walker episode (mean over the "
                "objects)."
                % (count("walker_ahead"), pairs, count("walker_behind"),
                   sum(1 for r in table if r["walker_mean_q"] > r["sampler_mean_q"]), n,
                   cost("smooth")))
    return " ".join(text)


def gap_table(table):
    """Every method's mean gap to the best known Q (best_known.md), in % of it: on the mesh, the
    walker's surface, and on any surface."""
    if all(r["best_known_q"] != r["best_known_q"] for r in table):
        return ("\n*No best known Q (`./reproduce best_known` writes paper_figures/"
                "best_known.json).*\n")
    mean = lambda key: pl.mean(r[key] for r in table)
    labels = {"walker": "Walker", "polish": "Walker + polish",
              "thorough": "Walker + thorough polish", "smooth": "Smooth",
              "smooth_mesh": "Smooth on mesh", "sampler": "Sampler"}
    mesh_methods = ("walker", "polish", "thorough", "smooth_mesh", "sampler")
    rows_mesh = [[common.DISPLAY_NAMES[r["object"]], common.fmt(r["best_known_mesh_q"])]
                 + ["%.1f%%" % r[m + "_mesh_gap"] for m in mesh_methods] for r in table]
    rows_mesh.append(["Mean", ""] + ["%.1f%%" % mean(m + "_mesh_gap") for m in mesh_methods])
    all_methods = ("walker", "polish", "thorough", "smooth", "smooth_mesh", "sampler")
    rows_all = [[common.DISPLAY_NAMES[r["object"]], common.fmt(r["best_known_q"]),
                 "%.1f%%" % gap(r["best_known_mesh_q"], r["best_known_q"])]
                + ["%.1f%%" % r[m + "_gap"] for m in all_methods] for r in table]
    rows_all.append(["Mean", "", "%.1f%%" % pl.mean(gap(r["best_known_mesh_q"], r["best_known_q"])
                                                   for r in table)]
                    + ["%.1f%%" % mean(m + "_gap") for m in all_methods])
    restarts = sorted({r["best_known_restarts"] for r in table if r["best_known_restarts"]})
    intro = ("\n## Gap to the best known Q\n\nMean Q below the best known Q of the object, in %% "
             "of it. The best known Q is an upper reference, not the proven optimum: the best of "
             "%s restarts with the thorough polish and of the smooth baseline's episodes "
             "(best_known.md), or of this table's episodes when higher.\n\n"
             % "/".join(str(n) for n in restarts))
    return (intro +
            "On the mesh, the surface the walker plans on (the best grasp of the mesh found, the "
            "smooth baseline's moved onto the mesh among them): the optimisers' own gap.\n\n"
            + common.markdown_table(["Object", "Best known Q on the mesh"]
                                    + [labels[m] for m in mesh_methods], rows_mesh)
            + "\n\nOn any surface (the smooth baseline's analytic patches included, whose Q on "
            "the curved objects no grasp of the mesh reaches; \"discretisation\" is the best "
            "known Q on the mesh below it):\n\n"
            + common.markdown_table(["Object", "Best known Q", "Discretisation"]
                                    + [labels[m] for m in all_methods], rows_all) + "\n")


def q_cell(r, method, seconds=True):
    """"mean ± std, t s" of a method's Q (smooth_mesh: the smooth grasps moved onto the mesh)."""
    key, suffix = ("smooth", "_mesh") if method == "smooth_mesh" else (method, "")
    q = common.fmt(r[key + "_mean_q" + suffix])
    if r["episodes"] > 1:
        q += " ± " + common.fmt(r[key + "_std_q" + suffix])
    return q + (", %.3f s" % r[key + "_mean_s"] if seconds else "")


def diff_cell(r, prefix):
    return "%+.4f (%s / %s / %s)" % (r[prefix + "_diff_mean_q"], common.pct(r[prefix + "_ahead"]),
                                     common.pct(r[prefix + "_level"]),
                                     common.pct(r[prefix + "_behind"]))


def stop_rule_words(table, max_iter):
    """How a restart of the smooth baseline ends, from the stop rule its records carry."""
    rules = sorted({rule for r in table for rule in r["smooth_stop_rule"]})
    limit = "after at most %d iterations" % max_iter
    if rules == [(0, 0.0)] or not rules:
        return limit
    words = " or ".join("once its best Q has risen by at most %g over %d iterations" % (tol, n)
                        for n, tol in rules if n > 0)
    return "%s (the stop rule at Q's non-smooth optimum) or after %d iterations" % (words,
                                                                                    max_iter)


def write(args):
    table = rows(args)
    common.write_csv(os.path.join(args.out_dir, "table5.csv"), HEADER,
                     [[r[h] for h in HEADER] for r in table])
    walker = pl.main_settings(args, "joystick")
    count = episode_count(args)
    md_rows = [[common.DISPLAY_NAMES[r["object"]], q_cell(r, "walker"), q_cell(r, "polish"),
                q_cell(r, "smooth"), q_cell(r, "smooth_mesh", seconds=False),
                q_cell(r, "sampler") + " (E %d)" % r["sampler_evaluations"],
                diff_cell(r, "polish"), diff_cell(r, "polish_mesh"), diff_cell(r, "walker"),
                "%s / %s / %s" % (common.pct(r["smooth_converged"]),
                                  common.pct(r["smooth_stalled"]),
                                  common.pct(r["smooth_iteration_limit"]))] for r in table]
    max_iter = smooth_settings(args, "joystick")["max_iter"]
    md = ["# Table V: the walker, its polish, the smooth baseline on patches, the random sampler "
          "(beyond the paper)\n",
          "Per object, over %d paired episodes (seeds %d..%d%s): mean ± sample standard "
          "deviation of Q (L1 Ferrari-Canny), and the mean time per episode. Walker: Table II's "
          "setting and episodes. Walker + polish: the same seeds with `--polish` (every "
          "restart's walk polished for at most 7 steps, the best 3 then polished on to a local "
          "optimum of Q on the mesh, with one hop). Smooth: `trigrasp smooth`, every restart "
          "from the walker's restart start of the same seed, each contact held on the analytic "
          "patch of its face while Ipopt (L-BFGS, %s gradients of Q) maximises Q, each restart "
          "ending %s, the best of the %d restarts; its time counts the projections "
          "and Ipopt. Moved onto the mesh: that grasp with each contact at the nearest point of "
          "its patch's faces (the same on the cube and the C shape, whose patches are their "
          "faces). Sampler: the best of E random grasps, E the walker's mean evaluation count. "
          "A - B: the mean per-episode difference of Q, and the share of episodes in which A is "
          "ahead / level (within %g) / behind. Ipopt: the share of restarts that converged / "
          "stalled (typical at Q's non-smooth optimum) / hit the iteration limit. Standard "
          "deviations of times and differences, evaluation counts and the thorough polish "
          "(`--polish-effort thorough`): table5.csv.\n"
          % (count, args.seed, args.seed + count - 1,
             "" if count >= 100 else "; fewer than Tables II-IV's 100: a smooth episode takes "
             "%.1f-%.1f s here" % (min(r["smooth_mean_s"] for r in table),
                                  max(r["smooth_mean_s"] for r in table)),
             "Danskin's (analytic)" if args.smooth_gradient == "analytic"
             else "central finite-difference", stop_rule_words(table, max_iter), pl.PAPER_R,
             TIE),
          common.markdown_table(
              ["Object", "Walker", "Walker + polish", "Smooth on its patches",
               "Smooth moved onto the mesh", "Sampler", "Polish - smooth",
               "Polish - smooth on the mesh", "Walker - smooth", "Ipopt conv/stall/limit"],
              md_rows),
          "\n" + finding(table) + "\n",
          gap_table(table),
          "\nSettings: %s; Ipopt max_iter %d, tol %g (calibration: %s). Largest distance from a "
          "walker start to its projection on the patch: %.2g m.\n"
          % (pl.settings_summary(args, walker).replace(
              "seeds %d..%d" % (args.seed, args.seed + args.episodes - 1),
              "seeds %d..%d" % (args.seed, args.seed + count - 1)),
             max_iter, SMOOTH_TOL, pl.calibration(args)["source"],
             max(r["max_projection_distance"] for r in table))]
    common.write_text(os.path.join(args.out_dir, "table5.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("table5", write, __doc__, extra_options)
