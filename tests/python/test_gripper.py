"""The jaw's gripper, fingers and palm: every labelled grasp flagged collision-free is free of the
mesh by an independent check (a separating-axis test of each box, with its path in, against every
triangle, and the line of action against every triangle, in numpy), and the palm keeps a jaw from
pinching a plate far in from its rim."""
import shutil

import h5py
import numpy as np
import pytest

from conftest import mesh_path, read_off, run_trigrasp


def boxes_of(settings, reach):
    """The gripper's boxes in its frame (lowest and highest corners), as docs/formats.md and
    `plan-jaw --help` state them."""
    W, D = settings["jaw_max_width"], settings["jaw_finger_depth"]
    A, T = settings["jaw_finger_width"], settings["jaw_finger_thickness"]
    out = [(np.array([W / 2, -A / 2, -(D / 2 + reach)]), np.array([W / 2 + T, A / 2, D / 2])),
           (np.array([-W / 2 - T, -A / 2, -(D / 2 + reach)]), np.array([-W / 2, A / 2, D / 2]))]
    if settings["jaw_palm_width"] > 0:
        half = max(settings["jaw_palm_length"] / 2, W / 2 + T)
        B, H = settings["jaw_palm_width"], settings["jaw_palm_depth"]
        out.append((np.array([-half, -B / 2, -(D / 2 + H + reach)]), np.array([half, B / 2, -D / 2])))
    return out


def box_meets(tri, lo, hi, margin):
    """Which triangles (M, 3, 3), in the box's frame, meet the box [lo, hi] shrunk by `margin`:
    the separating axis theorem (the box's axes, the triangle's normal, their 9 cross products)."""
    c, h = (lo + hi) / 2, (hi - lo) / 2 - margin
    v = tri - c
    e = np.stack([v[:, 1] - v[:, 0], v[:, 2] - v[:, 1], v[:, 0] - v[:, 2]], axis=1)  # (M, 3, 3)
    axes = [np.broadcast_to(np.eye(3)[k], (len(v), 3)) for k in range(3)]
    axes.append(np.cross(e[:, 0], e[:, 1]))
    for i in range(3):
        for k in range(3):
            axes.append(np.cross(np.eye(3)[k], e[:, i]))
    meets = np.ones(len(v), dtype=bool)
    for a in axes:
        p = np.einsum("mij,mj->mi", v, a)  # (M, 3) projections of the vertices
        r = np.abs(a) @ h
        meets &= ~((p.min(axis=1) > r + 1e-15) | (p.max(axis=1) < -r - 1e-15))
    return meets


def segment_meets(tri, a, b):
    """Whether the segment from a to b meets any triangle (Moller-Trumbore)."""
    d = b - a
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    h = np.cross(d, e2)
    det = np.einsum("mi,mi->m", e1, h)
    ok = np.abs(det) > 1e-18
    s = a - tri[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.einsum("mi,mi->m", s, h) / det
        q = np.cross(s, e1)
        w = (q @ d) / det
        t = np.einsum("mi,mi->m", e2, q) / det
    return bool((ok & (u >= 0) & (w >= 0) & (u + w <= 1) & (t >= 0) & (t <= 1)).any())


def independent_collision(V, F, settings, T, contacts, bbox_diagonal, margin=1e-9):
    R, origin = T[:3, :3], T[:3, 3]
    tri = (V[F] - origin) @ R  # into the gripper's frame
    for lo, hi in boxes_of(settings, bbox_diagonal):
        if box_meets(tri, lo, hi, margin).any():
            return True
    W = settings["jaw_max_width"]
    a, b = contacts
    x, mid = (b - a) / np.linalg.norm(b - a), (a + b) / 2
    eps = 1e-7 * bbox_diagonal + margin
    if W / 2 - np.linalg.norm(b - a) / 2 > eps:
        if segment_meets(V[F], a - eps * x, mid - W / 2 * x) or \
                segment_meets(V[F], b + eps * x, mid + W / 2 * x):
            return True
    return False


def plate(path, size=0.3, thickness=0.01):
    """A box `thickness` thick along x, `size` along y and z, centred at the origin."""
    h = np.array([thickness, size, size]) / 2
    V = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    F = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1), (2, 3, 7), (2, 7, 6),
         (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    with open(path, "w") as f:
        f.write("OFF\n8 12 0\n")
        f.writelines("%r %r %r\n" % tuple(v) for v in V)
        f.writelines("3 %d %d %d\n" % t for t in F)


@pytest.fixture(scope="module")
def labelled(tmp_path_factory):
    root = tmp_path_factory.mktemp("gripper")
    data = root / "data"
    data.mkdir()
    for name in ("c_shape", "joystick", "teapot"):
        shutil.copy(mesh_path(name), data / (name + ".off"))
    plate(data / "plate.off")
    run_trigrasp("label", data, "--out", root / "palm", "--planner", "plan-jaw", "--max-width",
                 0.08, "--grasps", 60, "--K", 10, "--restarts", 2)
    run_trigrasp("label", data, "--out", root / "fingers", "--planner", "plan-jaw",
                 "--max-width", 0.08, "--grasps", 60, "--K", 10, "--restarts", 2,
                 "--palm-width", 0)
    return root


def read(path):
    with h5py.File(path, "r") as f:
        g = {k: v[()] for k, v in f["grasps"].items()}
        settings = dict(f["settings"].attrs)
        diagonal = np.linalg.norm(f["object/bbox_max"][()] - f["object/bbox_min"][()])
    return g, settings, diagonal


@pytest.mark.parametrize("name", ["c_shape", "joystick", "teapot", "plate"])
def test_every_grasp_flagged_collision_free_is_free_by_an_independent_check(labelled, name):
    V, F = read_off(labelled / "data" / (name + ".off"))
    g, settings, diagonal = read(labelled / "palm" / "objects" / (name + ".off.h5"))
    assert settings["jaw_palm_width"] == 0.06
    free = g["collision_free"].astype(bool)
    assert free.any() and (~free).any()
    found = np.array([independent_collision(V, F, settings, T, c, diagonal)
                      for T, c in zip(g["transforms"], g["contacts"])])
    assert not found[free].any(), np.nonzero(free & found)
    # And the check is not blind: it finds most of the collisions flagged (a box that only
    # touches the mesh is flagged but need not be found with the boxes shrunk by 1e-9).
    assert found[~free].mean() >= 0.9


def test_the_palm_keeps_the_jaw_from_pinching_a_plate_far_in(labelled):
    def deepest(run):
        g, _, _ = read(labelled / run / "objects" / "plate.off.h5")
        across = g["collision_free"].astype(bool) & (g["width"] < 0.02)
        mid = g["transforms"][across, :3, 3]
        # How far in from the rim each pinch across the plate's thickness is.
        return (0.15 - np.abs(mid[:, 1:]).max(axis=1)).max() if len(mid) else 0.0
    # Without a palm the fingers (0.04 deep) reach anywhere across the 1 cm plate; with it the
    # palm, 0.02 behind the contacts, stops at the rim.
    assert deepest("fingers") > 0.05
    assert deepest("palm") <= 0.02 + 1e-9
