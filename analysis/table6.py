"""Table VI (beyond the paper): planning on point clouds instead of meshes.

    python3 analysis/table6.py --root ROOT --trigrasp build/bin/trigrasp [--episodes N --threads N --quick]

Per object and noise level (0, 0.5%, 1%, 2% of the bounding-box diagonal), 10,000 points sampled
from the mesh (one cloud per episode, drawn from the episode's seed), normals estimated with PCL
(k = 16) and oriented outward, the planner run on the cloud (`trigrasp plan-cloud`, K 100, R 10,
4 fingers, the calibrated mu, m and torque scale): mean and standard deviation over the episodes
of q_belief (Q with the estimated normals at the cloud points) and q_true (each contact moved to
the nearest mesh point, with the mesh's normal), next to the triangle walker on the mesh (the
Table II episodes, shared cache).

Size: one cloud episode at 10,000 points costs about 0.1 s of CPU (sampling, PCL normals, the
orientation tree and the planner; 0.08 to 0.13 s over the five objects), so 20 settings x 100
episodes would take under 2 minutes on 2 cores. Unless --episodes is given, the full run uses
CLOUD_EPISODES = 40 cloud episodes per object and noise level (under a minute on 2 cores);
--quick uses 3 episodes at 2,000 points. Raw episodes are cached under results/table6/<settings-hash>.jsonl
(`trigrasp plan-cloud --episodes N --out FILE` resumes them). Writes OUT/table6.md and .csv.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

NOISE_LEVELS = [0.0, 0.005, 0.01, 0.02]
POINTS = 10000
QUICK_POINTS = 2000
NORMAL_K = 16
# Cloud episodes per object and noise level of the full run when --episodes is not given (see the
# module text for the cost); the walker column keeps Table II's episode count.
CLOUD_EPISODES = 40


def cloud_episode_count(args):
    explicit = any(a == "--episodes" or a.startswith("--episodes=") for a in sys.argv[1:])
    return args.episodes if explicit or args.quick else min(args.episodes, CLOUD_EPISODES)


def cloud_settings(args, obj, noise):
    mesh = pl.mesh_path(args, obj)
    return {
        "command": "plan-cloud", "object": obj, "mesh": os.path.relpath(mesh, args.root),
        "mesh_sha256": pl.sha256_file(mesh), "points": QUICK_POINTS if args.quick else POINTS,
        "noise": noise, "k": NORMAL_K, "fingers": pl.PAPER_FINGERS, "K": pl.PAPER_K,
        "restarts": pl.PAPER_R, "metric": "l1", "evaluator": "fast", "convergence": "rounds",
        **pl.calibrated(args), "first_seed": args.seed,
        "quick": bool(args.quick), "code": pl.trigrasp_version(args),
    }


def cloud_command(args, settings, count, out):
    return [args.trigrasp, "plan-cloud", "--from-mesh", os.path.join(args.root, settings["mesh"]),
            "--points", str(settings["points"]), "--noise", repr(float(settings["noise"])),
            "--k", str(settings["k"]), "--fingers", str(settings["fingers"]),
            "--K", str(settings["K"]), "--restarts", str(settings["restarts"]),
            "--metric", settings["metric"], "--evaluator", settings["evaluator"],
            "--convergence", settings["convergence"],
            "--mu", repr(float(settings["mu"])), "--cone-edges", str(settings["cone_edges"]),
            "--torque-scale", str(settings["torque_scale"]), "--seed", str(settings["first_seed"]),
            "--threads", str(args.threads), "--episodes", str(count), "--out", out]


def cloud_episodes(args, settings, count):
    """The records of the wanted seeds, running only the missing ones (the command resumes)."""
    return pl.episodes(args, "table6", settings, count,
                       label="table6 %s noise %g" % (settings["object"], settings["noise"]),
                       command=cloud_command, stem=pl.settings_key(settings))


def rows(args):
    pl.prefetch(args, [{"experiment": "table6", "settings": cloud_settings(args, obj, noise),
                        "count": cloud_episode_count(args), "command": cloud_command,
                        "stem": pl.settings_key(cloud_settings(args, obj, noise))}
                       for obj in common.OBJECTS for noise in NOISE_LEVELS])
    out = []
    for obj in common.OBJECTS:
        walker = [r["q"] for r in pl.main_episodes(args, obj)]
        for noise in NOISE_LEVELS:
            settings = cloud_settings(args, obj, noise)
            records = cloud_episodes(args, settings, cloud_episode_count(args))
            belief = [r["q_belief"] for r in records]
            true = [r["q_true"] for r in records]
            out.append({
                "object": obj, "noise": noise, "points": settings["points"],
                "mean_q_belief": pl.mean(belief), "std_q_belief": pl.std(belief),
                "mean_q_true": pl.mean(true), "std_q_true": pl.std(true),
                "force_closure_true": sum(1 for q in true if q > 0) / len(true),
                "mean_normal_error_deg": pl.mean(r["normal_error"]["mean_deg"] for r in records),
                "flipped_fraction": pl.mean(r["normal_error"]["flipped_fraction"] for r in records),
                "walker_mean_q": pl.mean(walker), "walker_std_q": pl.std(walker),
                "episodes": len(records),
            })
    return out


HEADER = ["object", "noise", "points", "mean_q_belief", "std_q_belief", "mean_q_true",
          "std_q_true", "force_closure_true", "mean_normal_error_deg", "flipped_fraction",
          "walker_mean_q", "walker_std_q", "episodes"]


def write(args):
    table = rows(args)
    common.write_csv(os.path.join(args.out_dir, "table6.csv"), HEADER,
                     [[r[h] for h in HEADER] for r in table])
    points = table[0]["points"] if table else POINTS
    count = table[0]["episodes"] if table else cloud_episode_count(args)
    md = ["# Table VI: planning on point clouds (beyond the paper)\n",
          "Per object and noise level (Gaussian, per coordinate, as a fraction of the mesh's "
          "bounding-box diagonal): %d points sampled from the mesh, one cloud per episode; normals "
          "by PCL (k = %d) oriented outward along a minimum spanning tree; the planner "
          "(Algorithm 1 unchanged) on the cloud. q_belief is Q as the planner sees it (estimated "
          "normals at cloud points), q_true the same grasp on the mesh (each contact moved to the "
          "nearest mesh point, with the mesh's normal). Mean and sample standard deviation over "
          "%d episodes%s; the walker column is the triangle walker on the mesh (Table II's "
          "episodes). Torques about the mesh's centre of mass in both.\n"
          % (points, NORMAL_K, count,
             "" if count == args.episodes else
             " (fewer than Table II's %d; --episodes sets both)" % args.episodes),
          common.markdown_table(
              ["Object", "Noise", "q_belief avg.", "q_belief std.", "q_true avg.", "q_true std.",
               "FC (true)", "Normal err. (deg)", "Flipped", "Walker avg. Q", "Walker std. Q"],
              [[common.DISPLAY_NAMES[r["object"]], "%g%%" % (100 * r["noise"]),
                common.fmt(r["mean_q_belief"]), common.fmt(r["std_q_belief"]),
                common.fmt(r["mean_q_true"]), common.fmt(r["std_q_true"]),
                common.pct(r["force_closure_true"]),
                common.fmt(r["mean_normal_error_deg"], 2), "%.2f%%" % (100 * r["flipped_fraction"]),
                common.fmt(r["walker_mean_q"]), common.fmt(r["walker_std_q"])] for r in table]),
          "\nSettings: n %d, K %d, R %d, mu %g, m %d, torque scale %s (calibration: %s), seeds "
          "%d..%d.\n" % (pl.PAPER_FINGERS, pl.PAPER_K, pl.PAPER_R, pl.calibration(args)["mu"],
                         pl.calibration(args)["cone_edges"], pl.calibration(args)["torque_scale"],
                         pl.calibration(args)["source"], args.seed, args.seed + count - 1)]
    common.write_text(os.path.join(args.out_dir, "table6.md"), "\n".join(md))


if __name__ == "__main__":
    pl.run_target("table6", write, __doc__)
