"""The identification study: which reading of the paper reproduces its Table II.

Candidate readings (READINGS): a Q convention (the metric, m, the torque origin and scale, the
mesh frames) combined with a reading of Algorithm 1 (finger order, step and best scope, restart
start). The paper's sentence "the highest number is always recorded for the fourth contact
point, because the exploration starts from that finger" implies rounds that start with finger 4,
the others following in line 15's random permutation (FOUR_FIRST, `--finger-order 4`); "printed" adds S and Best set once per episode (lines 8-9 as
printed) and restarts that go on from the previous optimum (line 12 as printed).

For each reading, mu is fitted on the cube and the sphere ONLY (they have no reconstruction
ambiguity): a coarse grid (COARSE_EPISODES per cell), then three points around the coarse
optimum (FINE_EPISODES; skipped when even the coarse optimum is beyond HOPELESS_CHI2), each
interpolated linearly; the criterion is the sum of the squared
z-scores of the two means against Table II, z = (ours - paper mean) / paper std. The fitted mu
is then run with 100 episodes (the deciding cell), and the joystick, C shape and teapot are
predicted with PREDICT_EPISODES. Readings on the files' own frames (B) depend on the unknown
native size and origin of the authors' files: a curve of mean Q against the scale s of each file
(torques / (1/s), which equals scaling the file by s about its origin) and the other torque
origins at s = 1 give that sensitivity, for the teapot in both native frames.

Timing: qhull's cost per evaluation under each reading on this machine (`trigrasp quality
--evaluator qhull` on the reading's cube and sphere grasps) against the paper's Table III (about
8.5 s per episode for about 3000 evaluations: 2.8 ms per evaluation). The L-infinity reference
refuses m = 8 (8^4 = 4096 Minkowski points > 1296): m = 4, 5, 6 are measured and the power law
in the number of points extrapolated (marked as an extrapolation).

Best reading: among the readings whose cube and sphere are both within one paper sigma and
whose qhull cost per evaluation is within a factor TIMING_FACTOR of the paper's, the one with the
smallest sum of squared z-scores of the three predictions; when none qualifies, the smallest
cube-and-sphere sum. Writes OUT/fidelity.json, OUT/fidelity.md and OUT/fidelity.png.
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

FOUR_FIRST = "4"
FIXED = {"finger_order": FOUR_FIRST}
PRINTED = {"finger_order": FOUR_FIRST, "step_scope": "episode", "restart_start": "continue"}
RAW = {"torque_origin": "mesh-origin"}

NATIVE = "datasets/meshes/native/"
METRIC_MESHES = {obj: "datasets/meshes/%s.off" % obj for obj in common.OBJECTS}
NATIVE_MESHES = {"joystick": NATIVE + "joystick_construction.off",
                 "c_shape": NATIVE + "c_shape_x25.off",
                 "teapot": NATIVE + "teapot_newell.off",
                 "cube": NATIVE + "cube_unit.off", "sphere": NATIVE + "sphere_unit.off"}
# The other native frame of the teapot (GLUT's: halved and about vertically centred).
TEAPOT_GLUT = NATIVE + "teapot_glut.off"

L1_GRID = [0.5, 0.7, 1.0, 1.4, 2.0]
LINF_GRID = [0.25, 0.35, 0.5, 0.7]


def reading(name, label, metric="l1", cone_edges=8, torque_scale="max_radius", options=None,
            meshes=METRIC_MESHES):
    return {"name": name, "label": label, "metric": metric, "cone_edges": cone_edges,
            "torque_scale": torque_scale, "reading": dict(options or {}), "meshes": meshes,
            "grid": LINF_GRID if metric == "linf" else L1_GRID}


READINGS = [
    reading("default", "trigrasp's default: L1, torques about the centre of mass / largest radius, "
            "m 8, random finger order"),
    reading("default-4first", "the default with finger 4 first in every round", options=FIXED),
    reading("default-printed", "the default with Algorithm 1 as printed (finger 4 first, S and Best "
            "per episode, restarts continue)", options=PRINTED),
    reading("A8", "A: Minkowski sum (L-infinity), m 8, centre of mass / largest radius, 4 first",
            metric="linf", options=FIXED),
    reading("A8-printed", "A with m 8 and Algorithm 1 as printed", metric="linf", options=PRINTED),
    reading("A4", "A: Minkowski sum (L-infinity), m 4, centre of mass / largest radius, 4 first",
            metric="linf", cone_edges=4, options=FIXED),
    reading("B", "B: raw torques in the file's units about the file's origin, L1, m 8, native "
            "frames, 4 first", torque_scale="unit", options=dict(RAW, **FIXED),
            meshes=NATIVE_MESHES),
    reading("B-printed", "B with Algorithm 1 as printed", torque_scale="unit",
            options=dict(RAW, **PRINTED), meshes=NATIVE_MESHES),
]

FIT_OBJECTS = ["cube", "sphere"]
PREDICT_OBJECTS = ["joystick", "c_shape", "teapot"]
COARSE_EPISODES, FINE_EPISODES, PREDICT_EPISODES, CURVE_EPISODES = 10, 20, 20, 5
FINE_STEP = 0.08  # the fine points: the coarse optimum times 1 -+ FINE_STEP
HOPELESS_CHI2 = 9.0  # no fine stage when the coarse optimum's z_cube^2 + z_sphere^2 exceeds it
SCALES = [0.25, 0.354, 0.5, 0.707, 1.0, 1.41, 2.0, 2.83, 4.0]
OTHER_ORIGINS = ["com", "bbox-centre", "bbox-min"]
QUICK = {"grid": 2, "coarse": 1, "fine": 1, "predict": 1, "curve": 1, "scales": [1.0],
         "origins": []}
# Table III: about 8.5 s per episode for about 3000 evaluations (Sec. V-A).
PAPER_SECONDS, PAPER_EVALUATIONS = 8.5, 3000
TIMING_FACTOR = 3.0
QHULL_LINF_LIMIT = 1296
TIMING_GRASPS = 100
TIMING_POINTS = 2500


def paper_row(args, obj):
    return common.paper_values(args.root)["table2"]["rows"][obj]


def z_score(args, obj, value):
    row = paper_row(args, obj)
    return (value - row["mean_q"]) / row["std_q"]


def settings_of(args, r, obj, mu, mesh=None, **overrides):
    params = {"mu": mu, "cone_edges": r["cone_edges"], "metric": r["metric"],
              "torque_scale": r["torque_scale"], "reading": r["reading"]}
    params.update(overrides)
    mesh = os.path.join(args.root, mesh or r["meshes"][obj])
    return pl.planner_settings(args, obj, mesh=mesh, **params)


def run(args, r, obj, mu, count, tag, mesh=None, **overrides):
    settings = settings_of(args, r, obj, mu, mesh, **overrides)
    return pl.episodes(args, "fidelity", settings, count,
                       label="fidelity %s %s %s mu %g" % (r["name"], tag, obj, mu))


def summary(args, obj, records):
    q = [x["q"] for x in records]
    evaluations = [x["evaluations"] for x in records]
    fingers = len(records[0]["triangles_visited"])
    return {"mean_q": pl.mean(q), "std_q": pl.std(q), "z": z_score(args, obj, pl.mean(q)),
            "episodes": len(records), "mean_evaluations": pl.mean(evaluations),
            "median_evaluations": pl.median(evaluations),
            "mean_seconds": pl.mean([x["seconds"] for x in records]),
            "triangles_by_finger": [pl.mean([x["triangles_visited"][f] for x in records])
                                    for f in range(fingers)]}


def round_mu(mu):
    return round(round(mu / 0.005) * 0.005, 3)


def interpolated_optimum(args, points):
    """The mu minimising z_cube^2 + z_sphere^2 with each mean interpolated linearly in mu."""
    mus = sorted(points)
    steps = 200
    candidates = [mus[0] + (mus[-1] - mus[0]) * i / steps for i in range(steps + 1)]
    return min(candidates, key=lambda mu: cost_at(args, mu, points))


def interp(x, xs, ys):
    if x <= xs[0]:
        return ys[0]
    for (x0, y0), (x1, y1) in zip(zip(xs, ys), zip(xs[1:], ys[1:])):
        if x <= x1:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0) if x1 > x0 else y1
    return ys[-1]


def fit(args, r, counts):
    """(fitted mu, the grid's points {mu: {obj: mean}} of both stages, whether at the grid's edge)."""
    grid = r["grid"][::max(1, len(r["grid"]) // counts["grid"])] if args.quick else r["grid"]
    coarse = {mu: {obj: pl.mean([x["q"] for x in run(args, r, obj, mu, counts["coarse"],
                                                        "coarse")])
                   for obj in FIT_OBJECTS} for mu in grid}
    mu0 = interpolated_optimum(args, coarse)
    edge = mu0 <= min(grid) or mu0 >= max(grid)
    if cost_at(args, mu0, coarse) > HOPELESS_CHI2:
        # No mu brings both within reach: a finer grid cannot change the verdict, and the
        # cube's heavy-tailed episodes make it the costliest part of the study.
        return round_mu(mu0), {"coarse": coarse, "fine": {}, "coarse_optimum": mu0}, edge
    fine_mus = sorted({round_mu(mu0 * (1 - FINE_STEP)), round_mu(mu0),
                       round_mu(mu0 * (1 + FINE_STEP))})
    fine = {mu: {obj: pl.mean([x["q"] for x in run(args, r, obj, mu, counts["fine"], "fine")])
                 for obj in FIT_OBJECTS} for mu in fine_mus}
    mu1 = round_mu(interpolated_optimum(args, fine))
    return mu1, {"coarse": coarse, "fine": fine, "coarse_optimum": mu0}, edge


def cost_at(args, mu, points):
    mus = sorted(points)
    return sum(z_score(args, obj, interp(mu, mus, [points[m][obj] for m in mus])) ** 2
               for obj in FIT_OBJECTS)


# ----------------------------------------------------------------------------------------------
# Sensitivity of the readings on the files' own frames: Q against the file's scale and origin


def scale_curves(args, r, mu, counts):
    meshes = dict(r["meshes"], teapot_glut=TEAPOT_GLUT)
    curves = {}
    for name, mesh in meshes.items():
        obj = "teapot" if name == "teapot_glut" else name
        points = []
        for s in counts["scales"]:
            records = run(args, r, obj, mu, counts["curve"], "scale %g" % s, mesh=mesh,
                          torque_scale="%.6g" % (1.0 / s))
            points.append({"scale": s, "mean_q": pl.mean([x["q"] for x in records]),
                           "std_q": pl.std([x["q"] for x in records])})
        origins = {}
        for origin in counts["origins"]:
            records = run(args, r, obj, mu, counts["curve"], "origin %s" % origin, mesh=mesh,
                          reading=dict(r["reading"], torque_origin=origin))
            origins[origin] = pl.mean([x["q"] for x in records])
        curves[name] = {"object": obj, "mesh": mesh, "points": points,
                        "matching_scales": matching_scales(args, obj, points),
                        "other_origins_at_scale_1": origins}
    return curves


def matching_scales(args, obj, points):
    """Scales at which the curve crosses the paper's mean (log-linear interpolation)."""
    target = paper_row(args, obj)["mean_q"]
    found = []
    for a, b in zip(points, points[1:]):
        da, db = a["mean_q"] - target, b["mean_q"] - target
        if da == 0 or da * db < 0:
            t = da / (da - db) if da != db else 0.0
            found.append(round(math.exp(math.log(a["scale"]) + t * (math.log(b["scale"])
                                                                     - math.log(a["scale"]))), 3))
    return found


# ----------------------------------------------------------------------------------------------
# qhull's cost per evaluation under a reading


def quality_lines(r, records, mu, cone_edges):
    lines = []
    for record in records:
        line = {"contacts": [{"face": c["face"], "bary": c["bary"]} for c in record["contacts"]],
                "mu": mu, "cone_edges": cone_edges}
        if r["reading"].get("torque_origin") == "mesh-origin":
            line["torque_origin"] = [0.0, 0.0, 0.0]
        if r["torque_scale"] == "unit":
            line["torque_scale"] = 1.0
        lines.append(json.dumps(line))
    return lines


def qhull_seconds(args, r, mesh, lines, cone_edges):
    """Wall seconds of `trigrasp quality --evaluator qhull` on the lines (one process)."""
    with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as handle:
        handle.write("".join(line + "\n" for line in lines))
    cmd = [args.trigrasp, "quality", "--mesh", os.path.join(args.root, mesh), "--metric",
           r["metric"], "--evaluator", "qhull", "--cone-edges", str(cone_edges), handle.name]
    try:
        start = time.perf_counter()
        result = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        elapsed = time.perf_counter() - start
    finally:
        os.unlink(handle.name)
    if result.returncode != 0:
        common.fail("qhull timing failed: %s" % (result.stderr.strip() or result.stdout[:300]))
    return elapsed


def ms_per_evaluation(args, r, mu, grasps, cone_edges):
    """qhull ms per grasp on the reading's cube and sphere grasps, process start-up subtracted.

    About TIMING_POINTS hull points in all per object (2 to 200 grasps): a hull of 1296
    Minkowski points costs qhull seconds, so the largest are timed on the cube alone."""
    points = cone_edges ** 4 if r["metric"] == "linf" else 4 * cone_edges
    wanted = 2 if args.quick else max(2, min(200, TIMING_POINTS // points))
    objects = FIT_OBJECTS if points <= 256 else FIT_OBJECTS[:1]
    per_object = {}
    for obj in objects:
        lines = quality_lines(r, grasps[obj], mu, cone_edges)
        lines = (lines * (1 + wanted // len(lines)))[:wanted]
        startup = qhull_seconds(args, r, r["meshes"][obj], [], cone_edges)
        elapsed = qhull_seconds(args, r, r["meshes"][obj], lines, cone_edges)
        per_object[obj] = 1000.0 * max(elapsed - startup, 0.0) / len(lines)
    return pl.mean(per_object.values()), per_object


MEASURED = {}  # (metric, m) -> qhull ms per evaluation, for the extrapolation


def qhull_cost(args, r, mu, grasps):
    points = r["cone_edges"] ** 4
    if r["metric"] != "linf" or points <= QHULL_LINF_LIMIT:
        ms, per_object = ms_per_evaluation(args, r, mu, grasps, r["cone_edges"])
        return {"ms_per_evaluation": ms, "per_object": per_object, "extrapolated": False,
                "hull_points": points if r["metric"] == "linf" else 4 * r["cone_edges"]}
    # The hull's cost depends on its points, not on the reading of Algorithm 1: measured once
    # per metric and m in a run (A8 and A8-printed share it).
    measured = {}
    for m in (4, 5, 6):
        if (r["metric"], m) not in MEASURED:
            MEASURED[r["metric"], m] = ms_per_evaluation(args, r, mu, grasps, m)[0]
        measured[m] = MEASURED[r["metric"], m]
    import numpy as np
    xs = np.log([m ** 4 for m in measured])
    ys = np.log([max(v, 1e-6) for v in measured.values()])
    slope, intercept = np.polyfit(xs, ys, 1)
    return {"ms_per_evaluation": float(math.exp(intercept + slope * math.log(points))),
            "extrapolated": True, "measured_ms": {str(m): v for m, v in measured.items()},
            "power_law_exponent": float(slope), "hull_points": points}


# ----------------------------------------------------------------------------------------------
# The study


def study(args, r, counts):
    mu, points, edge = fit(args, r, counts)
    final = {}
    grasps = {}
    for obj in FIT_OBJECTS:
        records = run(args, r, obj, mu, args.episodes, "final")
        final[obj] = summary(args, obj, records)
        grasps[obj] = records[:min(len(records), TIMING_GRASPS)]
    predictions = {obj: summary(args, obj, run(args, r, obj, mu, counts["predict"], "predict"))
                   for obj in PREDICT_OBJECTS}
    if r["meshes"] is NATIVE_MESHES:
        predictions["teapot_glut"] = summary(args, "teapot", run(
            args, r, "teapot", mu, counts["predict"], "predict glut", mesh=TEAPOT_GLUT))
    cost = qhull_cost(args, r, mu, grasps)
    evaluations = pl.mean([final[o]["mean_evaluations"] for o in FIT_OBJECTS])
    median_evaluations = pl.mean([final[o]["median_evaluations"] for o in FIT_OBJECTS])
    paper_ms = 1000.0 * PAPER_SECONDS / PAPER_EVALUATIONS
    params = {"mu": mu, "cone_edges": r["cone_edges"], "metric": r["metric"],
              "torque_scale": r["torque_scale"], "reading": r["reading"]}
    result = {
        "name": r["name"], "label": r["label"], "cli_options": pl.plan_options(params),
        "meshes": {obj: r["meshes"][obj] for obj in common.OBJECTS},
        "mu": mu, "mu_at_grid_edge": edge, "fit_points": {
            stage: {"%g" % m: v for m, v in pts.items()} if isinstance(pts, dict) else pts
            for stage, pts in points.items()},
        "fit": final, "fit_chi2": sum(final[o]["z"] ** 2 for o in FIT_OBJECTS),
        "fits_within_one_sigma": all(abs(final[o]["z"]) <= 1 for o in FIT_OBJECTS),
        "predictions": predictions,
        "prediction_chi2": sum(predictions[o]["z"] ** 2 for o in PREDICT_OBJECTS),
        "qhull": cost,
        "qhull_episode_seconds": cost["ms_per_evaluation"] * evaluations / 1000.0,
        "qhull_median_episode_seconds": cost["ms_per_evaluation"] * median_evaluations / 1000.0,
        "paper_ms_per_evaluation": paper_ms,
        "timing_ratio": paper_ms / cost["ms_per_evaluation"] if cost["ms_per_evaluation"] > 0
        else float("inf"),
    }
    result["timing_consistent"] = 1.0 / TIMING_FACTOR <= result["timing_ratio"] <= TIMING_FACTOR
    if r["meshes"] is NATIVE_MESHES:
        result["scale_curves"] = scale_curves(args, r, mu, counts)
    return result


def choose(results):
    qualified = [x for x in results if x["fits_within_one_sigma"] and x["timing_consistent"]]
    if qualified:
        return min(qualified, key=lambda x: x["prediction_chi2"]), "fits and timing"
    fitting = [x for x in results if x["fits_within_one_sigma"]]
    if fitting:
        return min(fitting, key=lambda x: x["prediction_chi2"]), "fits, no timing-consistent one"
    return min(results, key=lambda x: x["fit_chi2"]), "none fits: the smallest cube/sphere chi2"


def write(args):
    counts = {"coarse": COARSE_EPISODES, "fine": FINE_EPISODES, "predict": PREDICT_EPISODES,
              "curve": CURVE_EPISODES, "scales": SCALES, "origins": OTHER_ORIGINS, "grid": None}
    if args.quick:
        counts = dict(QUICK)
    readings = READINGS[-1:] if args.quick else READINGS  # quick: the cheapest reading
    results = [study(args, r, counts) for r in readings]
    best, rule = choose(results)
    data = {"best_reading": {"cli_options": best["cli_options"], "meshes": best["meshes"]},
            "readings": results}
    if args.quick:
        data["quick"] = True
    common.write_json(os.path.join(args.out_dir, "fidelity.json"), data)
    common.write_text(os.path.join(args.out_dir, "fidelity.md"),
                      markdown(args, results, best, rule, counts))
    figure(args, results, best)


# ----------------------------------------------------------------------------------------------
# Artifacts


def cell(s, digits=3):
    return "%.*f +- %.*f (%+.1f)" % (digits, s["mean_q"], digits, s["std_q"], s["z"])


def markdown(args, results, best, rule, counts):
    L = common.DISPLAY_NAMES
    paper = common.paper_values(args.root)["table2"]["rows"]
    md = ["# Which reading of the paper reproduces its numbers\n",
          "Each reading fixes the Q convention (metric, m, torque origin and scale, mesh frames) "
          "and the reading of Algorithm 1. Its mu is fitted on the **cube and the sphere only** "
          "(coarse grid, %d episodes per cell, then three points around the optimum, %d "
          "episodes, skipped where even the coarse optimum is beyond chi2 %g; each "
          "interpolated linearly; criterion z_cube^2 + z_sphere^2 with z = (ours "
          "- paper mean) / paper std, Table II), then run with %d episodes at the fitted mu. The "
          "joystick, C shape and teapot are predictions (%d episodes each), not fitted. Cells: "
          "mean +- std (z in paper sigmas). Paper: %s.\n"
          % (counts["coarse"], counts["fine"], HOPELESS_CHI2, args.episodes, counts["predict"],
             ", ".join("%s %.4f +- %.4f" % (L[o], paper[o]["mean_q"], paper[o]["std_q"])
                       for o in common.OBJECTS)),
          "## The readings\n",
          common.markdown_table(
              ["Reading", "mu", "Cube", "Sphere", "Fit chi2", "Joystick", "C shape", "Teapot",
               "Pred. chi2"],
              [["%s%s" % (x["name"], " **(best)**" if x is best else ""),
                "%g%s" % (x["mu"], " (grid edge)" if x["mu_at_grid_edge"] else ""),
                cell(x["fit"]["cube"]), cell(x["fit"]["sphere"]), "%.2f" % x["fit_chi2"]]
               + [cell(x["predictions"][o]) for o in PREDICT_OBJECTS]
               + ["%.1f" % x["prediction_chi2"]] for x in results]),
          "\n" + "\n".join("- **%s**: %s. `trigrasp plan MESH %s`" % (
              x["name"], x["label"], " ".join(x["cli_options"])) for x in results) + "\n",
          "## Timing against Table III\n",
          "The paper: about %.1f s per episode for about %d evaluations, %.2f ms per evaluation "
          "with qhull in the authors' code. Ours: `trigrasp quality --evaluator qhull` on the "
          "reading's final cube and sphere grasps on this machine (process start-up subtracted); "
          "episode seconds = that cost x our mean (median) evaluations per episode on the cube "
          "and sphere. Ratio = paper ms / ours; a reading is timing-consistent when the ratio is "
          "within a factor %g (the machines and implementations differ by an unknown factor of "
          "that order).\n" % (PAPER_SECONDS, PAPER_EVALUATIONS,
                              1000.0 * PAPER_SECONDS / PAPER_EVALUATIONS, TIMING_FACTOR),
          common.markdown_table(
              ["Reading", "Hull points", "qhull ms / evaluation", "Ratio", "Mean evaluations",
               "Median evaluations", "qhull s / episode (mean, median)", "Consistent"],
              [[x["name"], x["qhull"]["hull_points"],
                "%.3f%s" % (x["qhull"]["ms_per_evaluation"],
                            " (extrapolated from m 4, 5, 6: %s; exponent %.2f)" % (
                                ", ".join("%.3f" % v for v in x["qhull"]["measured_ms"].values()),
                                x["qhull"]["power_law_exponent"])
                            if x["qhull"]["extrapolated"] else ""),
                "%.2f" % x["timing_ratio"],
                "%.0f" % pl.mean([x["fit"][o]["mean_evaluations"] for o in FIT_OBJECTS]),
                "%.0f" % pl.mean([x["fit"][o]["median_evaluations"] for o in FIT_OBJECTS]),
                "%.2f, %.2f" % (x["qhull_episode_seconds"], x["qhull_median_episode_seconds"]),
                "yes" if x["timing_consistent"] else "no"] for x in results]),
          "\n## Finger order (Table IV's signature) on the cube and the sphere\n",
          "Mean triangles explored by fingers 1-4 in the restart that produced the result.\n",
          common.markdown_table(
              ["Reading", "Finger order", "Cube 1 / 2 / 3 / 4", "Sphere 1 / 2 / 3 / 4"],
              [[x["name"], x["cli_options"][x["cli_options"].index("--finger-order") + 1]
                if "--finger-order" in x["cli_options"] else "random"]
               + [" / ".join("%.2f" % v for v in x["fit"][o]["triangles_by_finger"])
                  for o in FIT_OBJECTS] for x in results])]
    native = [x for x in results if "scale_curves" in x]
    if native:
        md.append("\n## Sensitivity to the unknown native size and origin (readings on the "
                  "files' frames)\n")
        md.append("Mean Q (%d episodes per point) when the file is scaled by s about its origin "
                  "(s = 1: the committed native file); the scales at which the curve crosses "
                  "the paper's mean; and at s = 1 the other torque origins.\n"
                  % counts["curve"])
        for x in native:
            rows = []
            for name, c in x["scale_curves"].items():
                rows.append([name, c["mesh"]] + ["%.3f" % p["mean_q"] for p in c["points"]]
                            + [", ".join("%g" % s for s in c["matching_scales"]) or "none",
                               ", ".join("%s %.3f" % kv for kv in
                                         c["other_origins_at_scale_1"].items())])
            md.append("### %s (mu %g)\n" % (x["name"], x["mu"]))
            md.append(common.markdown_table(
                ["Object", "File"] + ["s %g" % s for s in counts["scales"]]
                + ["Paper mean at s", "Other origins (s 1)"], rows))
            md.append("")
    md.append("![scale curves](fidelity.png)\n")
    md.append("## The best-supported reading\n")
    md.append("Rule: %s (%s). **%s**, mu %g: `%s`, meshes %s.\n"
              % ("among the readings with the cube and the sphere within one paper sigma and a "
                 "timing-consistent qhull cost, the smallest prediction chi2", rule,
                 best["name"], best["mu"], " ".join(best["cli_options"]),
                 ", ".join("%s `%s`" % (o, p) for o, p in best["meshes"].items())))
    md.append(verdict_text(args, results, best))
    return "\n".join(md)


def verdict_text(args, results, best):
    L = common.DISPLAY_NAMES
    fitting = [x["name"] for x in results if x["fits_within_one_sigma"]]
    lines = ["Readings that fit the cube and the sphere within one sigma: %s."
             % (", ".join(fitting) or "none")]
    not_fitting = [x for x in results if not x["fits_within_one_sigma"]]
    for x in not_fitting:
        lines.append("%s does not fit: cube %+.1f sigma, sphere %+.1f sigma at its best mu %g."
                     % (x["name"], x["fit"]["cube"]["z"], x["fit"]["sphere"]["z"], x["mu"]))
    inconsistent = [x for x in results if not x["timing_consistent"]]
    if inconsistent:
        lines.append("Timing rules out %s: qhull would need %s times the paper's %.2f ms per "
                     "evaluation on this machine (the paper's 2012 machine would have to be that "
                     "much faster)." % (", ".join(x["name"] for x in inconsistent),
                                        ", ".join("%.1f" % (1.0 / x["timing_ratio"])
                                                  for x in inconsistent),
                                        best["paper_ms_per_evaluation"]))
    printed = [x for x in results if "--step-scope" in x["cli_options"]]
    if printed and len(printed) < len(results):
        lines.append("Algorithm 1 as printed (S and Best per episode, restarts continue) needs "
                     "a median of %s evaluations per episode on the cube and the sphere, against "
                     "the paper's about %d; the per-restart reading needs %s."
                     % (", ".join("%.0f (%s)" % (pl.mean([x["fit"][o]["median_evaluations"]
                                                          for o in FIT_OBJECTS]), x["name"])
                                  for x in printed), PAPER_EVALUATIONS,
                        ", ".join("%.0f (%s)" % (pl.mean([x["fit"][o]["median_evaluations"]
                                                          for o in FIT_OBJECTS]), x["name"])
                                  for x in results if x not in printed)))
    lines.append("Predictions of the best reading (residual in paper sigmas): %s."
                 % ", ".join("%s %.3f (%+.1f)" % (L[o], best["predictions"][o]["mean_q"],
                                                  best["predictions"][o]["z"])
                             for o in PREDICT_OBJECTS))
    if "scale_curves" in best:
        for name, c in best["scale_curves"].items():
            if c["object"] in PREDICT_OBJECTS:
                lines.append("%s (%s) meets the paper's mean at %s of the file."
                             % (name, c["mesh"], "scale " + ", ".join(
                                 "%g" % s for s in c["matching_scales"])
                                if c["matching_scales"] else "no tested scale"))
    return "\n".join("- " + line for line in lines) + "\n"


def figure(args, results, best):
    plt = common.matplotlib_pyplot()
    paper = common.paper_values(args.root)["table2"]["rows"]
    native = [x for x in results if "scale_curves" in x]
    free = [x for x in results if "scale_curves" not in x]
    fig, axes = plt.subplots(1, len(common.OBJECTS), figsize=(16, 3.6))
    colours = ["tab:red", "tab:orange", "tab:brown", "tab:purple"]
    for ax, obj in zip(axes, common.OBJECTS):
        pm, ps = paper[obj]["mean_q"], paper[obj]["std_q"]
        ax.axhspan(pm - ps, pm + ps, color="0.5", alpha=0.2, label="paper mean +- std")
        ax.axhline(pm, color="0.3", linestyle="--", linewidth=1)
        for x, colour in zip(native, colours):
            for name, c in x["scale_curves"].items():
                if c["object"] != obj:
                    continue
                style = ":" if name == "teapot_glut" else "-"
                ax.plot([p["scale"] for p in c["points"]], [p["mean_q"] for p in c["points"]],
                        style, marker="o", markersize=3, color=colour,
                        label="%s, mu %g%s" % (x["name"], x["mu"],
                                               " (GLUT frame)" if name == "teapot_glut" else ""))
        for x, colour in zip(free, ["tab:blue", "tab:cyan", "tab:green", "tab:olive", "k",
                                    "tab:pink"]):
            value = (x["fit"].get(obj) or x["predictions"].get(obj))["mean_q"]
            ax.axhline(value, color=colour, linewidth=0.9, alpha=0.8,
                       label="%s, mu %g (scale-free)" % (x["name"], x["mu"]))
        ax.set_xscale("log")
        ax.set_xticks([0.25, 0.5, 1, 2, 4])
        ax.set_xticklabels(["0.25", "0.5", "1", "2", "4"])
        ax.set_title("%s%s" % (common.DISPLAY_NAMES[obj],
                               " (fitted)" if obj in FIT_OBJECTS else " (predicted)"))
        ax.set_xlabel("scale s of the native file")
        ax.set_ylabel("mean Q")
        ax.grid(alpha=0.3)
    axes[-1].legend(fontsize=6, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.suptitle("Mean Q against the unknown native scale (readings on the files' frames) and "
                 "the scale-free readings' values; best: %s" % best["name"], fontsize=10)
    fig.tight_layout()
    common.save_figure(fig, os.path.join(args.out_dir, "fidelity.png"))
    plt.close(fig)


if __name__ == "__main__":
    pl.run_target("fidelity", write, __doc__)
