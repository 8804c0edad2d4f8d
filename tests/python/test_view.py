"""`trigrasp view`: the page is self-contained, and a real browser draws the grasp.

Debian's chromium, headless with SwiftShader's WebGL, loads the page from file:// and takes a
screenshot; the test finds the mesh's colour on a plausible share of the pixels and the contact
markers where the contacts project through the page's own initial camera (computed here from the
camera the page holds): full blue where the camera sees the marker, pale blue where the mesh hides
it, as a ray cast here against the mesh file tells. It reads the page's status after rendering
(no error), the resources it fetched (none) and the panel's text (rounded for reading, while the
page's data keeps the exact values).
"""
import html as html_text
import json
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from conftest import mesh_path, read_off, run_trigrasp as run

CLI = os.environ.get("TRIGRASP_CLI", "build/bin/trigrasp")
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
WIDTH, HEIGHT = 800, 600
# The one URL three.js holds: the XHTML namespace, an identifier passed to createElementNS, never
# fetched (the network log below shows that nothing is).
NAMESPACE = "http://www.w3.org/1999/xhtml"
# The markers' colours (viewer.js's COLOURS): a contact's blue, and its pale blue where the mesh
# hides it. The markers are unlit, so the screenshot holds these exactly.
BLUE, PALE_BLUE = (0, 0, 255), (153, 153, 255)
RED, PALE_RED = (255, 0, 0), (255, 153, 153)  # a path's, likewise


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    """A traced joystick plan and its page."""
    folder = tmp_path_factory.mktemp("view")
    result = folder / "grasp.json"
    result.write_text(run("plan", mesh_path("joystick"), "--trace", "--seed", 3).stdout)
    run("view", mesh_path("joystick"), result)  # default --out: grasp.html beside it
    html = folder / "grasp.html"
    assert html.is_file()
    return html


def page_data(html):
    text = html.read_text()
    match = re.search(r'<script type="application/json" id="trigrasp-data">(.*?)</script>', text,
                      re.S)
    return json.loads(match.group(1).replace("<\\/", "</"))


def chromium(*args):
    # Without the sanitizer runtimes that ./reproduce test preloads into the interpreter.
    env = {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD", "ASAN_OPTIONS")}
    return subprocess.run(
        [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu", "--use-gl=angle",
         "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--window-size=%d,%d" % (WIDTH, HEIGHT),
         "--virtual-time-budget=5000", *args],
        capture_output=True, text=True, timeout=120, env=env)


def rendered_dom(html):
    """The page's DOM after its first frame, checked: rendered without error, nothing fetched."""
    dom = chromium("--dump-dom", "file://%s" % html).stdout
    assert 'data-status="rendered"' in dom, re.findall(r'data-status="[^"]*"', dom)
    assert 'data-requests="0"' in dom, re.findall(r'data-requests="[^"]*"', dom)
    return dom


def screenshot(html, folder):
    """The page as the browser draws it: an (HEIGHT, WIDTH, 3) array of 0..255."""
    shot = folder / (html.stem + ".png")
    result = chromium("--screenshot=%s" % shot, "file://%s" % html)
    assert shot.is_file(), result.stderr[-2000:]
    import matplotlib.image
    return np.round(matplotlib.image.imread(str(shot))[:, :, :3] * 255).astype(int)


def near(image, colour, tolerance=12):
    return (np.abs(image - np.array(colour)) <= tolerance).all(axis=2)


def panel_rows(dom):
    """The panel's rows, {name: text}: its facts, and its folded settings."""
    panel = re.search(r'<div id="panel">(.*?)</div>', dom, re.S).group(1)
    facts, _, settings = panel.partition("<details>")
    def rows(part):
        return {html_text.unescape(k): html_text.unescape(v)
                for k, v in re.findall(r"<tr><td>(.*?)</td><td>(.*?)</td></tr>", part)}
    assert "<summary>settings</summary>" in settings and "<details open" not in panel
    return rows(facts), rows(settings)


def test_the_page_is_one_offline_file(page):
    text = page.read_text()
    urls = set(re.findall(r"(?:https?|wss?)://[^\s\"'<>)]*", text))
    assert urls <= {NAMESPACE}, urls
    assert not re.search(r"<(?:script|link|img)[^>]+(?:src|href)=", text)
    assert page.stat().st_size < 3 * 1024 * 1024  # 1,134 triangles: the bundle and a little


def camera_frame(camera):
    """The page's camera: its eye and its right, up and back axes (three.js's lookAt, up)."""
    eye, target, up = (np.array(camera[k], float) for k in ("position", "target", "up"))
    back = eye - target
    back /= np.linalg.norm(back)
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    return eye, right, np.cross(back, right), back


def project(point, camera, width, height, left=0):
    """Pixel (x, y) of a point through the page's camera (three.js's perspective, lookAt, up),
    on a canvas of width x height whose left edge is at x = left."""
    eye, right, true_up, back = camera_frame(camera)
    d = np.array(point, float) - eye
    x, y, z = d @ right, d @ true_up, d @ back
    f = 1.0 / np.tan(np.radians(camera["fov"]) / 2)
    ndc_x, ndc_y = f * x / (-z) / (width / height), f * y / (-z)
    return left + (ndc_x + 1) / 2 * width, (1 - ndc_y) / 2 * height


def first_hits(origin, directions, V, F):
    """The least t > 0 at which each ray origin + t d meets a triangle of (V, F), inf if none
    (Moller-Trumbore, all rays against all triangles)."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    e1, e2 = b - a, c - a
    d = np.asarray(directions, float)[:, None, :]
    pvec = np.cross(d, e2)
    det = (pvec * e1).sum(-1)
    tvec = origin - a
    qvec = np.cross(tvec, e1)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (tvec * pvec).sum(-1) / det
        v = (d * qvec).sum(-1) / det
        t = (e2 * qvec).sum(-1) / det
    hit = (np.abs(det) > 1e-300) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    return np.where(hit, t, np.inf).min(axis=1)


def marker_sight(mesh, data):
    """Where the camera sees each contact's marker: for points of the marker's disk (its centre
    and two rings, at 0.35 and 0.7 of its radius), the 3D point and "seen", "hidden" or "unsure".
    The marker is a sphere of the page's marker radius r at the contact, its depth taken r nearer
    the camera (viewer.js: so that it is not half sunk into the face it sits on); a ray cast here
    from the eye against the mesh file tells what is in front of it, within 0.1 r it is unsure."""
    V, F = read_off(mesh_path(mesh))
    eye, right, up, back = camera_frame(data["camera"])
    r = data["marker_radius"]
    offsets = [(0.0, 0.0)] + [(rho * np.cos(a), rho * np.sin(a)) for rho in (0.35, 0.7)
                              for a in np.linspace(0, 2 * np.pi, 12, endpoint=False)]
    sight = []
    for contact in data["contacts"]:
        p = np.array(contact["p"], float)
        points = np.array([p + r * (x * right + y * up) for x, y in offsets])
        rays = points - eye
        rays /= np.linalg.norm(rays, axis=1)[:, None]
        # The sphere's near point along each ray, and its depth r nearer.
        along = rays @ (p - eye)
        s = along - np.sqrt(along ** 2 - ((p - eye) ** 2).sum() + r ** 2)
        depth = -(rays @ back)  # view depth per unit distance along each ray
        margin = (first_hits(eye, rays, V, F) - (s - r / depth)) * depth / r
        sight.append([(x, "seen" if m > 0.1 else "hidden" if m < -0.1 else "unsure")
                      for x, m in zip(points, margin)])
    return sight


def side(points):
    """"front" when all of a marker is seen, "back" when all of it is hidden, else "partial"."""
    states = {state for _, state in points}
    return "front" if states == {"seen"} else "back" if states == {"hidden"} else "partial"


def marker_disks(data, image):
    """Each contact's marker disk on the screenshot (a boolean mask), and the disks' union grown
    by half a radius and 3 pixels."""
    height, width = image.shape[:2]
    left = data["panel_width"]  # the panel, then the canvas: the rest of the window
    canvas = (width - left, height)
    camera = data["camera"]
    eye, _, _, back = camera_frame(camera)
    focal = height / 2 / np.tan(np.radians(camera["fov"]) / 2)
    ys, xs = np.mgrid[0:height, 0:width]
    disks, anywhere = [], np.zeros((height, width), bool)
    for contact in data["contacts"]:
        # The marker's radius in pixels at its depth (at least a few pixels).
        depth = (eye - np.array(contact["p"])) @ back
        radius_px = max(2.0, data["marker_radius"] * focal / depth)
        x, y = project(contact["p"], camera, *canvas, left)
        assert left <= x < width and 0 <= y < height, (x, y)
        disks.append((xs - x) ** 2 + (ys - y) ** 2 <= radius_px ** 2)
        anywhere |= (xs - x) ** 2 + (ys - y) ** 2 <= (1.5 * radius_px + 3) ** 2
    return disks, anywhere


def test_a_browser_draws_the_grasp(page, tmp_path):
    rendered_dom(page)
    image = screenshot(page, tmp_path)
    height, width = image.shape[:2]
    r, g, b = image[:, :, 0], image[:, :, 1], image[:, :, 2]
    white = (r > 245) & (g > 245) & (b > 245)
    blue = (b > 200) & (r < 70) & (g < 70)
    pale = near(image, PALE_BLUE)
    mesh = ~white & (r > b + 25)  # the mesh's tan, lit (and the cones' orange over it)
    assert not white.all(), "the canvas is blank"
    assert 0.03 < mesh.mean() < 0.7, mesh.mean()

    data = page_data(page)
    left = data["panel_width"]
    assert white[:, left + 2:].mean() > 0.3  # the view's background
    assert mesh[:, :left].mean() < 0.01  # the mesh is drawn in the view, not under the panel
    # Each marker fills its disk, blue where the camera sees it and pale blue where the joystick
    # hides it (the far side of the base, behind the stick, under the knob).
    sight = marker_sight("joystick", data)
    states = [state for points in sight for _, state in points]
    assert states.count("seen") >= 10 and states.count("hidden") >= 10, states
    disks, anywhere = marker_disks(data, image)
    canvas = (width - left, height)
    for contact, points, disk in zip(data["contacts"], sight, disks):
        assert (blue | pale)[disk].mean() > 0.6, (contact["p"], blue[disk].mean(),
                                                  pale[disk].mean())
        shown = {"seen": blue, "hidden": pale}
        agree = [shown[state][int(y), int(x)]
                 for x, y, state in ((*project(point, data["camera"], *canvas, left), state)
                                     for point, state in points) if state != "unsure"]
        assert np.mean(agree) >= 0.8, (contact["p"], side(points), agree)
    # And the blues are where the contacts are: little of them elsewhere (the normals' arrows and
    # the cones are not blue).
    assert blue[~anywhere].sum() < 0.05 * blue.sum() + 20
    assert pale[~anywhere].sum() < 0.05 * pale.sum() + 20


def test_a_contact_behind_the_object_is_drawn_pale(tmp_path):
    """A traced cube grasp with contacts on faces turned to the camera and on faces turned away:
    on a convex mesh the camera sees a marker, or a point of a path, exactly when its face is
    turned to it."""
    result = tmp_path / "cube.json"
    result.write_text(run("plan", mesh_path("cube"), "--seed", 1, "--trace").stdout)
    html = tmp_path / "cube.html"
    run("view", mesh_path("cube"), result, "--out", html)
    data = page_data(html)
    eye = np.array(data["camera"]["position"])
    facing = ["front" if np.dot(c["n"], eye - np.array(c["p"])) > 0 else "back"
              for c in data["contacts"]]
    assert [side(points) for points in marker_sight("cube", data)] == facing
    assert sorted(set(facing)) == ["back", "front"], facing
    rendered_dom(html)
    image = screenshot(html, tmp_path)
    blue, pale = near(image, BLUE), near(image, PALE_BLUE)
    disks, _ = marker_disks(data, image)
    for seen, disk in zip(facing, disks):
        shown, other = (blue, pale) if seen == "front" else (pale, blue)
        assert shown[disk].mean() > 0.8 and other[disk].mean() == 0, (
            seen, blue[disk].mean(), pale[disk].mean())
    # The paths (one pixel wide) on the faces turned away, pale red, away from the markers: each
    # point of them has pale red and no red within a pixel.
    half = 0.025  # the cube's half side, its faces at +-half
    left = data["panel_width"]
    canvas = (image.shape[1] - left, image.shape[0])
    red, pale_red = near(image, RED), near(image, PALE_RED)
    points = [a + t * (b - a) for path in map(np.array, data["paths"])
              for a, b in zip(path[:-1], path[1:]) for t in np.linspace(0.2, 0.8, 13)]
    hidden = [x for x in points if np.dot(np.where(np.isclose(np.abs(x), half), np.sign(x), 0),
                                          eye - x) < 0]
    assert len(hidden) >= 13, len(hidden)
    for x in hidden:
        px, py = (int(round(v)) for v in project(x, data["camera"], *canvas, left))
        around = (slice(py - 1, py + 2), slice(px - 1, px + 2))
        assert pale_red[around].any() and not red[around].any(), (x, px, py)


def test_the_page_holds_the_result(page):
    data = page_data(page)
    record = json.loads(run("plan", mesh_path("joystick"), "--trace", "--seed", 3).stdout)
    assert [c["p"] for c in data["contacts"]] == [c["p"] for c in record["contacts"]]
    assert data["paths"] == [p["positions"] for p in record["paths"]]
    assert data["mu"] == record["settings"]["mu"]
    assert data["panel"]["q"] == record["q"] and data["panel"]["seed"] == 3
    V = np.frombuffer(__import__("base64").b64decode(data["vertices"]), np.float32)
    assert V.size == 3 * run_info("joystick")["vertices"]


def test_the_panel_rounds_for_reading(page):
    """q to 4 significant digits, the time in ms, counts with thousands separators; the page's
    data keeps the record's exact values."""
    text = page.read_text()
    data = page_data(page)
    record = json.loads(page.with_name("grasp.json").read_text())  # the page's result
    q = data["panel"]["q"]
    assert q == record["q"] and repr(q) in text  # all 17 digits, in the page's JSON
    assert len(repr(q).lstrip("0.")) > 4  # so that rounding shows
    facts, settings = panel_rows(rendered_dom(page))
    assert list(facts)[:2] == ["planner", "q"]
    assert facts["q"] == "%.4g" % q, facts
    assert facts["force_closure"] == ("yes" if record["force_closure"] else "no")
    seconds = data["panel"]["seconds"]
    assert seconds == record["seconds"] < 10
    assert re.fullmatch(r"\d{1,3}(,\d{3})*\.\d ms", facts["seconds"]), facts["seconds"]
    assert abs(float(facts["seconds"][:-3].replace(",", "")) - 1000 * seconds) <= 0.05 + 1e-9
    assert facts["evaluations"] == "{:,}".format(record["evaluations"])
    assert facts["triangles"] == "1,134" and facts["seed"] == "3"
    assert settings["mu"] == "%.4g" % record["settings"]["mu"]
    assert settings["K"] == "{:,}".format(record["settings"]["K"])
    assert set(settings) == set(record["settings"])  # the plan's settings are all flat


def test_the_panel_of_a_long_jaw_run(tmp_path):
    """A plan-jaw record (its width a length, its jaw's settings nested) of a run that took over
    10 s, with counts and a seed of seven digits: the time in s, lengths in mesh units, the
    counts grouped, the seed as it is."""
    record = json.loads(run("plan-jaw", mesh_path("cube"), "--max-width", 0.08, "--K", 20,
                            "--restarts", 2).stdout)
    record.update(seconds=83.456789, evaluations=1234567, seed=1234567)
    result = tmp_path / "jaw.json"
    result.write_text(json.dumps(record))
    run("view", mesh_path("cube"), result, "--out", tmp_path / "jaw.html")
    assert page_data(tmp_path / "jaw.html")["panel"]["seconds"] == 83.456789
    facts, settings = panel_rows(rendered_dom(tmp_path / "jaw.html"))
    assert facts["seconds"] == "83.5 s"
    assert facts["evaluations"] == "1,234,567" and facts["seed"] == "1234567"
    assert facts["q"] == "%.4g" % record["q"]
    assert facts["width"] == "%.4g mesh units" % record["width"]
    jaw = record["settings"]["jaw"]
    assert settings["jaw.max_width"] == "0.08 mesh units"
    assert settings["jaw.finger_depth"] == "%.4g mesh units" % jaw["finger_depth"]
    assert settings["jaw.approaches"] == str(jaw["approaches"])
    assert settings["torsion"] == record["settings"]["torsion"]  # a string stays as it is


def run_info(name):
    return json.loads(run("info", mesh_path(name)).stdout)


def test_a_jaw_result_shows_its_fingers(tmp_path):
    result = tmp_path / "jaw.json"
    result.write_text(run("plan-jaw", mesh_path("cube"), "--max-width", 0.08, "--K", 20,
                          "--restarts", 2).stdout)
    run("view", mesh_path("cube"), result, "--out", tmp_path / "jaw.html")
    data = page_data(tmp_path / "jaw.html")
    fingers = data["jaw"]["fingers"]
    assert [f["size"] for f in fingers] == [[0.01, 0.02, 0.04]] * 2
    record = json.loads(result.read_text())
    pose = np.array(record["pose"])
    for side, finger in zip((-1, 1), fingers):
        centre = np.array(finger["matrix"]).reshape(4, 4)[:3, 3]
        expected = pose[:3, 3] + side * (0.04 + 0.005) * pose[:3, 0]
        assert np.allclose(centre, expected, atol=1e-12)
    # The palm behind them (the default gripper's): at least the open fingers' span along x,
    # from half the fingers' depth behind the contacts back by its depth.
    jaw = record["settings"]["jaw"]
    palm = data["jaw"]["palm"]
    span = max(jaw["palm_length"], jaw["max_width"] + 2 * jaw["finger_thickness"])
    assert palm["size"] == [span, jaw["palm_width"], jaw["palm_depth"]] == [0.2, 0.06, 0.06]
    centre = np.array(palm["matrix"]).reshape(4, 4)[:3, 3]
    expected = pose[:3, 3] - (jaw["finger_depth"] / 2 + jaw["palm_depth"] / 2) * pose[:3, 2]
    assert np.allclose(centre, expected, atol=1e-12)


def test_episodes_of_a_batch(tmp_path):
    batch = tmp_path / "runs.jsonl"
    run("plan", mesh_path("cube"), "--K", 10, "--restarts", 1, "--episodes", 3, "--out", batch)
    refused = run("view", mesh_path("cube"), batch, check=False)
    assert refused.returncode == 2
    assert refused.stderr == ("trigrasp: error: %s: holds 3 records; --episode SEED picks one\n"
                              % batch)
    run("view", mesh_path("cube"), batch, "--episode", 2, "--out", tmp_path / "two.html")
    assert page_data(tmp_path / "two.html")["panel"]["seed"] == 2
    missing = run("view", mesh_path("cube"), batch, "--episode", 9, check=False)
    assert missing.stderr == "trigrasp: error: %s: holds no record of seed 9\n" % batch


def test_a_result_of_another_mesh_is_refused(tmp_path):
    result = tmp_path / "grasp.json"
    result.write_text(run("plan", mesh_path("joystick"), "--K", 10, "--restarts", 1).stdout)
    hash_of = json.loads(result.read_text())["mesh_hash"]
    refused = run("view", mesh_path("cube"), result, check=False)
    assert refused.returncode == 2
    cube_hash = json.loads(run("plan", mesh_path("cube"), "--K", 5, "--restarts", 1).stdout)[
        "mesh_hash"]
    assert refused.stderr == (
        'trigrasp: error: %s: made on a mesh with hash "%s", and %s has hash "%s" (another '
        "mesh)\n" % (result, hash_of, mesh_path("cube"), cube_hash))
    assert not (tmp_path / "grasp.html").exists()
    # Without a hash, the triangle count and the contacts' positions tell.
    record = json.loads(result.read_text())
    del record["mesh_hash"]
    result.write_text(json.dumps(record))
    refused = run("view", mesh_path("sphere"), result, check=False)
    assert refused.returncode == 2 and "(another mesh)" in refused.stderr


@pytest.mark.parametrize("text, message", [
    ("{not json", "line 1 is not JSON (a result is one record or JSON Lines of them)"),
    ("", "holds no record"),
    ('{"q": 1}', 'not a trigrasp result (a record with "contacts")'),
    ('{"contacts": [{"p": [0, 0]}]}', "a contact's p: expected [x, y, z]"),
])
def test_a_malformed_result_gives_one_line(tmp_path, text, message):
    result = tmp_path / "bad.json"
    result.write_text(text)
    refused = run("view", mesh_path("cube"), result, check=False)
    assert refused.returncode == 2
    assert refused.stderr == "trigrasp: error: %s: %s\n" % (result, message)


def test_without_the_asset_view_says_what_to_install(tmp_path):
    """A trigrasp whose share/trigrasp/viewer.js is absent (built without Node.js and npm)."""
    (tmp_path / "bin").mkdir()
    alone = tmp_path / "bin" / "trigrasp"
    shutil.copy(CLI, alone)
    result = tmp_path / "grasp.json"
    result.write_text(run("plan", mesh_path("cube"), "--K", 5, "--restarts", 1).stdout)
    refused = subprocess.run([str(alone), "view", mesh_path("cube"), str(result)],
                             capture_output=True, text=True)
    assert refused.returncode == 2
    assert refused.stderr == (
        "trigrasp: error: the viewer asset %s/share/trigrasp/viewer.js is missing: it is built "
        "from three.js when Node.js and npm are installed (apt-get install nodejs npm), then "
        "cmake --build again\n" % tmp_path)
    # Every other command works without it.
    assert subprocess.run([str(alone), "info", mesh_path("cube")], capture_output=True).returncode == 0


def test_view_overwrites_its_own_pages_only(page, tmp_path):
    result = tmp_path / "grasp.json"
    result.write_text(run("plan", mesh_path("cube"), "--K", 5, "--restarts", 1).stdout)
    mine = tmp_path / "notes.html"
    mine.write_text("<html>my notes</html>\n")
    refused = run("view", mesh_path("cube"), result, "--out", mine, check=False)
    assert refused.returncode == 2
    assert refused.stderr == ("trigrasp: error: %s: is not a trigrasp view page; refusing to "
                              "overwrite it (use another --out)\n" % mine)
    assert mine.read_text() == "<html>my notes</html>\n"
    shutil.copy(page, tmp_path / "old.html")  # a page of view's own is replaced
    run("view", mesh_path("cube"), result, "--out", tmp_path / "old.html")
    assert page_data(tmp_path / "old.html")["panel"]["triangles"] == 12
