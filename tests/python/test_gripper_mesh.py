"""A gripper mesh (`--gripper-mesh`, `--gripper-transform`) in the jaw's collision checks.

The gripper meshes are written here as STL: the default finger and palm boxes exactly, and the
same with a protrusion, square to the gripper's axes or turned. The labels' collision flags are
checked against the boxes' and against an independent test written here (separating axes of a
triangle and a box swept back along -z, its path in; a segment against the triangles for the
fingers' line of action).
"""
import json
import os

import h5py
import numpy as np
import pytest

from conftest import mesh_path, read_off, run_trigrasp

W = 0.08  # --max-width
# The defaults of the jaw (docs/cli.md): fingers D x A x T, palm L x B x H.
D, A, T = 0.04, 0.02, 0.01
L, B, H = 0.2, 0.06, 0.06
OBJECTS = ["cube", "sphere", "teapot", "joystick"]
SCALE = 2.0  # the paper's meshes, about 5 cm, at a hand's size
ARGS = ["--planner", "plan-jaw", "--max-width", W, "--grasps", 60, "--K", 20, "--restarts", 2]


def gripper_boxes():
    """The default gripper's boxes (lowest corner, highest corner) in the grasp frame."""
    half = max(L / 2, W / 2 + T)
    return [((W / 2, -A / 2, -D / 2), (W / 2 + T, A / 2, D / 2)),
            ((-W / 2 - T, -A / 2, -D / 2), (-W / 2, A / 2, D / 2)),
            ((-half, -B / 2, -D / 2 - H), (half, B / 2, -D / 2))]


# Between the fingers, in front of the palm and beside the fingers' plane: a sensor, say.
PROTRUSION = ((-0.03, 0.012, -D / 2), (0.03, 0.03, 0.0))


def box_triangles(lo, hi):
    """The 12 triangles of a box, facing outward."""
    c = np.array([[(hi if k & 1 else lo)[0], (hi if k & 2 else lo)[1], (hi if k & 4 else lo)[2]]
                  for k in range(8)])
    quads = [(0, 4, 6, 2), (1, 3, 7, 5), (0, 1, 5, 4), (2, 6, 7, 3), (0, 2, 3, 1), (4, 5, 7, 6)]
    return [c[[q[0], q[1], q[2]]] for q in quads] + [c[[q[0], q[2], q[3]]] for q in quads]


def write_stl(path, boxes, transform=None, turned=()):
    """An ASCII STL of the boxes, and of the turned boxes (R, lo, hi: the box [lo, hi] of the
    frame whose axes are R's columns), each vertex mapped by the inverse of `transform` (so that
    the transform maps the file back into the grasp frame)."""
    inverse = np.linalg.inv(transform) if transform is not None else np.eye(4)
    lines = ["solid gripper"]
    triangles = [t for lo, hi in boxes for t in box_triangles(lo, hi)]
    triangles += [t @ R.T for R, lo, hi in turned for t in box_triangles(lo, hi)]
    for tri in triangles:
        lines += ["facet normal 0 0 0", " outer loop"]
        for v in tri:
            p = inverse @ np.append(v, 1.0)
            lines.append("  vertex %.17g %.17g %.17g" % tuple(p[:3]))
        lines += [" endloop", "endfacet"]
    lines.append("endsolid gripper")
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp("objects")
    (root / "list.txt").write_text("".join("%s %g\n" % (mesh_path(n), SCALE) for n in OBJECTS))
    return root / "list.txt"


def labels(folder):
    """{object name: its grasps' datasets} of a label folder."""
    out = {}
    for line in (folder / "index.jsonl").read_text().splitlines():
        entry = json.loads(line)
        with h5py.File(folder / entry["file"], "r") as f:
            out[os.path.basename(entry["object"])[:-4]] = {k: v[()] for k, v in f["grasps"].items()}
    return out


def triangle_meets_box(tri, lo, hi):
    """Separating axis test of triangles (M, 3, 3) against the solid box [lo, hi]: True where
    they overlap (touching counts)."""
    centre, half = (np.asarray(lo) + hi) / 2, (np.asarray(hi) - lo) / 2
    v = tri - centre
    e = np.stack([v[:, 1] - v[:, 0], v[:, 2] - v[:, 1], v[:, 0] - v[:, 2]], axis=1)
    axes = [np.broadcast_to(np.eye(3)[k], (len(tri), 3)) for k in range(3)]
    axes.append(np.cross(e[:, 0], e[:, 1]))
    for i in range(3):
        for j in range(3):
            axes.append(np.cross(np.eye(3)[i], e[:, j]))
    overlap = np.ones(len(tri), dtype=bool)
    for a in axes:
        p = np.einsum("mkd,md->mk", v, a)
        r = np.abs(a) @ half
        overlap &= ~((p.min(axis=1) > r) | (p.max(axis=1) < -r))
    return overlap


def triangle_meets_swept_box(tri, lo, hi, d):
    """Separating axis test of triangles (M, 3, 3) against the box [lo, hi] swept along the
    vector d (the box's Minkowski sum with the segment 0..d, a convex polytope): its faces'
    normals (the box's, and its edges crossed with d), the triangle's normal, and the
    triangle's edges crossed with the polytope's edges (the box's and d)."""
    centre, half = (np.asarray(lo) + hi) / 2, (np.asarray(hi) - lo) / 2
    v = tri - centre
    e = np.stack([v[:, 1] - v[:, 0], v[:, 2] - v[:, 1], v[:, 0] - v[:, 2]], axis=1)
    m = len(tri)
    axes = [np.broadcast_to(np.eye(3)[k], (m, 3)) for k in range(3)]
    axes += [np.broadcast_to(np.cross(np.eye(3)[k], d), (m, 3)) for k in range(3)]
    axes.append(np.cross(e[:, 0], e[:, 1]))
    for j in range(3):
        axes.append(np.cross(np.broadcast_to(d, (m, 3)), e[:, j]))
        for i in range(3):
            axes.append(np.cross(np.eye(3)[i], e[:, j]))
    overlap = np.ones(m, dtype=bool)
    for a in axes:
        p = np.einsum("mkd,md->mk", v, a)
        r = np.abs(a) @ half
        s = a @ d  # the sweep moves the box's interval by 0..s
        low, high = -r + np.minimum(0, s), r + np.maximum(0, s)
        overlap &= ~((p.min(axis=1) > high) | (p.max(axis=1) < low))
    return overlap


def segment_meets_triangles(p, q, tri):
    """Whether the segment p..q meets any of the triangles (M, 3, 3) (Moller-Trumbore)."""
    d = q - p
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    h = np.cross(d, e2)
    det = np.einsum("md,md->m", e1, h)
    ok = np.abs(det) > 1e-300
    f = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = p - tri[:, 0]
    u = f * np.einsum("md,md->m", s, h)
    qv = np.cross(s, e1)
    w = f * (qv @ d)
    t = f * np.einsum("md,md->m", e2, qv)
    return bool((ok & (u >= 0) & (w >= 0) & (u + w <= 1) & (t >= 0) & (t <= 1)).any())


def object_triangles(name):
    V, F = read_off(mesh_path(name))
    return (SCALE * V)[F]


def independent_flags(name, g, boxes, margin):
    """Per grasp: (in collision with the boxes grown by margin, with the boxes shrunk by it) as
    seen here; each box swept back along -z by the object's bounding-box diagonal; and whether
    each finger's line from the open jaw to its contact is clear."""
    tri = object_triangles(name)
    reach = np.linalg.norm(tri.reshape(-1, 3).max(axis=0) - tri.reshape(-1, 3).min(axis=0))
    grown, shrunk, clear = [], [], []
    for pose, contacts in zip(g["transforms"], g["contacts"]):
        R, t = pose[:3, :3], pose[:3, 3]
        local = (tri - t) @ R  # into the grasp frame
        hit = []
        for m in (margin, -margin):
            hit.append(any(triangle_meets_box(local, np.array(lo) - m - [0, 0, reach],
                                              np.array(hi) + m).any() for lo, hi in boxes))
        grown.append(hit[0])
        shrunk.append(hit[1])
        a, b = contacts
        x = (b - a) / np.linalg.norm(b - a)
        mid, eps = (a + b) / 2, 1e-7 * reach
        clear.append(np.linalg.norm(b - a) >= W - 2 * eps or not (
            segment_meets_triangles(a - eps * x, mid - W / 2 * x, tri) or
            segment_meets_triangles(b + eps * x, mid + W / 2 * x, tri)))
    return np.array(grown), np.array(shrunk), np.array(clear)


def test_a_gripper_mesh_of_the_boxes_labels_as_the_boxes(dataset, tmp_path):
    stl = write_stl(tmp_path / "boxes.stl", gripper_boxes())
    with_boxes, with_mesh = tmp_path / "boxes", tmp_path / "mesh"
    run_trigrasp("label", dataset, "--out", with_boxes, *ARGS)
    run_trigrasp("label", dataset, "--out", with_mesh, *ARGS, "--gripper-mesh", stl)
    boxes, mesh = labels(with_boxes), labels(with_mesh)
    assert sorted(boxes) == sorted(OBJECTS)
    for name in OBJECTS:
        assert len(boxes[name]["q"]) > 0, name
        for key in ("transforms", "collision_free", "positive", "q_soft"):
            assert np.array_equal(mesh[name][key], boxes[name][key]), (name, key)
    with h5py.File(next((with_mesh / "objects").iterdir()), "r") as f:
        assert f["settings"].attrs["jaw_gripper_mesh_faces"] == 36
        assert (f["settings/jaw_gripper_mesh_transform"][()] == np.eye(4)).all()
    flags = np.concatenate([boxes[n]["collision_free"] for n in OBJECTS]).astype(bool)
    assert flags.any() and not flags.all()  # both kinds among the labels
    # plan-jaw chooses its approach with the same check.
    for name in ("teapot", "joystick"):
        for seed in (1, 2):
            plans = [json.loads(run_trigrasp("plan-jaw", mesh_path(name), "--max-width", W,
                                             "--K", 20, "--restarts", 2, "--seed", seed,
                                             *extra).stdout)
                     for extra in ([], ["--gripper-mesh", stl])]
            for key in ("contacts", "pose", "approach_index", "q"):
                assert plans[0][key] == plans[1][key], (name, seed, key)


def test_a_transform_maps_the_gripper_mesh_into_the_grasp_frame(dataset, tmp_path):
    """The boxes written in another frame (millimetres, turned and moved) with the transform back
    label as the boxes do; as 16 numbers and as a JSON file."""
    c, s = np.cos(0.7), np.sin(0.7)
    M = np.array([[0, -c, s, 0.01], [0, s, c, -0.02], [-1, 0, 0, 0.03], [0, 0, 0, 1]])
    M[:3, :3] *= 0.001  # the file in millimetres
    stl = write_stl(tmp_path / "turned.stl", gripper_boxes(), M)
    (tmp_path / "m.json").write_text(json.dumps(M.tolist()))
    one = [OBJECTS[0]]
    (tmp_path / "one.txt").write_text("%s %g\n" % (mesh_path(one[0]), SCALE))
    reference = tmp_path / "reference"
    run_trigrasp("label", tmp_path / "one.txt", "--out", reference, *ARGS)
    for name, transform in (("numbers", " ".join("%.17g" % x for x in M.ravel())),
                            ("json", str(tmp_path / "m.json"))):
        out = tmp_path / name
        run_trigrasp("label", tmp_path / "one.txt", "--out", out, *ARGS, "--gripper-mesh", stl,
                     "--gripper-transform", transform)
        for key in ("transforms", "collision_free"):
            assert np.array_equal(labels(out)[one[0]][key], labels(reference)[one[0]][key]), key
    # Without the transform the millimetre mesh is a speck: fewer grasps are in collision.
    out = tmp_path / "untransformed"
    run_trigrasp("label", tmp_path / "one.txt", "--out", out, *ARGS, "--gripper-mesh", stl)
    assert labels(out)[one[0]]["collision_free"].sum() > labels(reference)[one[0]][
        "collision_free"].sum()


def test_a_protrusion_flags_grasps_the_boxes_pass(dataset, tmp_path):
    stl = write_stl(tmp_path / "protruding.stl", gripper_boxes() + [PROTRUSION])
    out = tmp_path / "protruding"
    run_trigrasp("label", dataset, "--out", out, *ARGS, "--gripper-mesh", stl)
    caught = 0
    for name, g in labels(out).items():
        flagged = ~g["collision_free"].astype(bool)
        margin = 1e-9
        boxes_grown, boxes_shrunk, clear = independent_flags(name, g, gripper_boxes(), margin)
        all_grown, all_shrunk, _ = independent_flags(name, g, gripper_boxes() + [PROTRUSION],
                                                     margin)
        # Every grasp flagged collision-free is free of the whole gripper, protrusion included...
        assert not (~flagged & (all_shrunk | ~clear)).any(), name
        # ... and every grasp flagged in collision meets the gripper or its line is not clear.
        assert not (flagged & ~all_grown & clear).any(), name
        # The grasps the protrusion alone flags: the boxes pass them.
        caught += int((flagged & clear & ~boxes_grown & all_shrunk).sum())
    assert caught >= 3


@pytest.mark.parametrize("content, message", [
    ("solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n"
     "  vertex 0 1 0\n endloop\nendfacet\nendsolid x\n",
     "--gripper-mesh: gripper_faces must close the gripper mesh (each edge in two faces), got 3 "
     "edges in one face or in more than two"),
])
def test_an_open_gripper_mesh_is_refused(tmp_path, content, message):
    stl = tmp_path / "open.stl"
    stl.write_text(content)
    done = run_trigrasp("plan-jaw", mesh_path("cube"), "--max-width", W, "--gripper-mesh", stl,
                        check=False)
    assert done.returncode == 2
    assert done.stderr == "trigrasp: error: %s\n" % message


@pytest.mark.parametrize("transform, message", [
    ("1 2 3", "--gripper-transform: expected 16 numbers (row by row), got 3"),
    ("1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1",
     "--gripper-transform: gripper_transform must be a finite affine 4x4 (last row 0 0 0 1) with "
     "an invertible 3x3 part"),
])
def test_a_bad_transform_is_one_line(transform, message):
    done = run_trigrasp("plan-jaw", mesh_path("cube"), "--max-width", W, "--gripper-transform",
                        transform, check=False)
    assert done.returncode == 2
    assert done.stderr == "trigrasp: error: %s\n" % message


def rotation(ax, ay):
    cx, sx, cy, sy = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay)
    return np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]]) @ \
        np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])


def test_a_turned_protrusion_is_swept_along_the_approach(dataset, tmp_path):
    """A box turned out of the gripper's axes: its sweep along -z is bounded by the bands of its
    slanted silhouette edges. Checked here by separating axes of the swept box (a convex
    polytope) and each triangle."""
    R = rotation(0.5, 0.35)
    lo, hi = np.array([-0.015, -0.01, -0.012]), np.array([0.015, 0.01, 0.012])
    centre = np.array([0.0, 0.03, 0.035])  # ahead of the fingers, beside their plane, leaning
    turned = (R, lo + R.T @ centre, hi + R.T @ centre)
    stl = write_stl(tmp_path / "turned.stl", gripper_boxes(), turned=[turned])
    two = tmp_path / "two.txt"
    two.write_text("".join("%s %g\n" % (mesh_path(n), SCALE) for n in ("teapot", "sphere", "joystick")))
    out = tmp_path / "turned"
    run_trigrasp("label", two, "--out", out, *ARGS, "--gripper-mesh", stl)
    caught = 0
    for name, g in labels(out).items():
        tri = object_triangles(name)
        flat = tri.reshape(-1, 3)
        reach = np.linalg.norm(flat.max(axis=0) - flat.min(axis=0))
        d = R.T @ np.array([0.0, 0.0, -reach])  # its path in, in its axes
        flagged = ~g["collision_free"].astype(bool)
        boxes_grown, boxes_shrunk, clear = independent_flags(name, g, gripper_boxes(), 1e-9)
        for i, pose in enumerate(g["transforms"]):
            box_frame = ((tri - pose[:3, 3]) @ pose[:3, :3]) @ R  # the turned box's axes
            grown, shrunk = (triangle_meets_swept_box(box_frame, turned[1] - m, turned[2] + m,
                                                      d).any() for m in (1e-9, -1e-9))
            if not flagged[i]:
                assert not (boxes_shrunk[i] or shrunk or not clear[i]), (name, i)
            elif clear[i]:
                assert boxes_grown[i] or grown, (name, i)
            caught += int(flagged[i] and clear[i] and not boxes_grown[i] and shrunk)
    assert caught >= 3
