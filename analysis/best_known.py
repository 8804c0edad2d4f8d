"""The best known grasp per object: an upper reference for Table V's gaps (beyond the paper).

    python3 analysis/best_known.py --root ROOT --trigrasp build/bin/trigrasp [--episodes N ...]

Per object, in Table V's setting (the calibrated mu, m and torque scale; K 100, R 10, 4 fingers):
the walker with the thorough polish (`trigrasp plan --polish-effort thorough`: every restart's walk
polished, each ascent followed by up to 3 hops) over --episodes episodes (seeds S..S+N-1, default
100: 1000 polished restarts from independent starts), and the
smooth baseline's episodes of Table V (its cache; the grasp on the analytic patches, which on the
curved objects is not a grasp of the mesh, and that grasp moved onto the mesh). The best Q any of
them found, with its contacts and where it came from, and the best Q of a grasp of the mesh
(mesh_q), go to OUT/best_known.json and OUT/best_known.md. It is an upper reference, not a proof
of the optimum: a larger budget may find more. Cached like the other targets; Table V reads the
file.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402
import table5  # noqa: E402


def write(args):
    result = {"episodes": args.episodes, "first_seed": args.seed, "objects": {}}
    rows = []
    for obj in common.OBJECTS:
        settings = table5.thorough_settings(args, obj)
        polished = pl.episodes(args, "plan", settings, args.episodes,
                               label="best_known walker + thorough polish %s" % obj)
        best = max(polished, key=lambda r: r["q"])
        entry = {"q": best["q"], "source": "walker + thorough polish", "seed": best["seed"],
                 "polish_best_q": best["q"],
                 "contacts": best["contacts"], "polished_restarts": sum(
                     len(r["restarts"]) for r in polished),
                 "polished_mean_q": pl.mean(r["q"] for r in polished)}
        smooth_count = table5.episode_count(args)
        smooth = table5.smooth_episodes(args, table5.smooth_settings(args, obj), smooth_count)
        best_smooth = max(smooth, key=lambda r: r["q"])
        entry["smooth_best_q"] = best_smooth["q"]
        entry["smooth_best_q_mesh"] = max(r.get("q_mesh", float("-inf")) for r in smooth)
        entry["smooth_episodes"] = smooth_count
        entry["mesh_q"] = max(entry["polish_best_q"], entry["smooth_best_q_mesh"])
        if best_smooth["q"] > entry["q"]:
            entry.update({"q": best_smooth["q"], "source": "smooth (on its patches)",
                          "seed": best_smooth["seed"], "contacts": best_smooth["contacts"]})
        result["objects"][obj] = entry
        rows.append([common.DISPLAY_NAMES[obj], common.fmt(entry["q"]), entry["source"],
                     entry["seed"], common.fmt(entry["mesh_q"]),
                     common.fmt(entry["polish_best_q"]), common.fmt(entry["polished_mean_q"]),
                     common.fmt(entry["smooth_best_q"]), common.fmt(entry["smooth_best_q_mesh"])])
    result["settings"] = pl.settings_summary(args, table5.thorough_settings(args, "joystick"))
    result["code"] = pl.trigrasp_version(args)  # provenance: the .md leaves it out
    common.write_json(os.path.join(args.out_dir, "best_known.json"), result)
    md = ["# The best known grasp per object\n",
          "The best Q found by %d episodes of the walker with `--polish-effort thorough` (seeds "
          "%d..%d, %d polished restarts per object) and by Table V's smooth baseline episodes, "
          "in Table V's setting; on the mesh, the best of the polished grasps and the smooth "
          "grasps moved onto the mesh. An upper reference for the gaps in Table V, not a proof "
          "of the optimum.\n"
          % (args.episodes, args.seed, args.seed + args.episodes - 1,
             pl.PAPER_R * args.episodes),
          common.markdown_table(["Object", "Best known Q", "Found by", "Seed",
                                 "Best known Q on the mesh", "Thorough polish best Q",
                                 "Thorough polish mean Q", "Smooth best Q",
                                 "Smooth best on mesh"], rows),
          "\nSettings: %s.\n" % result["settings"]]
    common.write_text(os.path.join(args.out_dir, "best_known.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("best_known", write, __doc__, table5.extra_options)
