"""Scaling: planning time per episode against the number of triangles, about 10^2 to 10^6.

Meshes (written here with numpy into RESULTS/scaling/, regenerated only when missing):
- UV spheres of the radius of datasets/meshes/sphere.off with S segments and T stacks,
  2 S (T - 1) triangles: 100, 960, 10 000, 99 856 and 1 000 000 triangles. Each is a finer
  approximation of the same sphere.
- The joystick of datasets/meshes/joystick.off after L = 0..5 rounds of 1-to-4 midpoint
  subdivision (1134 x 4^L triangles, up to 1 161 216). Midpoints are not projected, so the
  refined mesh is the same polyhedron: exact on the planar box faces, and on the cylinder and the
  sphere the same faceted approximation as the original, only with more (coplanar) triangles.
  The patch file is carried over (the four children of a face keep its patch).

Each mesh runs the Tables II-IV setting (K 100, R 10, n 4, calibrated mu, m, torque scale) for 10
episodes (2 with --quick, which also stops at about 10^4 triangles). Time = the record's
"seconds" (planning only; loading and validating the mesh once per batch is not included).
Writes OUT/fig_scaling.png (log-log) and OUT/fig_scaling.csv with the fitted exponent a of
time ~ triangles^a per family.
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

# (segments, stacks): 100, 960 (the paper's sphere size), 10 000, 99 856, 1 000 000 triangles.
SPHERE_SIZES = [(10, 6), (32, 16), (100, 51), (316, 159), (1000, 501)]
JOYSTICK_LEVELS = [0, 1, 2, 3, 4, 5]
EPISODES = 10
QUICK_EPISODES = 2
QUICK_MAX_TRIANGLES = 20000


# ----------------------------------------------------------------------------------------------
# Meshes


def write_off(path, vertices, faces):
    """OFF with 17 significant digits (the coordinates round-trip exactly), atomically."""
    with common.atomic_open(path, "w") as handle:
        handle.write("OFF\n%d %d 0\n" % (len(vertices), len(faces)))
        handle.write(("%.17g %.17g %.17g\n" * len(vertices)) % tuple(vertices.ravel().tolist()))
        handle.write(("3 %d %d %d\n" * len(faces)) % tuple(faces.ravel().tolist()))


def uv_sphere(segments, stacks, radius=1.0, center=(0.0, 0.0, 0.0)):
    """Closed, outward-oriented UV sphere: 2 + segments (stacks - 1) vertices,
    2 segments (stacks - 1) triangles."""
    import numpy as np
    theta = np.pi * np.arange(1, stacks) / stacks
    phi = 2 * np.pi * np.arange(segments) / segments
    st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
    ring = np.stack([st * np.cos(phi)[None, :], st * np.sin(phi)[None, :],
                     np.broadcast_to(ct, (stacks - 1, segments))], axis=-1).reshape(-1, 3)
    vertices = np.vstack([[0.0, 0.0, 1.0], ring, [0.0, 0.0, -1.0]]) * radius + np.asarray(center)
    j = np.arange(segments)
    jn = (j + 1) % segments
    top = np.stack([np.zeros(segments, dtype=np.int64), 1 + j, 1 + jn], axis=1)
    bands = []
    for i in range(stacks - 2):
        a, b = 1 + i * segments + j, 1 + i * segments + jn
        c, d = a + segments, b + segments
        bands += [np.stack([a, c, d], axis=1), np.stack([a, d, b], axis=1)]
    south = len(vertices) - 1
    base = 1 + (stacks - 2) * segments
    bottom = np.stack([np.full(segments, south), base + jn, base + j], axis=1)
    faces = np.vstack([top] + bands + [bottom]).astype(np.int64)
    return vertices, faces


def subdivide(vertices, faces):
    """1-to-4 midpoint subdivision; the children of face f are faces 4f .. 4f + 3."""
    import numpy as np
    nf = len(faces)
    edges = np.stack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]], axis=1).reshape(-1, 2)
    unique, inverse = np.unique(np.sort(edges, axis=1), axis=0, return_inverse=True)
    inverse = inverse.reshape(nf, 3)
    mid = len(vertices) + inverse  # m01, m12, m20
    midpoints = 0.5 * (vertices[unique[:, 0]] + vertices[unique[:, 1]])
    v0, v1, v2 = faces[:, 0], faces[:, 1], faces[:, 2]
    m01, m12, m20 = mid[:, 0], mid[:, 1], mid[:, 2]
    children = np.stack([np.stack([v0, m01, m20], 1), np.stack([v1, m12, m01], 1),
                         np.stack([v2, m20, m12], 1), np.stack([m01, m12, m20], 1)], axis=1)
    return np.vstack([vertices, midpoints]), children.reshape(-1, 3)


def sphere_radius(args):
    path = common.mesh_file(args.root, "sphere")
    if not os.path.isfile(path):
        return 1.0
    import numpy as np
    vertices, _ = common.read_off(path)
    center = 0.5 * (vertices.min(axis=0) + vertices.max(axis=0))
    return float(np.linalg.norm(vertices - center, axis=1).max())


def scaling_meshes(args):
    """[(family, level, triangles, path)], writing missing meshes into RESULTS/scaling/."""
    import numpy as np
    folder = os.path.join(args.results_dir, "scaling", "meshes")
    os.makedirs(folder, exist_ok=True)
    out = []
    radius = sphere_radius(args)
    for segments, stacks in SPHERE_SIZES:
        triangles = 2 * segments * (stacks - 1)
        if args.quick and triangles > QUICK_MAX_TRIANGLES:
            continue
        path = os.path.join(folder, "sphere_s%d_t%d_r%s.off" % (segments, stacks, "%.6g" % radius))
        if not os.path.isfile(path):
            pl.log("writing %s (%d triangles)" % (os.path.basename(path), triangles))
            write_off(path, *uv_sphere(segments, stacks, radius))
        out.append(("sphere", segments, triangles, path))
    source = pl.mesh_path(args, "joystick")
    tag = pl.sha256_file(source)[:10]
    vertices = faces = face_patch = patch_data = None
    for level in JOYSTICK_LEVELS:
        path = os.path.join(folder, "joystick_%s_l%d.off" % (tag, level))
        if vertices is None:
            vertices, faces = common.read_off(source)
            patch_file = pl.patch_path(source)
            patch_data = common.read_json(patch_file) if patch_file else None
            face_patch = np.asarray(patch_data["face_patch"]) if patch_data else None
        else:
            vertices, faces = subdivide(vertices, faces)
            face_patch = np.repeat(face_patch, 4) if face_patch is not None else None
        triangles = len(faces)
        if args.quick and triangles > QUICK_MAX_TRIANGLES:
            break
        if not os.path.isfile(path):
            pl.log("writing %s (%d triangles)" % (os.path.basename(path), triangles))
            if patch_data is not None:
                refined = dict(patch_data)
                refined["face_patch"] = face_patch.tolist()
                common.write_json(os.path.splitext(path)[0] + ".patches.json", refined)
            write_off(path, vertices, faces)
        out.append(("joystick", level, triangles, path))
    return out


# ----------------------------------------------------------------------------------------------


def fit_exponent(triangles, seconds):
    xs = [math.log(t) for t in triangles]
    ys = [math.log(s) for s in seconds]
    if len(xs) < 2:
        return float("nan")
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def write(args):
    plt = common.matplotlib_pyplot()
    count = QUICK_EPISODES if args.quick else EPISODES
    calibrated = pl.calibrated(args)
    rows = []
    for family, level, triangles, path in scaling_meshes(args):
        settings = pl.planner_settings(args, family, mesh=path, **calibrated)
        settings["object"] = "%s_%d" % (family, triangles)
        records = pl.episodes(args, "scaling", settings, count,
                              label="scaling %s %d triangles" % (family, triangles))
        seconds = sorted(r["seconds"] for r in records)
        evaluations = [r["evaluations"] for r in records]
        rows.append({"family": family, "level": level, "triangles": triangles,
                     "episodes": len(records), "mean_s": pl.mean(seconds), "std_s": pl.std(seconds),
                     "median_s": seconds[len(seconds) // 2],
                     "mean_evaluations": pl.mean(evaluations),
                     "mean_us_per_evaluation": 1e6 * sum(seconds) / sum(evaluations),
                     "mean_q": pl.mean([r["q"] for r in records])})
    exponents = {}
    for family in ("sphere", "joystick"):
        fam = [r for r in rows if r["family"] == family]
        exponents[family] = fit_exponent([r["triangles"] for r in fam], [r["mean_s"] for r in fam])
    for r in rows:
        r["fitted_exponent"] = exponents[r["family"]]
    header = ["family", "level", "triangles", "episodes", "mean_s", "std_s", "median_s",
              "mean_evaluations", "mean_us_per_evaluation", "mean_q", "fitted_exponent"]
    common.write_csv(os.path.join(args.out_dir, "fig_scaling.csv"), header,
                     [[r[h] for h in header] for r in rows])

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.9))
    styles = {"sphere": ("tab:blue", "o", "UV spheres"),
              "joystick": ("tab:red", "s", "joystick, midpoint-subdivided")}
    for family, (color, marker, label) in styles.items():
        fam = [r for r in rows if r["family"] == family]
        if not fam:
            continue
        t = [r["triangles"] for r in fam]
        axes[0].errorbar(t, [r["mean_s"] for r in fam],
                         yerr=[r["std_s"] if r["std_s"] == r["std_s"] else 0 for r in fam],
                         color=color, marker=marker, capsize=3, linewidth=1.2,
                         label="%s (slope %.2f)" % (label, exponents[family]))
        axes[1].plot(t, [r["mean_us_per_evaluation"] for r in fam], color=color, marker=marker,
                     linewidth=1.2, label=label)
    axes[0].set_ylabel("planning time per episode (s), mean $\\pm$ std")
    axes[1].set_ylabel("time per grasp evaluation ($\\mu$s)")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("triangles in the mesh")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle("Scaling: time vs mesh size (%d episodes per mesh, K 100, R 10, n 4)" % count,
                 fontsize=10)
    fig.tight_layout()
    common.save_figure(fig, os.path.join(args.out_dir, "fig_scaling.png"))
    plt.close(fig)


if __name__ == "__main__":
    pl.run_target("fig_scaling", write, __doc__)
