"""Grippers: the parallel-jaw planner on the five paper objects, beside the 4-finger planner.

Writes OUT/grippers.md and OUT/grippers.csv. Per object, N episodes of `trigrasp plan-jaw` with an
8 cm jaw (the common research gripper's opening; default fingers: depth 4 cm, width 2 cm,
thickness 1 cm; 8 approach directions; soft contacts with torsion 0.05 rho; each restart's pair
polished) beside the 4-finger planner's episodes of Tables II-IV (4 hard fingers, no hand model,
the same cached episodes), both in the calibrated model of those tables (mu, m and torque scale
of calibration.json) with K 100 and R 10: how often each found a grasp in force closure, its Q,
the jaw's width and which approach it took, and the time per episode.
"""

import os
import sys
from collections import Counter

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

JAW = {"max_width": 0.08, "finger_depth": 0.04, "finger_width": 0.02, "finger_thickness": 0.01,
       "approaches": 8}


def jaw_settings(args, obj):
    settings = pl.planner_settings(args, obj, fingers=2, **pl.calibrated(args))
    settings.update({"command": "plan-jaw", "jaw": dict(JAW), "contact": "soft",
                     "torsion": "0.05rho", "polish": True})
    return settings


def jaw_command(args, settings, episodes, out):
    jaw = settings["jaw"]
    return [args.trigrasp, "plan-jaw", os.path.join(args.root, settings["mesh"]),
            "--max-width", repr(jaw["max_width"]), "--finger-depth", repr(jaw["finger_depth"]),
            "--finger-width", repr(jaw["finger_width"]),
            "--finger-thickness", repr(jaw["finger_thickness"]),
            "--approaches", str(jaw["approaches"]), "--torsion", settings["torsion"],
            "--K", str(settings["K"]), "--restarts", str(settings["restarts"]),
            "--mu", repr(float(settings["mu"])), "--cone-edges", str(settings["cone_edges"]),
            "--torque-scale", settings["torque_scale"], "--seed", str(settings["first_seed"]),
            "--threads", str(args.threads), "--episodes", str(episodes), "--out", out]


def rows(args):
    pl.prefetch(args, [{"experiment": "grippers", "settings": jaw_settings(args, obj),
                        "count": args.episodes, "command": jaw_command}
                       for obj in common.OBJECTS])
    out = []
    for obj in common.OBJECTS:
        jaw = pl.episodes(args, "grippers", jaw_settings(args, obj), args.episodes,
                          label="grippers %s plan-jaw" % obj, command=jaw_command)
        hand = pl.main_episodes(args, obj)
        held = [r for r in jaw if r["force_closure"]]
        found = [r for r in jaw if r["contacts"]]
        approaches = Counter(r["approach_index"] for r in found)
        out.append({
            "object": obj, "episodes": len(jaw),
            "jaw_found": len(found) / len(jaw), "jaw_success": len(held) / len(jaw),
            "jaw_mean_q": pl.mean([r["q"] for r in found]) if found else None,
            "jaw_std_q": pl.std([r["q"] for r in found]) if len(found) > 1 else None,
            "jaw_mean_width": pl.mean([r["width"] for r in found]) if found else None,
            "jaw_min_width": min(r["width"] for r in found) if found else None,
            "jaw_max_width": max(r["width"] for r in found) if found else None,
            "jaw_preferred_approach": approaches.get(0, 0) / len(found) if found else None,
            "jaw_median_s": pl.median([r["seconds"] for r in jaw]),
            "jaw_mean_evaluations": pl.mean([r["evaluations"] for r in jaw]),
            "hand_success": sum(r["force_closure"] for r in hand) / len(hand),
            "hand_mean_q": pl.mean([r["q"] for r in hand]),
            "hand_median_s": pl.median([r["seconds"] for r in hand]),
            "hand_mean_evaluations": pl.mean([r["evaluations"] for r in hand]),
        })
    return out


def cm(metres):
    return "-" if metres is None else "%.2f" % (100 * metres)


def write(args):
    table = rows(args)
    model = pl.calibrated(args)
    header = list(table[0].keys())
    common.write_csv(os.path.join(args.out_dir, "grippers.csv"), header,
                     [[r[h] for h in header] for r in table])
    md = ["# Grippers: a parallel jaw beside four fingertips\n",
          "Per object, %d episodes (seeds %d..%d) of `trigrasp plan-jaw --max-width 0.08` "
          "(two soft contacts, torsion 0.05 rho, on the line the jaw closes along; finger boxes "
          "4 x 2 x 1 cm with their path in checked against every triangle by CGAL's AABB tree; "
          "8 approach directions; each restart's pair polished) beside `trigrasp plan`'s "
          "episodes of Tables II-IV (4 hard fingertips, no hand). Both: mu %g, m %d, torque "
          "scale %s (the calibrated model), K 100, R 10, one thread per episode. \"Held\": a grasp in force closure (for the jaw, with a "
          "collision-free pose). Q is each planner's own model (soft pair, hard four), so the "
          "two Q columns are not one scale.\n"
          % (args.episodes, args.seed, args.seed + args.episodes - 1, model["mu"],
             model["cone_edges"], model["torque_scale"]),
          common.markdown_table(
              ["Object", "Jaw held", "Jaw Q (mean, std)", "Width cm (mean, range)",
               "Preferred approach", "Jaw time (median ms)", "Jaw evaluations",
               "4 fingers held", "4-finger Q", "4-finger time (median ms)"],
              [[common.DISPLAY_NAMES[r["object"]], common.pct(r["jaw_success"]),
                "%s, %s" % (common.fmt(r["jaw_mean_q"]), common.fmt(r["jaw_std_q"])),
                "%s (%s-%s)" % (cm(r["jaw_mean_width"]), cm(r["jaw_min_width"]),
                                cm(r["jaw_max_width"])),
                common.pct(r["jaw_preferred_approach"]) if r["jaw_preferred_approach"] is not None
                else "-",
                "%.1f" % (1000 * r["jaw_median_s"]), common.fmt(r["jaw_mean_evaluations"], 0),
                common.pct(r["hand_success"]), common.fmt(r["hand_mean_q"]),
                "%.1f" % (1000 * r["hand_median_s"])] for r in table]),
          "\n\"Preferred approach\": the share of grasps whose first approach direction (from "
          "outside towards the centre of mass, square to the axis) had room; the others took "
          "the nearest free one of the 8. With the palm behind the fingers (--palm-length, "
          "--palm-width, --palm-depth: about the Franka Hand's), a jaw closes only where its "
          "4 cm fingers reach past the palm: the cube across its 5 cm faces, the sphere on a "
          "chord short of its 8 cm diameter, the C shape, the joystick and the teapot on their "
          "narrower parts (their bodies are wider than the jaw).\n"]
    common.write_text(os.path.join(args.out_dir, "grippers.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("grippers", write, __doc__)
