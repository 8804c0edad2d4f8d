"""Physics: does the paper's Q predict what holds? Every grasp checked by `trigrasp simulate`.

Writes OUT/physics.md, OUT/physics.csv (one row per object and planner), OUT/physics_grasps.csv
(one row per grasp) and OUT/physics.png (Q against the simulated resistance). Per closed paper
object (the teapot is an open mesh: it bounds no volume, so it has no mass and inertia and is not
simulated), 10 seeds (3 with --quick; --episodes N takes fewer) of each planner's episodes, cached as the tables' are:
- walker: `trigrasp plan` in the calibrated model of Tables II-IV (K 100, R 10, 4 hard fingers);
- walker + polish: the same with --polish;
- sampler: `trigrasp sample --evaluations 100` (the best of 100 random grasps), in force closure
  or not (the table counts both; the correlations take those in force closure);
- jaw contacts: `trigrasp plan-jaw`'s two soft contacts of the grippers table, simulated as two
  fingertips;
- jaw held by the jaw: the same plan-jaw grasps simulated with the jaw's finger boxes and palm
  (`--gripper jaw`: closing, lift and shake).
Each grasp: `trigrasp simulate --directions 12 --bisections 6` (12 random wrench directions and
Q's nearest facet's; the other settings the command's defaults: 500 kg/m^3, a total grip of 5
weights, fingertips of min(5 mm, 0.1 x the largest radius)). q_sim_facet is the largest
disturbance held along Q's nearest facet direction over the total grip: at unit total grip the
model says the grasp resists exactly Q there, so q_sim_facet / Q = 1 is a perfect prediction.
"""

import hashlib
import json
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import grippers  # noqa: E402
import pipeline as pl  # noqa: E402

SEEDS = 10
SIMULATE_FLAGS = ["--directions", "12", "--bisections", "6"]
# plan-jaw's records are simulated twice: as two fingertips, so that the jaw's row asks the same
# question of Q as the others', and held by the jaw itself (its finger boxes on their coupled
# slide and its palm, then lifted and shaken), the question a user of the jaw asks.
PLANNER_FLAGS = {"jaw": ["--gripper", "fingertips"], "jaw_hand": ["--gripper", "jaw"]}
SAMPLER_EVALUATIONS = 100
# The factor the bisection's last bracket spans (simulate's --min-load 0.001, --max-load 2).
BRACKET = (2.0 / 0.001) ** (1.0 / 2 ** 6)
PLANNERS = ["walker", "walker_polish", "sampler", "jaw", "jaw_hand"]
# The rows that simulate each grasp once with fingertips (the pooled "all").
AS_FINGERTIPS = ["walker", "walker_polish", "sampler", "jaw"]
PLANNER_NAMES = {"walker": "walker", "walker_polish": "walker + polish",
                 "sampler": "random sampler (best of %d)" % SAMPLER_EVALUATIONS,
                 "jaw": "plan-jaw's contacts (2 soft)",
                 "jaw_hand": "plan-jaw held by the jaw"}


def closed_objects(args):
    objs = []
    for obj in common.OBJECTS:
        info = json.loads(subprocess.run([args.trigrasp, "info", pl.mesh_path(args, obj)],
                                         check=True, capture_output=True, text=True).stdout)
        if info["closed"]:
            objs.append(obj)
    return objs


def planner_records(args, obj, planner, count):
    calibrated = pl.calibrated(args)
    if planner == "walker":
        return pl.episodes(args, "plan", pl.main_settings(args, obj), count)
    if planner == "walker_polish":
        return pl.episodes(args, "plan", pl.main_settings(args, obj, polish=True), count)
    if planner == "sampler":
        return pl.episodes(args, "sample",
                           pl.sampler_settings(args, obj, evaluations=SAMPLER_EVALUATIONS,
                                               **calibrated), count)
    return pl.episodes(args, "grippers", grippers.jaw_settings(args, obj), count,
                       label="physics %s plan-jaw" % obj, command=grippers.jaw_command)


def simulate_binary(args):
    return os.path.join(os.path.dirname(os.path.abspath(args.trigrasp)), "trigrasp-simulate")


def simulated(args, obj, planner, records):
    """The simulate records of these grasps, in their order. Cached per grasp under
    RESULTS/physics/<object>-<planner>-<key>.jsonl, the key hashing the flags, the mesh and the
    trigrasp-simulate binary, each record with the SHA-256 of its grasp's JSON: a run simulates
    only the grasps the file does not hold, so a larger run extends a smaller one."""
    folder = os.path.join(args.results_dir, "physics")
    os.makedirs(folder, exist_ok=True)
    flags = SIMULATE_FLAGS + PLANNER_FLAGS.get(planner, [])
    settings = {"object": obj, "planner": planner, "flags": flags,
                "mesh_sha256": pl.sha256_file(pl.mesh_path(args, obj)),
                "code": pl.sha256_file(simulate_binary(args)), "quick": bool(args.quick)}
    stem = "%s-%s-%s" % (obj, planner, pl.settings_key(settings))
    path = os.path.join(folder, stem + ".jsonl")
    if not os.path.isfile(os.path.join(folder, stem + ".settings.json")):
        common.write_json(os.path.join(folder, stem + ".settings.json"), settings)
    lines = [json.dumps(r, sort_keys=True) for r in records]
    shas = [hashlib.sha256(line.encode()).hexdigest() for line in lines]
    cached = {}
    if os.path.isfile(path):
        with open(path) as handle:
            for line in handle:
                try:
                    r = json.loads(line)
                except ValueError:
                    continue  # a torn last line
                cached[r["grasp_sha256"]] = r
    missing = [i for i, sha in enumerate(shas) if sha not in cached]
    if missing:
        grasps = os.path.join(folder, stem + ".grasps.jsonl")
        common.write_text(grasps, "".join(lines[i] + "\n" for i in missing))
        out = os.path.join(folder, stem + ".out.jsonl")
        cmd = [args.trigrasp, "simulate", pl.mesh_path(args, obj), grasps, *flags,
               "--threads", str(args.threads), "--out", out]
        start = time.time()
        pl.log("physics %s %s: %d of %d grasps cached, simulating %d"
               % (obj, planner, len(records) - len(missing), len(records), len(missing)))
        result = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if result.returncode != 0:
            common.fail("physics %s %s failed: %s; command: %s"
                        % (obj, planner, result.stderr.strip(), " ".join(cmd)))
        # simulate writes one JSON object for a file of one grasp, else JSON Lines.
        with open(out) as handle:
            text = handle.read()
        try:
            new = [json.loads(text)]
        except ValueError:
            new = [json.loads(line) for line in text.splitlines() if line.strip()]
        with open(path, "a") as handle:
            for i, r in zip(missing, new):
                r["grasp_sha256"] = shas[i]
                r.pop("result", None)
                r.pop("grasp", None)
                cached[shas[i]] = r
                handle.write(json.dumps(r, sort_keys=True) + "\n")
        os.remove(out)
        os.remove(grasps)
        pl.log("physics %s %s: %d grasps in %.1f s" % (obj, planner, len(missing),
                                                       time.time() - start))
        pl.RunStats.computed += len(missing)
    pl.RunStats.cached += len(records) - len(missing)
    return [cached[sha] for sha in shas]


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    out = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            out[order[k]] = (i + j) / 2.0 + 1.0
        i = j + 1
    return out


def spearman(x, y):
    """Spearman's rank correlation (ties at their mean rank); None below 3 pairs or without
    spread."""
    if len(x) < 3:
        return None
    rx, ry = ranks(x), ranks(y)
    mx, my = sum(rx) / len(rx), sum(ry) / len(ry)
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    sxx = sum((a - mx) ** 2 for a in rx)
    syy = sum((b - my) ** 2 for b in ry)
    if sxx == 0 or syy == 0:
        return None
    return sxy / math.sqrt(sxx * syy)


def percentile(values, p):
    v = sorted(values)
    if not v:
        return None
    k = (len(v) - 1) * p
    lo, hi = math.floor(k), math.ceil(k)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def force_closure(sim):
    return sim.get("q") is not None and sim["q"] > 0


def settled(sim):
    return sim.get("failed") not in ("contact", "settle", "no_contacts")


def summary(sims):
    fc = [s for s in sims if force_closure(s)]
    paired = [s for s in fc if settled(s) and s.get("q_sim_facet") is not None]
    ratios = [s["q_sim_facet"] / s["q"] for s in paired]
    return {
        "grasps": len(sims),
        "force_closure": len(fc),
        "held": sum(s["held"] for s in sims),
        "held_fc": sum(s["held"] for s in fc),
        "held_not_fc": sum(s["held"] for s in sims if not force_closure(s)),
        "settled_fc": len(paired),
        "rank_q_qsim": spearman([s["q"] for s in paired], [s["q_sim"] for s in paired]),
        "rank_q_facet": spearman([s["q"] for s in paired], [s["q_sim_facet"] for s in paired]),
        "ratio_median": percentile(ratios, 0.5),
        "ratio_p10": percentile(ratios, 0.1),
        "ratio_p90": percentile(ratios, 0.9),
        "median_seconds": percentile([s["seconds"] for s in sims if "seconds" in s], 0.5),
        "max_contact_mm": max([1000 * c["distance"] for s in sims for c in s.get("contacts", [])
                               if c.get("distance") is not None] or [0.0]),
        "penetration_warnings": sum(bool(s.get("penetration_warning")) for s in sims),
    }


def fmt_or_dash(x, form="%.2f"):
    return "-" if x is None else form % x


def figure(args, data):
    plt = common.matplotlib_pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    markers = {"walker": "o", "walker_polish": "s", "sampler": "^", "jaw": "D", "jaw_hand": "x"}
    colours = dict(zip(data.keys(), ["C0", "C1", "C2", "C3", "C4"]))
    top = 0.0
    for obj, by_planner in data.items():
        for planner, sims in by_planner.items():
            pts = [s for s in sims if force_closure(s) and settled(s)]
            if not pts:
                continue
            q = [s["q"] for s in pts]
            top = max([top] + q + [s["q_sim_facet"] for s in pts])
            for ax, key in zip(axes, ("q_sim_facet", "q_sim")):
                ax.scatter(q, [s[key] for s in pts], marker=markers[planner],
                           color=colours[obj], s=18, alpha=0.7,
                           label="%s, %s" % (common.DISPLAY_NAMES[obj], PLANNER_NAMES[planner]))
    for ax, title in zip(axes, ("along Q's nearest facet (q_sim_facet)",
                                "least over all directions (q_sim)")):
        ax.plot([0, top * 1.05], [0, top * 1.05], "k--", lw=0.8)
        ax.set_xlabel("Q (the model)")
        ax.set_ylabel("disturbance held / total grip (MuJoCo)")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=6, loc="upper left", ncol=1)
    fig.tight_layout()
    common.save_figure(fig, os.path.join(args.out_dir, "physics.png"))


def write(args):
    count = min(args.episodes, pl.QUICK_EPISODES if args.quick else SEEDS)
    if not os.path.isfile(simulate_binary(args)):
        common.fail("physics needs trigrasp simulate (apt-get install libmujoco-dev, then build)")
    objs = closed_objects(args)
    data = {}
    for obj in objs:
        data[obj] = {}
        for planner in PLANNERS:
            data[obj][planner] = simulated(args, obj, planner, planner_records(args, obj, planner,
                                                                                count))
    rows = []
    for obj in objs:
        for planner in PLANNERS:
            rows.append({"object": obj, "planner": planner, **summary(data[obj][planner])})
    pooled = {p: summary([s for obj in objs for s in data[obj][p]]) for p in PLANNERS}
    hands = [p for p in PLANNERS if p not in ("jaw", "jaw_hand")]
    fingertips = summary([s for obj in objs for p in hands for s in data[obj][p]])
    everything = summary([s for obj in objs for p in AS_FINGERTIPS for s in data[obj][p]])
    jaw_sims = [s for obj in objs for s in data[obj]["jaw_hand"]]
    jaw_stages = {"grasps": len(jaw_sims),
                  "lift_held": sum(bool(s.get("lift_held")) for s in jaw_sims),
                  "shake_held": sum(bool(s.get("shake_held")) for s in jaw_sims),
                  "failed": {f: sum(s.get("failed") == f for s in jaw_sims)
                             for f in sorted({s.get("failed") for s in jaw_sims
                                              if s.get("failed")})}}
    within = {obj: summary([s for p in ("walker", "walker_polish") for s in data[obj][p]])
              for obj in objs}
    header = list(rows[0].keys())
    common.write_csv(os.path.join(args.out_dir, "physics.csv"), header,
                     [[r[h] for h in header] for r in rows])
    grasp_header = ["object", "planner", "grasp_seed", "q", "q_sim", "q_sim_facet", "held",
                    "failed", "gravity_held", "max_contact_mm", "penetration", "seconds"]
    grasp_rows = []
    for obj in objs:
        for planner in PLANNERS:
            for s in data[obj][planner]:
                grasp_rows.append([obj, planner, s.get("grasp_seed"), s.get("q"), s.get("q_sim"),
                                   s.get("q_sim_facet"), s["held"], s.get("failed") or "",
                                   len(s.get("gravity_held", [])),
                                   max([1000 * c["distance"] for c in s.get("contacts", [])
                                        if c.get("distance") is not None] or [0.0]),
                                   s.get("penetration"), s.get("seconds")])
    common.write_csv(os.path.join(args.out_dir, "physics_grasps.csv"), grasp_header, grasp_rows)
    figure(args, data)

    def share(n, d):
        return "%d/%d" % (n, d)

    table = []
    for r in rows:
        table.append([common.DISPLAY_NAMES[r["object"]], PLANNER_NAMES[r["planner"]],
                      share(r["held"], r["grasps"]),
                      share(r["held_fc"], r["force_closure"]),
                      share(r["held_not_fc"], r["grasps"] - r["force_closure"]),
                      fmt_or_dash(r["rank_q_qsim"]), fmt_or_dash(r["rank_q_facet"]),
                      "%s (%s-%s)" % (fmt_or_dash(r["ratio_median"]), fmt_or_dash(r["ratio_p10"]),
                                      fmt_or_dash(r["ratio_p90"])),
                      fmt_or_dash(r["max_contact_mm"], "%.2f"),
                      fmt_or_dash(r["median_seconds"], "%.1f")])
    pooled_table = []
    for name, s in [(PLANNER_NAMES[p], pooled[p]) for p in PLANNERS] + [
            ("all fingertip planners", fingertips),
            ("all simulated as fingertips", everything)]:
        pooled_table.append([name, share(s["held"], s["grasps"]),
                             share(s["held_fc"], s["force_closure"]),
                             share(s["held_not_fc"], s["grasps"] - s["force_closure"]),
                             str(s["settled_fc"]), fmt_or_dash(s["rank_q_qsim"]),
                             fmt_or_dash(s["rank_q_facet"]),
                             "%s (%s-%s)" % (fmt_or_dash(s["ratio_median"]),
                                             fmt_or_dash(s["ratio_p10"]),
                                             fmt_or_dash(s["ratio_p90"]))])
    within_table = [[common.DISPLAY_NAMES[o], str(within[o]["settled_fc"]),
                     fmt_or_dash(within[o]["rank_q_qsim"]), fmt_or_dash(within[o]["rank_q_facet"]),
                     "%s (%s-%s)" % (fmt_or_dash(within[o]["ratio_median"]),
                                     fmt_or_dash(within[o]["ratio_p10"]),
                                     fmt_or_dash(within[o]["ratio_p90"]))] for o in objs]
    md = ["# Physics: does the paper's Q predict what holds?\n",
          "Every grasp of %d seeds per planner on each closed paper object (%s; the teapot is an "
          "open mesh, which bounds no volume and so has no mass or inertia to simulate), checked "
          "by `trigrasp simulate %s` in MuJoCo: the object a free body of 500 kg/m^3 with its "
          "mesh's inertia, one thin prism per triangle as its collision shape, each contact a "
          "fingertip sphere pressed along -n by a spring, a total grip of 5 weights. A grasp "
          "*holds* when the object stayed put (centre of mass within 0.05 x the largest radius, "
          "turned under 0.1 rad) in the settle and under gravity along each of +-x, +-y, +-z, and "
          "resisted at least 0.01 x the grip along every wrench direction. q_sim is the least "
          "disturbance held over 12 random directions of (force, torque / largest radius) and "
          "Q's nearest facet's, q_sim_facet the one along that facet, each over the total grip; "
          "at unit grip the model predicts q_sim_facet = Q. The walker and walker + polish are "
          "the calibrated model of Tables II-IV (4 hard fingers), the sampler the best of %d "
          "random grasps in that model, the jaw's first row plan-jaw's two soft contacts as "
          "fingertips, its second the same grasps held by the jaw itself (`--gripper jaw`: the "
          "finger boxes closing on a coupled slide with the grip, the palm behind them; after "
          "the gravity tests the object is lifted 0.1 m in 0.5 s and shaken 3 times at 3 Hz by "
          "2 cm, then the wrench test).\n"
          % (count, ", ".join(common.DISPLAY_NAMES[o] for o in objs), " ".join(SIMULATE_FLAGS),
             SAMPLER_EVALUATIONS),
          "## Pooled over the objects\n",
          common.markdown_table(
              ["Planner", "Held", "Held (force closure)", "Held (not in force closure)",
               "Force-closure grasps that settled", "Rank corr. Q, q_sim",
               "Rank corr. Q, q_sim_facet", "q_sim_facet / Q median (10th-90th pct.)"],
              pooled_table),
          "\n## Within one object: the walker's and the polish's grasps\n",
          "Q spans little within one object's planner seeds; whether its ranking still "
          "predicts the simulated ranking is the finer question.\n",
          common.markdown_table(
              ["Object", "Grasps", "Rank corr. Q, q_sim", "Rank corr. Q, q_sim_facet",
               "q_sim_facet / Q median (10th-90th pct.)"], within_table),
          "\n## The jaw's stages\n",
          "Of the %d plan-jaw grasps held by the jaw: %d held the lift, %d the shake too%s.\n"
          % (jaw_stages["grasps"], jaw_stages["lift_held"], jaw_stages["shake_held"],
             "; the others failed at: " + ", ".join("%s %d" % kv for kv in
                                                    jaw_stages["failed"].items())
             if jaw_stages["failed"] else ""),
          "\n## Per object and planner\n",
          common.markdown_table(
              ["Object", "Planner", "Held", "Held (FC)", "Held (not FC)", "Rank corr. Q, q_sim",
               "Rank corr. Q, q_sim_facet", "q_sim_facet / Q (10th-90th)",
               "Largest contact error (mm)", "Median s per grasp"], table),
          "\nEach load is the low end of the bisection's last bracket, which spans a factor of "
          "%.3f (the bracket 0.001-2 times the grip halved 6 times in log scale): a load is low "
          "by up to %.0f%% of itself, so q_sim_facet / Q is too.\n" % (BRACKET, 100 * (1 - 1 / BRACKET)),
          "\"Largest contact error\": the distance between a planned contact and where its "
          "fingertip touched after the settle; for the jaw held by the jaw, to its finger box's deepest "
          "contact, anywhere on the face it presses with, so there it measures the box's size, "
          "not a placement error. The seconds are wall time per grasp on a shared "
          "machine (grasps run two at a time).\n",
          "![Q against the simulated resistance](physics.png)\n"]
    md.append(answer(pooled, fingertips, everything, within))
    common.write_text(os.path.join(args.out_dir, "physics.md"), "\n".join(md))
    common.write_json(os.path.join(args.out_dir, "physics.json"),
                      {"seeds": count, "objects": objs, "pooled": pooled,
                       "fingertips": fingertips, "all": everything, "within": within,
                       "jaw_stages": jaw_stages,
                       "rows": rows})


def answer(pooled, fingertips, everything, within):
    s = fingertips
    lines = ["## The answer\n"]
    lines.append(
        "Over the %d force-closure fingertip grasps that settled (walker, walker + polish and "
        "sampler pooled over the objects), the rank correlation of Q with the simulated "
        "resistance along Q's nearest facet is %s and with q_sim (the least over all "
        "directions) %s; q_sim_facet / Q has a median of %s (10th-90th percentile %s-%s). "
        "%d of %d grasps in force closure held, %d of %d not in force closure."
        % (s["settled_fc"], fmt_or_dash(s["rank_q_facet"]), fmt_or_dash(s["rank_q_qsim"]),
           fmt_or_dash(s["ratio_median"]), fmt_or_dash(s["ratio_p10"]),
           fmt_or_dash(s["ratio_p90"]), s["held_fc"], s["force_closure"], s["held_not_fc"],
           s["grasps"] - s["force_closure"]))
    wc = [w["rank_q_facet"] for w in within.values() if w["rank_q_facet"] is not None]
    if wc:
        lines.append(
            "Within one object's walker and polish grasps the rank correlation along the facet "
            "ranges from %.2f to %.2f: across objects and planners Q sorts grasps by what they "
            "resist; among grasps of nearly equal Q it says less.\n" % (min(wc), max(wc)))
    return "\n".join(lines)


if __name__ == "__main__":
    pl.run_target("physics", write, __doc__)
