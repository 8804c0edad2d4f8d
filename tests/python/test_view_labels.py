"""`trigrasp view` of a labels file (and trigrasp.view of it): the grasps drawn are the file's best
by the documented key (pfc when robust, then Q under the run's contact type, then the index), each
jaw grasp's gripper boxes sit where the file's transform puts the boxes docs/formats.md states
(fingers and palm, from the run's settings), the mesh is the file's object read with its recorded
units, and a real browser draws the grippers where they project (green positives, red negatives
with --negatives only)."""
import base64
import json
import shutil

import h5py
import numpy as np
import pytest

import trigrasp
from conftest import cli_error, mesh_path, read_off, run_trigrasp
from test_view import page_data, project, rendered_dom, screenshot


def write_off(path, V, F):
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(V), len(F)))
        f.writelines("%r %r %r\n" % tuple(v) for v in V)
        f.writelines("3 %d %d %d\n" % tuple(t) for t in F)


@pytest.fixture(scope="module")
def labelled(tmp_path_factory):
    """The joystick in millimetres labelled by the jaw with robust scores (--units mm), and the
    cube labelled by four fingers without them."""
    root = tmp_path_factory.mktemp("view_labels")
    V, F = read_off(mesh_path("joystick"))
    (root / "jaw").mkdir()
    write_off(root / "jaw" / "joystick_mm.off", V * 1000.0, F)
    run_trigrasp("label", root / "jaw", "--out", root / "jaw_out", "--planner", "plan-jaw",
                 "--units", "mm", "--max-width", 0.08, "--grasps", 40, "--K", 10, "--restarts", 2,
                 "--robust", 8)
    (root / "hand").mkdir()
    shutil.copy(mesh_path("cube"), root / "hand" / "cube.off")
    run_trigrasp("label", root / "hand", "--out", root / "hand_out", "--grasps", 30, "--K", 10,
                 "--restarts", 2)
    return root


def jaw_file(root):
    return root / "jaw_out" / "objects" / "joystick_mm.off.h5"


def hand_file(root):
    return root / "hand_out" / "objects" / "cube.off.h5"


def read(path):
    with h5py.File(path, "r") as f:
        g = {k: v[()] for k, v in f["grasps"].items()}
        info = dict(f["grasps"].attrs)
        settings = dict(f["settings"].attrs)
    return g, info, settings


def expected_order(g, info, positive, k):
    """The documented ranking, computed here: pfc when the file has robust scores, then Q under
    the run's contact type, then the index; NaN last."""
    q = g["q_soft"] if info["contact"] == "soft" else g["q"]
    keys = []
    for i in np.flatnonzero(g["positive"].astype(bool) == positive):
        first = g["pfc"][i] if info["robust_samples"] > 0 else q[i]
        keys.append((-np.nan_to_num(first, nan=-np.inf), -q[i], i))
    return [int(i) for *_, i in sorted(keys)[:k]]


def test_the_top_grasps_by_pfc_then_q(labelled, tmp_path):
    path = jaw_file(labelled)
    g, info, _ = read(path)
    assert info["robust_samples"] == 8 and info["contact"] == "soft"
    positives, negatives = int(g["positive"].sum()), int((1 - g["positive"]).sum())
    assert positives >= 6 and negatives >= 6, (positives, negatives)
    # pfc alone does not decide: some positives share it, and Q breaks the tie.
    assert len(set(g["pfc"][g["positive"] == 1])) < positives
    run_trigrasp("view", path, "--top", 5, "--negatives", "--out", tmp_path / "both.html")
    data = page_data(tmp_path / "both.html")
    drawn = [x["index"] for x in data["grasps"]]
    assert drawn == expected_order(g, info, True, 5) + expected_order(g, info, False, 5)
    assert [x["positive"] for x in data["grasps"]] == [True] * 5 + [False] * 5
    for x in data["grasps"]:
        i = x["index"]
        assert x["pfc"] == g["pfc"][i] and x["q_soft"] == g["q_soft"][i]
        assert x["collision_free"] == bool(g["collision_free"][i])
    # The default: 10 positives (or all there are), no negatives; the page beside the file.
    run_trigrasp("view", path)
    default = page_data(path.with_suffix(".html"))
    assert [x["index"] for x in default["grasps"]] == expected_order(g, info, True, 10)
    assert default["panel"]["ranked_by"] == "pfc, then q_soft"
    assert default["panel"]["positives"] == positives


def test_n_fingers_are_ranked_by_q_and_drawn_as_contacts(labelled, tmp_path):
    path = hand_file(labelled)
    g, info, _ = read(path)
    assert info["robust_samples"] == 0 and info["contact"] == "hard"
    run_trigrasp("view", path, "--top", 4, "--negatives", "--out", tmp_path / "hand.html")
    data = page_data(tmp_path / "hand.html")
    drawn = [x["index"] for x in data["grasps"]]
    assert drawn == expected_order(g, info, True, 4) + expected_order(g, info, False, 4)
    assert len(drawn) == 8
    for x in data["grasps"]:
        assert "gripper" not in x
        assert np.array_equal([c["p"] for c in x["contacts"]], g["contacts"][x["index"]])
        assert np.array_equal([c["n"] for c in x["contacts"]], g["normals"][x["index"]])
    assert data["panel"]["ranked_by"] == "q"


def documented_boxes(settings):
    """The gripper's boxes in the grasp frame as docs/formats.md ("Grasp frames") states them,
    without the path in: (lowest corner, highest corner), the fingers then the palm."""
    W, D = settings["jaw_max_width"], settings["jaw_finger_depth"]
    A, T = settings["jaw_finger_width"], settings["jaw_finger_thickness"]
    L, B, H = settings["jaw_palm_length"], settings["jaw_palm_width"], settings["jaw_palm_depth"]
    half = max(L / 2, W / 2 + T)
    return [(np.array([-W / 2 - T, -A / 2, -D / 2]), np.array([-W / 2, A / 2, D / 2])),
            (np.array([W / 2, -A / 2, -D / 2]), np.array([W / 2 + T, A / 2, D / 2])),
            (np.array([-half, -B / 2, -D / 2 - H]), np.array([half, B / 2, -D / 2]))]


def corners(lo, hi):
    return np.array([[(hi if k >> a & 1 else lo)[a] for a in range(3)] for k in range(8)])


def page_boxes(grasp):
    """The page's boxes of a grasp as world corners (the viewer's BoxGeometry of `size` about the
    origin, moved by the row-major `matrix`)."""
    out = []
    for b in grasp["gripper"]["fingers"] + [grasp["gripper"]["palm"]]:
        M = np.array(b["matrix"]).reshape(4, 4)
        local = corners(-np.array(b["size"]) / 2, np.array(b["size"]) / 2)
        out.append(local @ M[:3, :3].T + M[:3, 3])
    return out


def test_the_gripper_boxes_are_where_the_transform_puts_them(labelled, tmp_path):
    path = jaw_file(labelled)
    g, _, settings = read(path)
    assert settings["jaw_palm_width"] > 0  # the default gripper has a palm
    run_trigrasp("view", path, "--top", 6, "--negatives", "--out", tmp_path / "boxes.html")
    data = page_data(tmp_path / "boxes.html")
    assert len(data["grasps"]) == 12
    for x in data["grasps"]:
        T = g["transforms"][x["index"]]
        assert np.array_equal(T[3], [0, 0, 0, 1])
        for got, (lo, hi) in zip(page_boxes(x), documented_boxes(settings)):
            want = corners(lo, hi) @ T[:3, :3].T + T[:3, 3]
            assert np.allclose(got, want, atol=1e-12, rtol=0), np.abs(got - want).max()
        # The contacts lie on the fingers' inner faces' midplane: at the frame's +-width/2.
        ends = T[:3, 3] + np.outer([-0.5, 0.5], g["width"][x["index"]] * T[:3, 0])
        assert np.allclose(ends, g["contacts"][x["index"]], atol=1e-9)


def test_the_mesh_is_the_files_object_with_its_units(labelled, tmp_path):
    """The joystick's millimetre file, found from object/label_root and object/file and scaled
    by object/scale (0.001): the page's mesh is the joystick in metres."""
    path = jaw_file(labelled)
    with h5py.File(path, "r") as f:
        assert f["object"].attrs["units"] == "mm" and f["object"].attrs["scale"] == 0.001
        assert f["object"].attrs["label_root"] == str(labelled / "jaw")
    run_trigrasp("view", path, "--out", tmp_path / "mesh.html")
    data = page_data(tmp_path / "mesh.html")
    V = np.frombuffer(base64.b64decode(data["vertices"]), np.float32).reshape(-1, 3)
    metres, _ = read_off(mesh_path("joystick"))
    assert V.shape == metres.shape
    assert np.abs(V - metres).max() < 1e-6 * np.abs(metres).max()
    # The mesh given explicitly gives the same page; another mesh is refused.
    run_trigrasp("view", labelled / "jaw" / "joystick_mm.off", path, "--out",
                 tmp_path / "given.html")
    assert (tmp_path / "given.html").read_text() == (tmp_path / "mesh.html").read_text()
    message = cli_error("view", mesh_path("cube"), path)
    assert message.startswith("%s: labelled on a mesh with hash " % path)
    assert message.endswith("(another mesh)")


def test_a_moved_mesh_is_asked_for(labelled, tmp_path):
    copy = tmp_path / "copy.h5"
    with h5py.File(jaw_file(labelled), "r") as src, h5py.File(copy, "w") as dst:
        for k, v in src.attrs.items():
            dst.attrs[k] = v
        for name in src:
            src.copy(name, dst)
        dst["object"].attrs["label_root"] = str(tmp_path / "elsewhere")
    message = cli_error("view", copy)
    assert message.startswith("%s: its mesh cannot be read (%s: " % (
        copy, tmp_path / "elsewhere" / "joystick_mm.off")), message
    assert message.endswith("); give it: trigrasp view MESH %s" % copy)


def test_an_hdf5_file_that_is_not_labels_is_refused(tmp_path):
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f["x"] = np.arange(3)
    assert cli_error("view", other) == (
        '%s: an HDF5 file but not a trigrasp labels file (no format attribute '
        '"trigrasp-labels")' % other)
    assert cli_error("view", mesh_path("cube"), other).startswith("%s: an HDF5 file" % other)
    text = tmp_path / "text.h5"
    text.write_text("not hdf5\n")
    assert cli_error("view", text) == "%s: not an HDF5 file (a labels file of trigrasp label)" % text
    with pytest.raises(ValueError, match="not a trigrasp labels file"):
        trigrasp.view(str(other))


def test_a_refused_object_has_nothing_to_draw(tmp_path):
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    run_trigrasp("label", tmp_path / "data", "--out", tmp_path / "out", "--grasps", 5)
    path = tmp_path / "out" / "objects" / "broken.off.h5"
    reason = json.loads((tmp_path / "out" / "index.jsonl").read_text())["error"]
    assert cli_error("view", path) == (
        "%s: an object trigrasp label refused (%s): it has no grasps to draw" % (path, reason))


def test_labels_options_are_for_labels_files(tmp_path):
    result = tmp_path / "grasp.json"
    result.write_text(run_trigrasp("plan", mesh_path("cube"), "--K", 5, "--restarts", 1).stdout)
    assert cli_error("view", mesh_path("cube"), result, "--top", 3) == (
        "--top: only for a labels file (HDF5)")
    assert cli_error("view", mesh_path("cube"), result, "--negatives") == (
        "--negatives: only for a labels file (HDF5)")
    assert cli_error("view", tmp_path / "labels.h5") == (
        "%s: cannot read the labels file" % (tmp_path / "labels.h5"))


def test_python_view_is_the_commands_page(labelled, tmp_path):
    path = jaw_file(labelled)
    run_trigrasp("view", path, "--top", 3, "--negatives", "--out", tmp_path / "cli.html")
    page = trigrasp.view(str(path), top=3, negatives=True)
    assert page == (tmp_path / "cli.html").read_text()
    mesh = trigrasp.load(str(labelled / "jaw" / "joystick_mm.off"), units="mm")
    assert trigrasp.view(mesh, path, top=3, negatives=True) == page
    assert trigrasp.view(path, out=str(tmp_path / "py.html"), top=3,
                         negatives=True) == str(tmp_path / "py.html")
    assert (tmp_path / "py.html").read_text() == page
    with pytest.raises(ValueError, match="top: only for a labels file"):
        trigrasp.view(mesh_path("cube"), {"contacts": []}, top=2)


def hull(points):
    """The convex hull of 2-D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(map(tuple, points))
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def silhouettes(data, grasps, shape):
    """Where the boxes of `grasps` project on the screenshot (a boolean mask), grown by 2 px."""
    from matplotlib.path import Path
    height, width = shape[:2]
    left = data["panel_width"]
    ys, xs = np.mgrid[0:height, 0:width]
    pixels = np.column_stack([xs.ravel() + 0.5, ys.ravel() + 0.5])
    mask = np.zeros(height * width, bool)
    for x in grasps:
        for box in page_boxes(x):
            outline = hull([project(c, data["camera"], width - left, height, left) for c in box])
            mask |= Path(outline).contains_points(pixels, radius=4.0) | Path(
                outline[::-1]).contains_points(pixels, radius=4.0)
    return mask.reshape(height, width)


def test_a_browser_draws_the_grippers(labelled, tmp_path):
    path = jaw_file(labelled)
    run_trigrasp("view", path, "--top", 4, "--out", tmp_path / "positives.html")
    run_trigrasp("view", path, "--top", 4, "--negatives", "--out", tmp_path / "both.html")
    for name in ("positives", "both"):
        html = tmp_path / (name + ".html")
        rendered_dom(html)
        data = page_data(html)
        image = screenshot(html, tmp_path).astype(int)
        r, g, b = image[:, :, 0], image[:, :, 1], image[:, :, 2]
        green = (g > r + 40) & (g > b + 20)
        red = (r > g + 60) & (r > b + 60)
        drawn = silhouettes(data, data["grasps"], image.shape)
        positives = silhouettes(data, [x for x in data["grasps"] if x["positive"]], image.shape)
        assert green.sum() > 300, green.sum()
        assert green[~positives].sum() <= 0.01 * green.sum() + 10, (green[~positives].sum(),
                                                                     green.sum())
        if name == "positives":
            assert red.sum() <= 10, red.sum()
        else:
            assert red.sum() > 300, red.sum()
            assert red[~drawn].sum() <= 0.01 * red.sum() + 10


def test_a_browser_draws_the_contacts_of_n_fingers(labelled, tmp_path):
    """Each drawn contact's marker, in its grasp's colour: green or red where the camera sees it,
    pale where the cube hides it (the cube is convex: hidden exactly when its face is turned
    away)."""
    html = tmp_path / "hand.html"
    run_trigrasp("view", hand_file(labelled), "--top", 2, "--negatives", "--out", html)
    rendered_dom(html)
    data = page_data(html)
    image = screenshot(html, tmp_path).astype(int)
    height, width = image.shape[:2]
    left = data["panel_width"]
    camera = data["camera"]
    eye = np.array(camera["position"])
    target = np.array(camera["target"])
    back = (eye - target) / np.linalg.norm(eye - target)
    focal = height / 2 / np.tan(np.radians(camera["fov"]) / 2)
    colours = {(True, True): (0x00, 0xb0, 0x50), (True, False): (0x99, 0xdf, 0xb9),
               (False, True): (0xe0, 0x20, 0x20), (False, False): (0xf3, 0xa6, 0xa6)}
    ys, xs = np.mgrid[0:height, 0:width]
    shown = []
    for g in data["grasps"]:
        for c in g["contacts"]:
            seen = np.dot(c["n"], eye - np.array(c["p"])) > 0
            x, y = project(c["p"], camera, width - left, height, left)
            radius = max(2.0, data["marker_radius"] * focal / ((eye - np.array(c["p"])) @ back))
            disk = (xs - x) ** 2 + (ys - y) ** 2 <= (0.6 * radius) ** 2
            want = np.array(colours[(g["positive"], seen)])
            shown.append((np.abs(image[disk] - want) <= 12).all(axis=1).mean())
    # A marker may lie under another grasp's: most, not all, show their own colour.
    assert len(shown) == 16 and np.mean(np.array(shown) > 0.6) >= 0.75, shown
