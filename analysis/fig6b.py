"""Fig. 6b (beyond the paper): the smooth baseline's contact paths on the joystick, from Fig. 6's start.

    python3 analysis/fig6b.py --root ROOT --trigrasp build/bin/trigrasp [--episodes N --quick ...]

Fig. 6 draws one walker episode of the Tables II-IV setting, chosen by the rule in analysis/fig6.py
(most parts touched, ...); its paths are those of the restart that produced the episode's result.
Here the same seed runs `trigrasp smooth --trace` (Table V's settings), whose restart r starts from
the walker's restart-r start, and the restart with the walker's best index is drawn: the same four
starting contacts, each projected onto its face's patch and held on that patch while Ipopt moves
it. Style as Fig. 6: the mesh in light grey, each contact's path in red, start cyan, end blue; the
walker's path from the same start is shown dashed grey for comparison. Writes OUT/fig6b.png and
OUT/fig6b.csv (method, finger, step, x, y, z, patch, patch label); the smooth record is cached as
RESULTS/fig6b/<settings-hash>.json.
"""

import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import fig6  # noqa: E402
import pipeline as pl  # noqa: E402
import table5  # noqa: E402


def smooth_record(args, seed):
    settings = table5.smooth_settings(args, "joystick")
    settings["first_seed"] = int(seed)
    settings["trace"] = True
    key = pl.settings_key(settings)
    folder = os.path.join(args.results_dir, "fig6b")
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "%s.json" % key)
    record = common.read_json(path)
    if record is None:
        common.write_json(os.path.join(folder, "%s.settings.json" % key), settings)
        cmd = table5.smooth_command(args, settings, None, path, trace=True)
        pl.log("fig6b: smooth baseline on the joystick, seed %d, with --trace" % seed)
        result = subprocess.run(cmd, stdout=subprocess.DEVNULL)
        record = common.read_json(path)
        if result.returncode != 0 or record is None:
            common.fail("the smooth run failed (exit code %d); command: %s"
                        % (result.returncode, " ".join(cmd)))
        pl.RunStats.computed += 1
    else:
        pl.RunStats.cached += 1
    return record


def write(args):
    plt = common.matplotlib_pyplot()
    import numpy as np
    mesh, face_patch, names, _, records = fig6.traced_episodes(args, "fig6b")
    walker = fig6.choose(records, face_patch, names)
    seed = int(walker["seed"])
    smooth = smooth_record(args, seed)
    if abs(smooth["walker"]["q"] - walker["q"]) > 1e-12:
        common.fail("seed %d: the smooth run's walker has q %r, Fig. 6's episode %r: not paired"
                    % (seed, smooth["walker"]["q"], walker["q"]))
    best = int(smooth["walker"]["best_restart"])
    if "best_restart" in walker and int(walker["best_restart"]) != best:
        common.fail("seed %d: best restart %s in the plan record, %d in the smooth record"
                    % (seed, walker["best_restart"], best))
    restart = smooth["restarts"][best]
    paths = [np.array(p, dtype=float) for p in restart["paths"]]
    patches = restart["patches"]
    walker_paths = [np.array([p for p, _ in path], dtype=float)
                    for path in fig6.finger_paths(walker)]
    # The same starts: each smooth start is the walker's start projected onto its patch (as far
    # from it as the facet is from the analytic surface there).
    limit = float(smooth.get("max_projection_distance", 0.0)) + 1e-9
    for finger, (s, w) in enumerate(zip(paths, walker_paths)):
        if np.linalg.norm(s[0] - w[0]) > limit:
            common.fail("seed %d contact %d: the smooth start %s is not the walker's start %s"
                        % (seed, finger + 1, s[0].tolist(), w[0].tolist()))

    rows = []
    for finger, path in enumerate(paths):
        for step, p in enumerate(path):
            rows.append(["smooth", finger + 1, step, p[0], p[1], p[2], patches[finger],
                         names[patches[finger]]])
    for finger, path in enumerate(fig6.finger_paths(walker)):
        for step, (p, f) in enumerate(path):
            patch = face_patch[f] if f is not None else None
            rows.append(["walker", finger + 1, step, p[0], p[1], p[2], patch,
                         names[patch] if patch is not None else None])
    common.write_csv(os.path.join(args.out_dir, "fig6b.csv"),
                     ["method", "finger", "step", "x", "y", "z", "patch", "patch_label"], rows)

    vertices, faces = common.read_off(mesh)
    fig = fig6.draw_paths(plt, vertices, faces, paths, figsize=(11, 5.9), under=walker_paths,
                          under_label="walker's path (Fig. 6)", path_label="smooth path",
                          number_ends=True)
    held = "; ".join("%d on %s" % (i + 1, names[p]) for i, p in enumerate(patches))
    fig.suptitle("Fig. 6b: the smooth baseline (Ipopt on patches) on the joystick from Fig. 6's start "
                 "(seed %d, restart %d): Q %.4f -> %.4f, %s after %d iterations; the walker from "
                 "the same start reached %.4f.\nEach contact stays on its patch: %s"
                 % (seed, best, restart["start_q"], restart["q"], restart["status"],
                    restart["iterations"], walker["q"], held), fontsize=8.5)
    fig.tight_layout()
    common.save_figure(fig, os.path.join(args.out_dir, "fig6b.png"))
    plt.close(fig)


if __name__ == "__main__":
    pl.run_target("fig6b", write, __doc__, table5.extra_options)
