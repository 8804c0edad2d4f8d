"""Fig. 6: the paths of the contacts on the joystick during one episode, over the rendered mesh.

Runs the Tables II-IV setting on the joystick with --trace (paths of the restart that produced the
result) and draws one episode: the mesh in light grey, each contact's path in red, its start in
cyan and its end in blue, as in the paper.

Which episode (deterministic): each visited face is mapped through datasets/meshes/
joystick.patches.json to its part by the patch's kind: box (the six planes), cylinder (the stick)
or sphere (the knob). Episodes are ranked by
(1) the number of parts the paths touch, (2) the number of contacts whose own path spans two or
more parts, (3) the number of moves between parts, (4) the number of moves between patches; the
first-ranked episode is drawn, the lowest seed on a tie. Writes OUT/fig6.png and OUT/fig6.csv
(finger, step, x, y, z, face, patch, part), names the episode in OUT/fig6.md, and writes the same
episode as a page to turn in a browser, OUT/fig6.html (`trigrasp view`, self-contained).
"""

import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402


def part_of(label):
    """box, cylinder or sphere from a patch label ("kind:name", or a bare name)."""
    name = label.lower()
    if "cyl" in name:
        return "cylinder"
    if "sph" in name or "ball" in name:
        return "sphere"
    return "box"


def finger_paths(record):
    """Per finger: list of (point, face) from the record's "paths" (start first)."""
    paths = record.get("paths")
    if paths is None:
        common.fail("record of seed %s has no paths (--trace)" % record.get("seed"))
    out = []
    for path in paths:
        if isinstance(path, dict):
            points = path.get("points") or path.get("positions") or path.get("p") or []
            faces = path.get("faces") or [None] * len(points)
            out.append(list(zip(points, faces)))
        else:
            steps = []
            for step in path:
                if isinstance(step, dict):
                    steps.append((step.get("p"), step.get("face")))
                else:
                    steps.append((step, None))
            out.append(steps)
    return out


def episode_score(record, face_patch, names):
    paths = finger_paths(record)
    parts_all, spanning, part_moves, patch_moves = set(), 0, 0, 0
    for path in paths:
        patches = [face_patch[f] for _, f in path if f is not None]
        parts = [part_of(names[p]) for p in patches]
        parts_all.update(parts)
        spanning += len(set(parts)) >= 2
        part_moves += sum(1 for a, b in zip(parts, parts[1:]) if a != b)
        patch_moves += sum(1 for a, b in zip(patches, patches[1:]) if a != b)
    return (len(parts_all), spanning, part_moves, patch_moves, -int(record["seed"]))


def choose(records, face_patch, names):
    return max(records, key=lambda r: episode_score(r, face_patch, names))


def draw_paths(plt, vertices, faces, paths, figsize, under=(), under_label=None,
               path_label="path", number_ends=False):
    """Two views of the mesh with each contact's path (red), start (cyan) and end (blue); `under`
    are paths drawn first, grey and dashed, for comparison."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    fig = plt.figure(figsize=figsize)
    views = [(22, -60), (22, 120)]
    for index, (elev, azim) in enumerate(views):
        ax = fig.add_subplot(1, len(views), index + 1, projection="3d")
        ax.add_collection3d(Poly3DCollection(vertices[faces], facecolor=(0.82, 0.82, 0.82, 0.18),
                                             edgecolor=(0.55, 0.55, 0.55, 0.25), linewidth=0.2))
        for finger, pts in enumerate(under):
            ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "--", color="0.45", linewidth=0.9, zorder=4,
                    label=under_label if finger == 0 else None)
        for finger, pts in enumerate(paths):
            ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-", color="red", linewidth=1.7, zorder=5,
                    label=path_label if finger == 0 else None)
            ax.scatter(*pts[0], color="cyan", s=45, edgecolor="k", linewidth=0.5, zorder=6,
                       depthshade=False, label="start" if finger == 0 else None)
            ax.scatter(*pts[-1], color="blue", s=45, edgecolor="k", linewidth=0.5, zorder=7,
                       depthshade=False, label="end" if finger == 0 else None)
            if number_ends and index == 0:
                ax.text(*pts[-1], " %d" % (finger + 1), fontsize=8, color="blue", zorder=8)
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        ax.set_xlim(lo[0], hi[0]); ax.set_ylim(lo[1], hi[1]); ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(hi - lo)
        ax.view_init(elev=elev, azim=azim)
        ax.set_axis_off()
        if index == 0:
            ax.legend(loc="upper left", fontsize=8)
    return fig


def traced_episodes(args, label):
    """The joystick, its patches and the main run's episodes with their paths (Figs. 6 and 6b)."""
    mesh = pl.mesh_path(args, "joystick")
    face_patch, names = pl.load_patches(mesh)
    if face_patch is None:
        common.fail("%s has no patch file: cannot tell box, cylinder and sphere apart" % mesh)
    settings = pl.main_settings(args, "joystick", trace=True)
    records = pl.episodes(args, "plan", settings, args.episodes, label="%s joystick (trace)" % label)
    return mesh, face_patch, names, settings, records


def write(args):
    plt = common.matplotlib_pyplot()
    import numpy as np
    mesh, face_patch, names, settings, records = traced_episodes(args, "fig6")
    record = choose(records, face_patch, names)
    score = episode_score(record, face_patch, names)
    paths = finger_paths(record)

    rows = []
    for finger, path in enumerate(paths):
        for step, (p, f) in enumerate(path):
            patch = face_patch[f] if f is not None else None
            rows.append([finger + 1, step, p[0], p[1], p[2], f, patch,
                         part_of(names[patch]) if patch is not None else None])
    common.write_csv(os.path.join(args.out_dir, "fig6.csv"),
                     ["finger", "step", "x", "y", "z", "face", "patch", "part"], rows)

    vertices, faces = common.read_off(mesh)
    fig = draw_paths(plt, vertices, faces, [np.array([p for p, _ in path], dtype=float)
                                            for path in paths], figsize=(11, 5.6))
    fig.suptitle("Fig. 6: contact paths on the joystick, episode seed %d (Q = %.4f; parts touched "
                 "%d, contacts crossing parts %d, part moves %d, patch moves %d); two views"
                 % (record["seed"], record["q"], score[0], score[1], score[2], score[3]),
                 fontsize=9)
    fig.tight_layout()
    common.save_figure(fig, os.path.join(args.out_dir, "fig6.png"))
    plt.close(fig)

    part_sequences = []
    for finger, path in enumerate(paths):
        parts = [part_of(names[face_patch[f]]) for _, f in path if f is not None]
        compact = [p for i, p in enumerate(parts) if i == 0 or p != parts[i - 1]]
        part_sequences.append("contact %d: %d locations, %s" % (finger + 1, len(path),
                                                               " -> ".join(compact)))
    md = ("# Fig. 6: the episode drawn\n\nSeed %d of %d joystick episodes (%s), Q = %.4f, "
          "chosen by the rule in analysis/fig6.py: most parts touched, then most contacts "
          "whose path spans parts, then most moves between parts, then between patches, "
          "then lowest seed.\n\n%s\n"
          % (record["seed"], len(records), pl.settings_summary(args, settings), record["q"],
             "\n".join("- " + s for s in part_sequences)))
    common.write_text(os.path.join(args.out_dir, "fig6.md"), md)
    write_page(args, mesh, record)


def write_page(args, mesh, record):
    """OUT/fig6.html: the episode in `trigrasp view`'s page (offline, three.js inlined)."""
    folder = os.path.join(args.results_dir, "fig6")
    os.makedirs(folder, exist_ok=True)
    result = os.path.join(folder, "fig6-seed%d.json" % record["seed"])
    common.write_json(result, record)
    # The mesh as the repository names it (the page shows the name).
    cmd = [args.trigrasp, "view", os.path.relpath(mesh, args.root), result,
           "--out", os.path.join(args.out_dir, "fig6.html")]
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          cwd=args.root)
    if done.returncode != 0:
        common.fail("fig6.html: %s" % (done.stderr.strip() or "exit code %d" % done.returncode))


if __name__ == "__main__":
    pl.run_target("fig6", write, __doc__)
