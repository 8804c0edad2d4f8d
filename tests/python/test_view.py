"""`trigrasp view`: the page is self-contained, and a real browser draws the grasp.

Debian's chromium, headless with SwiftShader's WebGL, loads the page from file:// and takes a
screenshot; the test finds the mesh's colour on a plausible share of the pixels and the contact
markers' blue where the contacts project through the page's own initial camera (computed here
from the camera the page holds), reads the page's status after rendering (no error) and the resources it fetched (none).
"""
import json
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from conftest import mesh_path, run_trigrasp as run

CLI = os.environ.get("TRIGRASP_CLI", "build/bin/trigrasp")
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
WIDTH, HEIGHT = 800, 600
# The one URL three.js holds: the XHTML namespace, an identifier passed to createElementNS, never
# fetched (the network log below shows that nothing is).
NAMESPACE = "http://www.w3.org/1999/xhtml"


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


def test_the_page_is_one_offline_file(page):
    text = page.read_text()
    urls = set(re.findall(r"(?:https?|wss?)://[^\s\"'<>)]*", text))
    assert urls <= {NAMESPACE}, urls
    assert not re.search(r"<(?:script|link|img)[^>]+(?:src|href)=", text)
    assert page.stat().st_size < 3 * 1024 * 1024  # 1,134 triangles: the bundle and a little


def project(point, camera, width, height, left=0):
    """Pixel (x, y) of a point through the page's camera (three.js's perspective, lookAt, up),
    on a canvas of width x height whose left edge is at x = left."""
    eye, target, up = (np.array(camera[k], float) for k in ("position", "target", "up"))
    back = eye - target
    back /= np.linalg.norm(back)
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    true_up = np.cross(back, right)
    d = np.array(point, float) - eye
    x, y, z = d @ right, d @ true_up, d @ back
    f = 1.0 / np.tan(np.radians(camera["fov"]) / 2)
    ndc_x, ndc_y = f * x / (-z) / (width / height), f * y / (-z)
    return left + (ndc_x + 1) / 2 * width, (1 - ndc_y) / 2 * height


def test_a_browser_draws_the_grasp(page, tmp_path):
    shot = tmp_path / "shot.png"
    result = chromium("--screenshot=%s" % shot, "file://%s" % page)
    assert shot.is_file(), result.stderr[-2000:]
    dom = chromium("--dump-dom", "file://%s" % page).stdout
    assert 'data-status="rendered"' in dom, re.findall(r'data-status="[^"]*"', dom)
    assert 'data-requests="0"' in dom, re.findall(r'data-requests="[^"]*"', dom)

    import matplotlib.image
    image = (matplotlib.image.imread(str(shot))[:, :, :3] * 255).astype(int)
    height, width = image.shape[:2]
    r, g, b = image[:, :, 0], image[:, :, 1], image[:, :, 2]
    white = (r > 245) & (g > 245) & (b > 245)
    blue = (b > 200) & (r < 70) & (g < 70)
    mesh = ~white & (r > b + 25)  # the mesh's tan, lit (and the cones' orange over it)
    assert not white.all(), "the canvas is blank"
    assert 0.03 < mesh.mean() < 0.7, mesh.mean()

    data = page_data(page)
    left = data["panel_width"]  # the panel, then the canvas: the rest of the window
    canvas = (width - left, height)
    assert white[:, left + 2:].mean() > 0.3  # the view's background
    assert mesh[:, :left].mean() < 0.01  # the mesh is drawn in the view, not under the panel
    # The markers' radius in pixels, from the camera's distance (at least a few pixels).
    camera = data["camera"]
    distance = np.linalg.norm(np.subtract(camera["position"], camera["target"]))
    focal = height / 2 / np.tan(np.radians(camera["fov"]) / 2)
    radius_px = max(2.0, data["marker_radius"] * focal / distance)
    ys, xs = np.mgrid[0:height, 0:width]
    for contact in data["contacts"]:
        x, y = project(contact["p"], camera, *canvas, left)
        assert left <= x < width and 0 <= y < height, (x, y)
        disk = (xs - x) ** 2 + (ys - y) ** 2 <= radius_px ** 2  # the marker's own disk
        assert blue[disk].mean() > 0.6, (contact["p"], x, y, blue[disk].mean())
    # And the blue is where the contacts are: little of it elsewhere (the normals' arrows and the
    # cones are not blue).
    anywhere = np.zeros_like(blue)
    for contact in data["contacts"]:
        x, y = project(contact["p"], camera, *canvas, left)
        anywhere |= (xs - x) ** 2 + (ys - y) ** 2 <= (1.5 * radius_px + 3) ** 2
    assert blue[~anywhere].sum() < 0.05 * blue.sum() + 20


def test_the_page_holds_the_result(page):
    data = page_data(page)
    record = json.loads(run("plan", mesh_path("joystick"), "--trace", "--seed", 3).stdout)
    assert [c["p"] for c in data["contacts"]] == [c["p"] for c in record["contacts"]]
    assert data["paths"] == [p["positions"] for p in record["paths"]]
    assert data["mu"] == record["settings"]["mu"]
    assert data["panel"]["q"] == record["q"] and data["panel"]["seed"] == 3
    V = np.frombuffer(__import__("base64").b64decode(data["vertices"]), np.float32)
    assert V.size == 3 * run_info("joystick")["vertices"]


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
