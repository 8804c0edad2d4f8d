#!/usr/bin/env python3
"""Figure 4: the joystick, the C shape and the teapot, rendered side by side.

Reads datasets/meshes/{joystick,c_shape,teapot}.off and writes paper_figures/fig4.png:
matplotlib 3D (Agg), faces shaded by a fixed light (Lambert plus ambient), faces turned away from
the eye hidden, edges drawn, equal aspect, no axes.
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

SHOWN = ["joystick", "c_shape", "teapot"]
BASE_COLOR = np.array([0.62, 0.74, 0.88])
LIGHT = np.array([-0.1, -0.55, 0.83])  # towards the light, world frame
VIEW = {"joystick": (22, -58), "c_shape": (20, -62), "teapot": (24, -64)}  # elevation, azimuth
ZOOM = {"joystick": 1.15, "c_shape": 1.05, "teapot": 1.45}


def shade(normals):
    light = LIGHT / np.linalg.norm(LIGHT)
    intensity = 0.38 + 0.62 * np.clip(normals @ light, 0.0, 1.0)
    colors = np.clip(BASE_COLOR[None, :] * intensity[:, None], 0, 1)
    return np.hstack([colors, np.ones((len(normals), 1))])


def draw(ax, name, vertices, faces):
    elevation, azimuth = np.radians(VIEW[name])
    eye = np.array([np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth),
                    np.sin(elevation)])
    normals = common.face_normals(vertices, faces)
    # Faces turned away from the eye are hidden (the faces point outward), which also spares
    # matplotlib's per-face depth sort the cases it gets wrong.
    # The open teapot shows its inside through the gap at the lid: there the back faces are drawn
    # in a darker tone.
    front = normals @ eye > 0.0
    colors = shade(normals)
    if name == "teapot":
        colors[~front, :3] = BASE_COLOR * 0.30
        front[:] = True
    collection = Poly3DCollection(vertices[faces[front]], facecolors=colors[front],
                                  edgecolors=(0.12, 0.16, 0.22, 0.55), linewidths=0.25)
    ax.add_collection3d(collection)
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    center, half = (lo + hi) / 2, (hi - lo).max() / 2
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), center):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1), zoom=ZOOM[name])
    ax.view_init(*VIEW[name])
    ax.set_axis_off()
    ax.set_title(f"{common.DISPLAY_NAMES[name]} ({len(faces)} triangles)", fontsize=11, pad=0)


def main():
    args = common.parse_args(__doc__.splitlines()[0])
    fig = plt.figure(figsize=(12, 4.4), dpi=150)
    for k, name in enumerate(SHOWN):
        vertices, faces = common.read_off(common.mesh_file(args.root, name))
        ax = fig.add_subplot(1, len(SHOWN), k + 1, projection="3d")
        draw(ax, name, vertices, faces)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.93, wspace=0)
    out = os.path.join(args.out_dir, "fig4.png")
    # No Software entry, so the PNG's bytes do not name the matplotlib version.
    with common.atomic_open(out, "wb") as f:
        fig.savefig(f, format="png", metadata={"Software": None})
    plt.close(fig)
    print(out)


if __name__ == "__main__":
    main()
