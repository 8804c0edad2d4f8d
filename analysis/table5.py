"""Table V (beyond the paper): the triangle walker against the patch-restricted smooth baseline.

    python3 analysis/table5.py --root ROOT --trigrasp build/bin/trigrasp [--episodes N --threads N
                               --quick --out-dir D --results-dir R --smooth-episodes M]

Per object, over the same episodes (seeds S..S+M-1):
- walker: `trigrasp plan` in the Tables II-IV setting (calibrated mu, m, torque scale; K 100,
  R 10, 4 fingers), the episodes Table II uses (shared cache results/plan/);
- smooth: `trigrasp smooth` (baselines/smooth_ipopt): each restart starts from the walker's restart
  start of the same seed (the random grasp that passed Thr), each contact projected onto its face's
  patch and held there while Ipopt maximises Q (L-BFGS; Danskin's gradient of Q through the
  patch's Jacobian, or with --smooth-gradient fd central differences of Q), at most
  --smooth-max-iter Ipopt iterations per restart (default SMOOTH_MAX_ITER, where Ipopt has
  stalled at Q's kink in most restarts); its episode is the best of the R restarts. The
  record carries the walker's q of the same seed, which must equal the cached walker episode (the
  pairing is checked, not assumed);
- walker + polish: `trigrasp plan --polish`, the same seeds (so the same restart starts and walks);
- walker + polish + hops: `trigrasp plan --polish-hops HOPS`, the same seeds, each ascent followed
  by up to HOPS hops (a contact on an edge put in the face across, the ascent gone on);
- walker + screened polish of the best BEST: `trigrasp plan --polish-best BEST --polish-screen
  SCREEN --polish-hops SCREEN_HOPS`, the same seeds, every restart's walk polished for at most
  SCREEN steps and the BEST restarts highest after that polished on, with up to SCREEN_HOPS
  hops;
- sampler: `trigrasp sample --evaluations E`, E the walker's mean evaluation count on the object
  over these episodes.
Mean and sample standard deviation of Q and of the time per episode; the paired difference walker
minus smooth (mean and standard deviation of the per-episode difference, and how often the walker
is ahead, level, behind). Times: the walker's and the sampler's whole episode; the smooth
baseline's projection and Ipopt solves (its starts come from the walker's K phase, not counted).

M is --smooth-episodes, by default min(--episodes, SMOOTH_EPISODES): Ipopt run to its stall costs
about 10 s per episode, far more than a walker episode, and the full table must run in minutes
on two cores. `--smooth-gradient fd --smooth-max-iter 20 --smooth-episodes 20` regenerates the
first Table V's smooth column. The caption says M.
Raw smooth episodes are cached in RESULTS/smooth/<object>-<settings-hash>.jsonl (`trigrasp smooth
--episodes N --out FILE` resumes them). With best_known.json (OUT's, else the committed one), every
method's mean gap to the best known Q. Writes OUT/table5.md and OUT/table5.csv.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

SMOOTH_EPISODES = 10
# Ipopt runs until it stalls at Q's non-smooth optimum or converges: with the analytic gradient a
# restart stalls after 120-320 iterations on the joystick; MAX_ITER is the safeguard.
SMOOTH_MAX_ITER = 300
SMOOTH_TOL = 1e-6
SMOOTH_GRADIENT = "analytic"
QUICK_MAX_ITER = 20
# Two Q values closer than this count as level in the paired comparison.
TIE = 1e-9
# The polish's hops in the walker + polish + hops column (and in best_known).
HOPS = 3
# The screened polish column: every restart's polish screened for SCREEN steps, the BEST highest
# then polished on, with up to SCREEN_HOPS hops. Chosen on seeds 1-50 of the five meshes (README,
# "Which restarts"): with one hop after a screen of 7 steps the walker + polish is above the
# smooth grasps on the mesh on every object, on Table V's seeds and over 50, and ahead of the
# smooth baseline on the C shape and the cube, at 3.04 times the walk on the joystick in
# polish_cost.py's benchmark (a screen of 8: 3.1x; 2.4x in this table's own timing) and at most
# 2.8x on the others.
BEST = 3
SCREEN = 7
SCREEN_HOPS = 1
SCREEN_HOPS_TEXT = "%d hop%s" % (SCREEN_HOPS, "" if SCREEN_HOPS == 1 else "s")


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
    out = []
    for obj in common.OBJECTS:
        # The walker: Table II's episodes (the first `count` seeds of its cache).
        walker = pl.episodes(args, "plan", pl.main_settings(args, obj), count)
        smooth = smooth_episodes(args, smooth_settings(args, obj), count)
        # The walker + polish: the same seeds, hence the same restart starts and walks.
        polished = pl.episodes(args, "plan", pl.main_settings(args, obj, polish=True), count,
                               label="table5 walker + polish %s" % obj)
        hopped = pl.episodes(args, "plan",
                             pl.main_settings(args, obj, polish=True, polish_hops=HOPS), count,
                             label="table5 walker + polish + hops %s" % obj)
        screened_episodes = pl.episodes(args, "plan",
                             pl.main_settings(args, obj, polish=True, polish_best=BEST,
                                              polish_screen=SCREEN, polish_hops=SCREEN_HOPS),
                             count,
                             label="table5 walker + screened polish of the best %d %s"
                             % (BEST, obj))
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
        hq = [r["q"] for r in hopped]
        bq = [r["q"] for r in screened_episodes]
        screened = paired(bq, [r["q"] for r in smooth])
        screened_mesh = paired(bq, [r.get("q_mesh", float("nan")) for r in smooth])
        hops = paired(hq, [r["q"] for r in smooth])
        hops_mesh = paired(hq, [r.get("q_mesh", float("nan")) for r in smooth])
        pdiff = [a - b for a, b in zip(pq, [r["q"] for r in smooth])]
        pdiff_mesh = [a - b for a, b in zip(pq, [r.get("q_mesh", float("nan")) for r in smooth])]
        sq = [r["q"] for r in smooth]
        sm = [r.get("q_mesh", float("nan")) for r in smooth]
        diff_mesh = [a - b for a, b in zip(wq, sm)]
        rq = [r["q"] for r in sampler]
        diff = [a - b for a, b in zip(wq, sq)]
        statuses = {}
        for r in smooth:
            for restart in r["restarts"]:
                statuses[restart["status"]] = statuses.get(restart["status"], 0) + 1
        restarts = sum(statuses.values())
        out.append({
            "object": obj, "episodes": count,
            "walker_mean_q": pl.mean(wq), "walker_std_q": pl.std(wq),
            "walker_mean_s": pl.mean(r["seconds"] for r in walker),
            "walker_std_s": pl.std(r["seconds"] for r in walker),
            "walker_mean_evaluations": pl.mean(r["evaluations"] for r in walker),
            "polish_mean_q": pl.mean(pq), "polish_std_q": pl.std(pq),
            "polish_mean_s": pl.mean(r["seconds"] for r in polished),
            "polish_std_s": pl.std(r["seconds"] for r in polished),
            "polish_mean_evaluations": pl.mean(r["evaluations"] for r in polished),
            "polish_diff_mean_q": pl.mean(pdiff), "polish_diff_std_q": pl.std(pdiff),
            "polish_diff_mesh_mean_q": pl.mean(pdiff_mesh),
            "polish_ahead": sum(1 for d in pdiff if d > TIE) / count,
            "polish_level": sum(1 for d in pdiff if abs(d) <= TIE) / count,
            "polish_behind": sum(1 for d in pdiff if d < -TIE) / count,
            "hops_mean_q": pl.mean(hq), "hops_std_q": pl.std(hq),
            "hops_mean_s": pl.mean(r["seconds"] for r in hopped),
            "hops_mean_evaluations": pl.mean(r["evaluations"] for r in hopped),
            "hops_diff_mean_q": hops["mean"], "hops_diff_std_q": hops["std"],
            "hops_ahead": hops["ahead"], "hops_level": hops["level"],
            "hops_behind": hops["behind"], "hops_diff_mesh_mean_q": hops_mesh["mean"],
            "screened_mean_q": pl.mean(bq), "screened_std_q": pl.std(bq),
            "screened_mean_s": pl.mean(r["seconds"] for r in screened_episodes),
            "screened_mean_evaluations": pl.mean(r["evaluations"] for r in screened_episodes),
            "screened_diff_mean_q": screened["mean"], "screened_diff_std_q": screened["std"],
            "screened_ahead": screened["ahead"], "screened_level": screened["level"],
            "screened_behind": screened["behind"],
            "screened_diff_mesh_mean_q": screened_mesh["mean"],
            "smooth_mean_q": pl.mean(sq), "smooth_std_q": pl.std(sq),
            "smooth_mean_q_mesh": pl.mean(sm), "smooth_std_q_mesh": pl.std(sm),
            "diff_mesh_mean_q": pl.mean(diff_mesh), "diff_mesh_std_q": pl.std(diff_mesh),
            "smooth_mean_s": pl.mean(r["seconds"] for r in smooth),
            "smooth_std_s": pl.std(r["seconds"] for r in smooth),
            "smooth_mean_evaluations": pl.mean(r["evaluations"] for r in smooth),
            "smooth_mean_start_q": pl.mean(r["restarts"][r["best_restart"]]["start_q"]
                                           for r in smooth),
            "smooth_mean_iterations": pl.mean(x["iterations"] for r in smooth
                                              for x in r["restarts"]),
            "smooth_converged": statuses.get("converged", 0) / restarts,
            "smooth_stalled": statuses.get("stalled", 0) / restarts,
            "smooth_iteration_limit": statuses.get("iteration_limit", 0) / restarts,
            "smooth_failed": (statuses.get("infeasible", 0) + statuses.get("failure", 0)) / restarts,
            "sampler_evaluations": evaluations,
            "sampler_mean_q": pl.mean(rq), "sampler_std_q": pl.std(rq),
            "sampler_mean_s": pl.mean(r["seconds"] for r in sampler),
            "sampler_std_s": pl.std(r["seconds"] for r in sampler),
            "diff_mean_q": pl.mean(diff), "diff_std_q": pl.std(diff),
            "walker_ahead": sum(1 for d in diff if d > TIE) / count,
            "level": sum(1 for d in diff if abs(d) <= TIE) / count,
            "walker_behind": sum(1 for d in diff if d < -TIE) / count,
            "max_projection_distance": max(r.get("max_projection_distance", 0.0) for r in smooth),
        })
        # The best known Q on any surface (the smooth baseline's patches included), and on the
        # mesh, the surface the walker plans on (the best polished grasp, or the best smooth grasp
        # moved onto the mesh): the mesh methods' gap to the second is their optimiser's; the
        # difference of the two is the cost of the discretisation.
        entry = known.get(obj, {}) if known else {}
        best = max([entry.get("q", float("nan"))] + pq + hq + bq + sq) if known else float("nan")
        best_mesh = (max([entry.get("mesh_q", entry.get("q", float("nan")))] + pq + hq + bq + wq
                         + [x for x in sm if x == x]) if known else float("nan"))
        row = out[-1]
        row["best_known_q"] = best
        row["best_known_mesh_q"] = best_mesh
        for method in ("walker", "polish", "hops", "screened", "smooth", "sampler"):
            row[method + "_gap"] = gap(row[method + "_mean_q"], best)
        row["smooth_mesh_gap"] = gap(row["smooth_mean_q_mesh"], best)
        for method in ("walker", "polish", "hops", "screened", "sampler"):
            row[method + "_mesh_gap"] = gap(row[method + "_mean_q"], best_mesh)
        row["smooth_mesh_mesh_gap"] = gap(row["smooth_mean_q_mesh"], best_mesh)
    return out


HEADER = ["object", "episodes", "walker_mean_q", "walker_std_q", "walker_mean_s", "walker_std_s",
          "walker_mean_evaluations", "polish_mean_q", "polish_std_q", "polish_mean_s",
          "polish_std_s", "polish_mean_evaluations", "polish_diff_mean_q", "polish_diff_std_q",
          "polish_diff_mesh_mean_q", "polish_ahead", "polish_level", "polish_behind", "smooth_mean_q", "smooth_std_q", "smooth_mean_q_mesh",
          "smooth_std_q_mesh", "diff_mesh_mean_q", "diff_mesh_std_q", "smooth_mean_s",
          "smooth_std_s", "smooth_mean_evaluations", "smooth_mean_start_q",
          "smooth_mean_iterations", "smooth_converged", "smooth_stalled",
          "smooth_iteration_limit", "smooth_failed", "sampler_evaluations", "sampler_mean_q",
          "sampler_std_q", "sampler_mean_s", "sampler_std_s", "diff_mean_q", "diff_std_q",
          "walker_ahead", "level", "walker_behind", "max_projection_distance", "best_known_q",
          "walker_gap", "polish_gap", "smooth_gap", "smooth_mesh_gap", "sampler_gap",
          "hops_mean_q", "hops_std_q", "hops_mean_s", "hops_mean_evaluations", "hops_diff_mean_q",
          "hops_diff_std_q", "hops_ahead", "hops_level", "hops_behind", "hops_diff_mesh_mean_q",
          "hops_gap", "best_known_mesh_q", "walker_mesh_gap", "polish_mesh_gap", "hops_mesh_gap",
          "smooth_mesh_mesh_gap", "sampler_mesh_gap", "screened_mean_q", "screened_std_q", "screened_mean_s",
          "screened_mean_evaluations", "screened_diff_mean_q", "screened_diff_std_q", "screened_ahead",
          "screened_level", "screened_behind", "screened_diff_mesh_mean_q", "screened_gap", "screened_mesh_gap"]


def polish_summary(table, method):
    """Where a polish variant is level with or above the smooth baseline (and its grasps on the
    mesh), in words, and its mean cost in walker episodes."""
    names = lambda rows: ", ".join(common.DISPLAY_NAMES[r["object"]] for r in rows) or "none"
    level = [r for r in table if r[method + "_diff_mean_q"] >= -TIE]
    mesh = [r for r in table if r[method + "_diff_mesh_mean_q"] >= -TIE]
    cost = pl.mean(r[method + "_mean_s"] / r["walker_mean_s"] for r in table
                   if r["walker_mean_s"] > 0)
    return {"level": "%d of %d objects (%s)" % (len(level), len(table), names(level)),
            "mesh": "%d of %d (%s)" % (len(mesh), len(table), names(mesh)), "cost": cost}


def finding(table):
    """One sentence stating what the comparison shows, from the numbers."""
    ahead = [r for r in table if r["diff_mean_q"] > TIE]
    behind = [r for r in table if r["diff_mean_q"] < -TIE]
    pairs = sum(r["episodes"] for r in table)
    wins = sum(round(r["walker_ahead"] * r["episodes"]) for r in table)
    losses = sum(round(r["walker_behind"] * r["episodes"]) for r in table)
    names = lambda rows: ", ".join(common.DISPLAY_NAMES[r["object"]] for r in rows) or "none"
    ahead_mesh = [r for r in table if r["diff_mesh_mean_q"] > TIE]
    over_sampler = sum(1 for r in table if r["walker_mean_q"] > r["sampler_mean_q"])
    speed = pl.mean(r["smooth_mean_s"] / r["walker_mean_s"] for r in table if r["walker_mean_s"] > 0)
    polish = polish_summary(table, "polish")
    hops = polish_summary(table, "hops")
    top = polish_summary(table, "screened")
    return ("With the joint polish (`--polish`), the walker's mean Q is level with or above the "
            "smooth baseline's on %s and above the smooth grasps moved onto the mesh on %s; its "
            "episodes take %.1f times the walk alone. With %d hops (`--polish-hops %d`): level "
            "with or above the smooth baseline on %s, above the smooth grasps on the mesh on %s, "
            "%.1f times the walk. "
            % (polish["level"], polish["mesh"], polish["cost"], HOPS, HOPS, hops["level"],
               hops["mesh"], hops["cost"]) +
            "Screening every restart's polish for %d steps and polishing on the best %d of the %d "
            "with up to %s (`--polish-best %d --polish-screen %d --polish-hops %d`): level "
            "with or above the smooth baseline on %s, above the smooth grasps on the mesh on %s, "
            "%.1f times the walk. "
            % (SCREEN, BEST, pl.PAPER_R, SCREEN_HOPS_TEXT, BEST, SCREEN, SCREEN_HOPS,
               top["level"], top["mesh"], top["cost"]) +
            "From the same starting grasps, the triangle walker ends with a higher mean Q than the "
            "patch-restricted smooth optimiser on %d of %d objects (%s; behind on %s) and is ahead "
            "in %d of %d paired episodes (behind in %d); with the smooth grasps moved onto the mesh "
            "the walker's mean is higher on %d of %d objects; it beats the random sampler at equal "
            "evaluations on %d of %d objects, and the smooth baseline's episodes take %.1f times "
            "the walker's on average."
            % (len(ahead), len(table), names(ahead), names(behind), wins, pairs, losses,
               len(ahead_mesh), len(table), over_sampler, len(table), speed))


def gap_table(table):
    """Every method's mean gap to the best known Q (best_known.md), in % of it: on the mesh, the
    walker's surface, and on any surface."""
    if all(r["best_known_q"] != r["best_known_q"] for r in table):
        return ("\n*No best known Q (`./reproduce best_known` writes paper_figures/"
                "best_known.json).*\n")
    mean = lambda key: pl.mean(r[key] for r in table)
    mesh_methods = ("walker", "polish", "hops", "screened", "smooth_mesh", "sampler")
    rows_mesh = [[common.DISPLAY_NAMES[r["object"]], common.fmt(r["best_known_mesh_q"])]
                 + ["%.1f%%" % r[m + "_mesh_gap"] for m in mesh_methods] for r in table]
    rows_mesh.append(["Mean", ""] + ["%.1f%%" % mean(m + "_mesh_gap") for m in mesh_methods])
    all_methods = ("walker", "polish", "hops", "screened", "smooth", "smooth_mesh", "sampler")
    rows_all = [[common.DISPLAY_NAMES[r["object"]], common.fmt(r["best_known_q"]),
                 "%.1f%%" % gap(r["best_known_mesh_q"], r["best_known_q"])]
                + ["%.1f%%" % r[m + "_gap"] for m in all_methods] for r in table]
    rows_all.append(["Mean", "", "%.1f%%" % pl.mean(gap(r["best_known_mesh_q"], r["best_known_q"])
                                                   for r in table)]
                    + ["%.1f%%" % mean(m + "_gap") for m in all_methods])
    return ("\n## Gap to the best known Q\n\nMean Q below the best known Q of the object, in % of "
            "it. The best known Q is an upper reference, not the proven optimum: the best of 1000 "
            "polished restarts with hops and the smooth baseline's episodes (best_known.md), or "
            "of this table's episodes when higher.\n\n"
            "On the mesh, the surface the walker plans on (the best grasp of the mesh found, the "
            "smooth baseline's moved onto the mesh among them): the optimisers' own gap.\n\n"
            + common.markdown_table(["Object", "Best known Q on the mesh", "Walker",
                                     "Walker + polish", "Walker + polish + hops",
                                     "Walker + screened polish of the best %d" % BEST,
                                     "Smooth on mesh", "Sampler"], rows_mesh)
            + "\n\nOn any surface (the smooth baseline's analytic patches included, whose Q on "
            "the curved objects no grasp of the mesh reaches; \"discretisation\" is the best "
            "known Q on the mesh below it):\n\n"
            + common.markdown_table(["Object", "Best known Q", "Discretisation", "Walker",
                                     "Walker + polish", "Walker + polish + hops",
                                     "Walker + screened polish of the best %d" % BEST, "Smooth",
                                     "Smooth on mesh", "Sampler"], rows_all) + "\n")


def write(args):
    table = rows(args)
    common.write_csv(os.path.join(args.out_dir, "table5.csv"), HEADER,
                     [[r[h] for h in HEADER] for r in table])
    walker = pl.main_settings(args, "joystick")
    count = episode_count(args)
    md_rows = []
    for r in table:
        md_rows.append([
            common.DISPLAY_NAMES[r["object"]],
            "%s ± %s" % (common.fmt(r["walker_mean_q"]), common.fmt(r["walker_std_q"])),
            "%s ± %s" % (common.fmt(r["polish_mean_q"]), common.fmt(r["polish_std_q"])),
            "%+.4f (%s / %s / %s)" % (r["polish_diff_mean_q"], common.pct(r["polish_ahead"]),
                                      common.pct(r["polish_level"]), common.pct(r["polish_behind"])),
            "%s ± %s" % (common.fmt(r["hops_mean_q"]), common.fmt(r["hops_std_q"])),
            "%+.4f (%s / %s / %s)" % (r["hops_diff_mean_q"], common.pct(r["hops_ahead"]),
                                      common.pct(r["hops_level"]), common.pct(r["hops_behind"])),
            "%s ± %s" % (common.fmt(r["screened_mean_q"]), common.fmt(r["screened_std_q"])),
            "%+.4f (%s / %s / %s)" % (r["screened_diff_mean_q"], common.pct(r["screened_ahead"]),
                                      common.pct(r["screened_level"]), common.pct(r["screened_behind"])),
            "%s ± %s" % (common.fmt(r["smooth_mean_q"]), common.fmt(r["smooth_std_q"])),
            "%s ± %s" % (common.fmt(r["smooth_mean_q_mesh"]), common.fmt(r["smooth_std_q_mesh"])),
            "%s ± %s" % (common.fmt(r["sampler_mean_q"]), common.fmt(r["sampler_std_q"])),
            "%+.4f ± %.4f" % (r["diff_mean_q"], r["diff_std_q"]) if count > 1
            else "%+.4f" % r["diff_mean_q"],
            "%s / %s / %s" % (common.pct(r["walker_ahead"]), common.pct(r["level"]),
                              common.pct(r["walker_behind"])),
            "%+.4f ± %.4f" % (r["diff_mesh_mean_q"], r["diff_mesh_std_q"]) if count > 1
            else "%+.4f" % r["diff_mesh_mean_q"],
            "%.3f ± %.3f" % (r["walker_mean_s"], r["walker_std_s"]) if count > 1
            else "%.3f" % r["walker_mean_s"],
            "%.3f" % r["polish_mean_s"],
            "%.3f" % r["hops_mean_s"],
            "%.3f" % r["screened_mean_s"],
            "%.3f ± %.3f" % (r["smooth_mean_s"], r["smooth_std_s"]) if count > 1
            else "%.3f" % r["smooth_mean_s"],
            "%.3f ± %.3f" % (r["sampler_mean_s"], r["sampler_std_s"]) if count > 1
            else "%.3f" % r["sampler_mean_s"],
            "%d / %d / %d" % (round(r["walker_mean_evaluations"]),
                              round(r["smooth_mean_evaluations"]), r["sampler_evaluations"]),
            "%s / %s / %s" % (common.pct(r["smooth_converged"]), common.pct(r["smooth_stalled"]),
                              common.pct(r["smooth_iteration_limit"]))])
    md = ["# Table V: the walker, the smooth baseline on patches, the random sampler (beyond the "
          "paper)\n",
          "Per object, mean ± sample standard deviation over %d episodes (seeds %d..%d%s) of Q "
          "(L1 Ferrari-Canny) and of the time per episode in seconds. Walker: the triangle walker "
          "(Table II's setting and episodes). Walker + polish: the same episodes with `--polish`, "
          "every restart's walk followed by a joint refinement of all contacts on the mesh; "
          "polish - smooth is its paired difference with the smooth baseline. Walker + polish + "
          "hops: the same with `--polish-hops %d`, each ascent followed by up to %d hops (a "
          "contact on an edge put in the face across and the ascent gone on, kept when Q ends "
          "higher). Walker + screened polish of the best %d: the same with `--polish-best %d "
          "--polish-screen %d --polish-hops %d`, once all %d walks have ended every restart's "
          "polish screened for at most %d steps (no hops) and the %d restarts highest after it "
          "polished on to their ends, with up to %s; screened - smooth is its paired "
          "difference. Smooth: `trigrasp smooth`, each of the R restarts "
          "started from the walker's restart start of the same seed, every contact projected "
          "onto the analytic patch of its face and held on it while Ipopt (L-BFGS, %s gradients "
          "of the exact Q, at most %d iterations per restart) maximises Q; best of the R restarts. Smooth Q is Q on the analytic patches; \"on mesh\" "
          "is the same grasp with each contact moved to the nearest point of its patch's mesh "
          "faces, with the face's normal (the object the walker plans on; equal to Smooth Q on "
          "the cube and the C shape, whose patches are their faces). Sampler: the best of E "
          "random grasps, E the "
          "walker's mean evaluation count on the object. Walker - smooth: the per-episode paired "
          "difference of Q (mean ± std) and the share of episodes in which the walker is ahead / "
          "level (within %g) / behind. Smooth times count the projections and Ipopt, not the K "
          "phase that provides the starts. Evaluations: mean Q evaluations per episode (walker / "
          "smooth, including finite differences / sampler). Ipopt: share of restarts that "
          "converged / stalled (a search direction too small, typical at Q's non-smooth optimum) "
          "/ hit the iteration limit.\n"
          % (count, args.seed, args.seed + count - 1,
             "" if count >= 100 else "; fewer than the 100 of Tables II-IV to keep the smooth "
             "baseline's run to minutes on two cores", HOPS, HOPS, BEST, BEST, SCREEN, SCREEN_HOPS,
             pl.PAPER_R, SCREEN, BEST, SCREEN_HOPS_TEXT,
             "Danskin's (analytic)" if args.smooth_gradient == "analytic"
             else "central finite-difference", smooth_settings(args, "joystick")["max_iter"], TIE),
          common.markdown_table(
              ["Object", "Walker Q", "Walker + polish Q", "Polish - smooth (ahead/level/behind)",
               "Walker + polish + hops Q", "Hops - smooth (ahead/level/behind)",
               "Walker + screened polish of the best %d Q" % BEST,
               "Screened - smooth (ahead/level/behind)", "Smooth Q", "Smooth Q on mesh", "Sampler Q", "Walker - smooth",
               "Ahead/level/behind", "Walker - smooth on mesh", "Walker s", "Walker + polish s",
               "Walker + polish + hops s", "Walker + screened polish of the best %d s" % BEST, "Smooth s", "Sampler s", "Evaluations", "Ipopt conv/stall/limit"],
              md_rows),
          "\n" + finding(table) + "\n",
          gap_table(table),
          "\nSettings: %s; Ipopt max_iter %d, tol %g (calibration: %s). Largest distance from a "
          "walker start to its projection on the patch: %.2g m.\n"
          % (pl.settings_summary(args, walker).replace(
              "seeds %d..%d" % (args.seed, args.seed + args.episodes - 1),
              "seeds %d..%d" % (args.seed, args.seed + count - 1)),
             smooth_settings(args, "joystick")["max_iter"], SMOOTH_TOL,
             pl.calibration(args)["source"],
             max(r["max_projection_distance"] for r in table))]
    common.write_text(os.path.join(args.out_dir, "table5.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("table5", write, __doc__, extra_options)
