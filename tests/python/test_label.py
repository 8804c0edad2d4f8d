"""`trigrasp label`: a data set's labels, one HDF5 file per object, resumable and sharded.

The files are read with h5py (Debian's python3-h5py), independently of the writer.
"""
import json
import os
import shutil
import itertools
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

from conftest import mesh_path, read_off, run_trigrasp

CLI = os.environ.get("TRIGRASP_CLI", "build/bin/trigrasp")
OBJECTS = ["joystick", "c_shape", "teapot", "cube", "sphere"]
# A small run: few grasps, a short planner.
SMALL = ["--grasps", 12, "--K", 20, "--restarts", 2]


def label(*args, **kwargs):
    return run_trigrasp("label", *args, **kwargs)


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    """The five paper meshes in a folder tree, and a file the loader refuses."""
    root = tmp_path_factory.mktemp("dataset")
    (root / "tools").mkdir()
    for name in OBJECTS:
        target = root / ("tools" if name in ("joystick", "teapot") else ".") / (name + ".off")
        shutil.copy(mesh_path(name), target)
    (root / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # truncated
    return root


def index_lines(folder):
    return [json.loads(l) for l in (folder / "index.jsonl").read_text().splitlines()]


def without_timing(line):
    return {k: v for k, v in line.items() if k != "seconds"}


def datasets_of(path):
    """Every dataset and attribute of an HDF5 file but the timings, bit for bit."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            for key, value in obj.attrs.items():
                if name == "index" and key == "seconds":
                    continue
                out[name + "@" + key] = repr(value)  # NaN equal to NaN
            if isinstance(obj, h5py.Dataset) and name != "grasps/seconds":
                out[name] = (obj.dtype.str, obj.shape, obj[()].tobytes())
        visit("/", f)
        f.visititems(visit)
    return out


def layout_of(path):
    """Every dataset of an HDF5 file by name, with its shape and type."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, (obj.shape, obj.dtype.str))
                     if isinstance(obj, h5py.Dataset) else None)
    return out


@pytest.fixture(scope="module")
def whole(dataset, tmp_path_factory):
    """One run over the whole data set on one machine."""
    out = tmp_path_factory.mktemp("whole")
    label(dataset, "--out", out, *SMALL)
    return out


def test_every_object_is_labelled_or_refused_with_its_reason(dataset, whole):
    lines = index_lines(whole)
    assert [l["object"] for l in lines] == [
        "broken.off", "c_shape.off", "cube.off", "sphere.off", "tools/joystick.off",
        "tools/teapot.off"]
    broken = lines[0]
    assert broken["status"] == "refused" and broken["grasps"] == 0
    assert "broken.off" in broken["error"]
    for line in lines[1:]:
        assert line["status"] == "labelled" and line["grasps"] == 12
        assert line["positives"] + line["negatives"] == 12
        # 30% negatives asked for, round(0.3 * 12) = 4: random 4-finger grasps of these
        # objects give plenty of both.
        assert line["negatives"] >= 4 and line["positives"] >= 1


def test_a_missing_value_is_nan_from_the_file_and_from_the_index(dataset, whole):
    """The refused mesh's triangle count is missing: null in index.jsonl (strict JSON, no NaN
    token), NaN in its file's /index, and NaN through load_labels from either; so are the robust
    scores of a run without --robust."""
    trigrasp = pytest.importorskip("trigrasp")
    text = (whole / "index.jsonl").read_text()
    assert "NaN" not in text and "Infinity" not in text
    lines = index_lines(whole)
    assert lines[0]["triangles"] is None and "triangles" in lines[0]
    # Every line has the same numeric fields.
    numeric = ["grasps", "positives", "negatives", "force_closure", "candidates", "triangles",
               "seconds"]
    assert all(set(numeric) <= set(line) for line in lines)
    assert lines[0]["candidates"] == lines[0]["positives"] == 0
    with h5py.File(whole / lines[0]["file"], "r") as f:
        assert np.isnan(f["index"].attrs["triangles"])
    for source in (whole, whole / "index.jsonl"):
        index = trigrasp.load_labels(str(source))
        assert list(index["object"]) == [line["object"] for line in lines]
        assert index["triangles"].dtype == np.float64 and np.isnan(index["triangles"][0])
        assert list(index["triangles"][1:]) == [line["triangles"] for line in lines[1:]]
        assert index["grasps"].dtype == np.int64
        assert index["error"][0] == lines[0]["error"] and index["error"][1] is None
    refused = trigrasp.load_labels(str(whole / lines[0]["file"]))
    assert np.isnan(refused["index"]["triangles"])
    assert refused["index"]["grasps"] == index["grasps"][0] == 0
    labelled = trigrasp.load_labels(str(whole / lines[1]["file"]))
    assert labelled["index"]["triangles"] == index["triangles"][1]
    for key in ("pfc", "q_mean", "q_p05"):
        assert labelled["grasps"][key].dtype == np.float64
        assert np.isnan(labelled["grasps"][key]).all()


def quality_of(mesh, grasps, *args):
    """`trigrasp quality --mesh MESH` of grasps given by faces and barycentric coordinates."""
    lines = "".join(json.dumps({"contacts": [{"face": int(f), "bary": [float(a), float(b)]}
                                             for f, (a, b) in zip(faces, bary)]}) + "\n"
                    for faces, bary in grasps)
    out = subprocess.run([CLI, "quality", "--mesh", mesh, *args], input=lines,
                         capture_output=True, text=True, check=True).stdout
    return [json.loads(l) for l in out.splitlines()]


def test_each_grasp_is_scored_as_the_quality_command_scores_it(dataset, whole):
    path = whole / "objects" / "tools__joystick.off.h5"
    with h5py.File(path, "r") as f:
        g = {k: v[()] for k, v in f["grasps"].items()}
        assert f["object"].attrs["file"] == "tools/joystick.off"
        assert f["object"].attrs["label_root"] == str(dataset)
        assert f["grasps"].attrs["contact"] == "hard"
    mesh = str(dataset / "tools" / "joystick.off")
    grasps = list(zip(g["contacts_face"], g["contacts_bary"]))
    hard = quality_of(mesh, grasps, "--min-mu")
    soft = quality_of(mesh, grasps, "--contact", "soft")
    assert g["q"].tolist() == [r["q"] for r in hard]
    assert g["q_soft"].tolist() == [r["q"] for r in soft]
    assert g["min_mu"].tolist() == [r["min_mu"] if r["min_mu"] is not None else np.inf
                                    for r in hard]
    assert (g["force_closure"] == (g["q"] > 0)).all()
    assert (g["positive"] == g["force_closure"]).all()  # no gripper, no robust draws
    # The contacts are the points of their faces and coordinates, the normals those faces'.
    V, F = read_off(mesh)
    tri = V[F[g["contacts_face"]]]  # (N, n, 3, 3)
    p = tri[..., 0, :] + g["contacts_bary"][..., :1] * (tri[..., 1, :] - tri[..., 0, :]) + \
        g["contacts_bary"][..., 1:] * (tri[..., 2, :] - tri[..., 0, :])
    assert np.allclose(p, g["contacts"], atol=1e-12)
    n = np.cross(tri[..., 1, :] - tri[..., 0, :], tri[..., 2, :] - tri[..., 0, :])
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    assert np.allclose(n, g["normals"], atol=1e-9)
    # Without robust draws the robust scores are missing: NaN.
    assert np.isnan(g["pfc"]).all() and np.isnan(g["q_mean"]).all() and np.isnan(g["q_p05"]).all()


def test_no_two_grasps_are_closer_than_the_stated_distance(whole):
    for path in (whole / "objects").glob("*.h5"):
        with h5py.File(path, "r") as f:
            P = f["grasps/contacts"][()]
            d_min = f["grasps"].attrs["min_distance"]
            rho = f["grasps"].attrs["distance_scale"]
        if len(P) == 0:
            continue
        assert d_min == pytest.approx(0.02 * rho)
        for i in range(len(P)):
            for j in range(i):
                d = min(np.linalg.norm(P[i] - P[j][list(perm)], axis=1).max()
                        for perm in itertools.permutations(range(P.shape[1])))
                assert d >= d_min, (path.name, i, j)


def test_a_rerun_keeps_the_finished_objects(dataset, whole, tmp_path):
    out = tmp_path / "again"
    shutil.copytree(whole, out)
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "objects").iterdir()}
    result = label(dataset, "--out", out, *SMALL)
    assert "6 objects (6 kept from an earlier run, 0 refused)" in result.stderr
    assert {p.name: p.stat().st_mtime_ns for p in (out / "objects").iterdir()} == stamps
    # Other settings: every object is labelled again.
    result = label(dataset, "--out", out, "--grasps", 10, "--K", 20, "--restarts", 2)
    assert "(0 kept from an earlier run, 1 refused)" in result.stderr


def test_resume_after_sigkill_gives_the_uninterrupted_result(dataset, whole, tmp_path):
    out = tmp_path / "killed"
    args = [CLI, "label", str(dataset), "--out", str(out), *map(str, SMALL), "--threads", "1"]
    child = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    # Kill it once it has finished some objects but not all.
    deadline = time.time() + 120
    while time.time() < deadline:
        done = [p for p in (out / "objects").glob("*.h5")] if (out / "objects").is_dir() else []
        if len(done) >= 2:
            break
        time.sleep(0.02)
    child.send_signal(signal.SIGKILL)
    child.wait()
    finished = sorted(p.name for p in (out / "objects").glob("*.h5"))
    assert 2 <= len(finished) < 6, finished
    for p in (out / "objects").iterdir():  # no torn file: every .h5 is a whole one
        if p.suffix == ".h5":
            with h5py.File(p, "r") as f:
                assert "grasps" in f
    label(*args[2:])
    assert [without_timing(l) for l in index_lines(out)] == \
        [without_timing(l) for l in index_lines(whole)]
    for p in (whole / "objects").iterdir():
        assert datasets_of(out / "objects" / p.name) == datasets_of(p), p.name


def test_sigterm_discards_the_object_under_way(dataset, tmp_path):
    out = tmp_path / "term"
    args = [CLI, "label", str(dataset), "--out", str(out), "--grasps", "400", "--K", "20",
            "--restarts", "2", "--threads", "1"]
    child = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and len(list((out / "objects").glob("*.h5")) if (out / "objects").is_dir() else []) < 1:
        time.sleep(0.02)
    child.send_signal(signal.SIGTERM)
    _, err = child.communicate(timeout=120)
    assert child.returncode == 130, err
    assert "interrupted" in err
    assert not list((out / "objects").glob("*.tmp.*"))


def test_shards_partition_the_list_and_their_union_is_the_whole(dataset, whole, tmp_path):
    out = tmp_path / "sharded"
    parts = []
    for k in (1, 2, 3):
        label(dataset, "--out", out, *SMALL, "--shard", "%d/3" % k)
        parts.append({json.loads(l)["object"] for l in
                      (out / "shards" / ("index-%d-of-3.jsonl" % k)).read_text().splitlines()})
    assert all(parts) and not (parts[0] & parts[1] or parts[0] & parts[2] or parts[1] & parts[2])
    assert set.union(*parts) == {l["object"] for l in index_lines(whole)}
    label("--merge", out)
    assert [without_timing(l) for l in index_lines(out)] == \
        [without_timing(l) for l in index_lines(whole)]
    for p in (whole / "objects").iterdir():
        # The same layout and every value but the timings.
        assert layout_of(out / "objects" / p.name) == layout_of(p), p.name
        assert datasets_of(out / "objects" / p.name) == datasets_of(p), p.name


def uv_sphere_off(rings, segments, radius=0.05):
    """A closed UV sphere as OFF text, and its triangle count 2 segments (rings - 1)."""
    V = [(0.0, 0.0, radius), (0.0, 0.0, -radius)]
    for i in range(1, rings):
        t = np.pi * i / rings
        for j in range(segments):
            p = 2 * np.pi * j / segments
            V.append((radius * np.sin(t) * np.cos(p), radius * np.sin(t) * np.sin(p),
                      radius * np.cos(t)))
    ring = lambda i, j: 2 + (i - 1) * segments + j % segments
    F = []
    for j in range(segments):
        F.append((0, ring(1, j), ring(1, j + 1)))
        F.append((1, ring(rings - 1, j + 1), ring(rings - 1, j)))
        for i in range(1, rings - 1):
            a, b = ring(i, j), ring(i, j + 1)
            c, d = ring(i + 1, j), ring(i + 1, j + 1)
            F += [(a, c, d), (a, d, b)]
    text = "OFF\n%d %d 0\n" % (len(V), len(F))
    text += "".join("%.17g %.17g %.17g\n" % v for v in V)
    text += "".join("3 %d %d %d\n" % f for f in F)
    return text, len(F)


def lpt_shards(costs, n):
    """Longest processing time first, written here independently: each index, by falling cost
    (equal costs in list order), to the shard with the least total (the lowest on a tie)."""
    load = [0.0] * n
    shard_of = {}
    for i in sorted(range(len(costs)), key=lambda i: (-costs[i], i)):
        s = min(range(n), key=lambda s: (load[s], s))
        load[s] += costs[i]
        shard_of[i] = s
    return shard_of


def test_shards_are_the_longest_first_assignment_of_the_estimated_costs(tmp_path):
    grasps, robust = 4, 20
    sizes = [(3, 8), (21, 10), (6, 10), (41, 50), (11, 100), (4, 5), (31, 15), (16, 30)]
    lines, triangles = [], []
    for k, (rings, segments) in enumerate(sizes):
        text, count = uv_sphere_off(rings, segments)
        (tmp_path / ("ball%d.off" % k)).write_text(text)
        lines.append("ball%d.off" % k)
        triangles.append(count)
    (tmp_path / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # cannot be read
    lines.insert(3, "broken.off")
    triangles.insert(3, 0)
    manifest = tmp_path / "list.txt"
    manifest.write_text("\n".join(lines) + "\n")
    # The documented estimate (docs/formats.md, "Label folders").
    costs = [0.0 if t == 0 else grasps * (1 + robust) * (1 + np.log2(2.0 + t) / 8) + t / 100
             for t in triangles]
    args = ["--grasps", grasps, "--robust", robust, "--K", 5, "--restarts", 1]
    for n in (2, 3):
        out = tmp_path / ("sharded%d" % n)
        expected = lpt_shards(costs, n)
        # The sizes are such that balancing by triangles alone would share them out otherwise.
        assert expected != lpt_shards([max(1, t) for t in triangles], n)
        held = {}
        for k in range(1, n + 1):
            label(manifest, "--out", out, *args, "--shard", "%d/%d" % (k, n))
            names = [json.loads(l)["object"] for l in
                     (out / "shards" / ("index-%d-of-%d.jsonl" % (k, n))).read_text().splitlines()]
            for name in names:
                assert name not in held, name  # in exactly one shard
                held[name] = k - 1
            run = json.loads((out / "shards" / ("run-%d-of-%d.json" % (k, n))).read_text())
            assert run["objects"] == lines
            assert np.allclose(run["estimated_costs"], costs, rtol=1e-12, atol=0)
        assert held == {lines[i]: s for i, s in expected.items()}
        label("--merge", out)
    whole = tmp_path / "whole"
    label(manifest, "--out", whole, *args)
    for n in (2, 3):
        out = tmp_path / ("sharded%d" % n)
        assert [without_timing(l) for l in index_lines(out)] == \
            [without_timing(l) for l in index_lines(whole)]
        for p in (whole / "objects").iterdir():
            assert datasets_of(out / "objects" / p.name) == datasets_of(p), p.name


def test_the_slurm_variables_choose_the_shard(dataset, tmp_path):
    out = tmp_path / "slurm"
    env = dict(os.environ, SLURM_ARRAY_TASK_ID="1", SLURM_ARRAY_TASK_COUNT="3")
    label(dataset, "--out", out, "--grasps", 1, "--K", 5, "--restarts", 1, env=env)
    assert (out / "shards" / "index-2-of-3.jsonl").is_file()


def test_merge_finds_a_missing_and_a_duplicated_object(dataset, tmp_path):
    out = tmp_path / "merge"
    for k in (1, 2):
        label(dataset, "--out", out, "--grasps", 1, "--K", 5, "--restarts", 1, "--shard",
              "%d/2" % k)
    label("--merge", out)
    first = out / "shards" / "index-1-of-2.jsonl"
    lines = first.read_text().splitlines()
    gone = json.loads(lines[0])["object"]
    first.write_text("\n".join(lines[1:]) + "\n")
    refused = label("--merge", out, check=False)
    assert refused.returncode == 2
    assert refused.stderr == "trigrasp: error: %s: object %s is missing (no shard labelled it)\n" \
        % (out, gone)
    second = out / "shards" / "index-2-of-2.jsonl"
    first.write_text("\n".join(lines) + "\n")
    twice = json.loads(lines[0])["object"]
    second.write_text(second.read_text() + lines[0] + "\n")
    refused = label("--merge", out, check=False)
    assert refused.stderr == ("trigrasp: error: %s: object %s is labelled twice "
                              "(index-1-of-2.jsonl, index-2-of-2.jsonl)\n" % (out, twice)) or \
        refused.stderr == ("trigrasp: error: %s: object %s is labelled twice "
                           "(index-2-of-2.jsonl, index-1-of-2.jsonl)\n" % (out, twice))


def test_a_manifest_with_scales(dataset, tmp_path):
    manifest = tmp_path / "list.txt"
    manifest.write_text("# objects\n%s 2.0\n%s\n" % (mesh_path("cube"), mesh_path("sphere")))
    out = tmp_path / "manifest"
    label(manifest, "--out", out, "--grasps", 1, "--K", 10, "--restarts", 1)
    cube = [p for p in (out / "objects").iterdir() if "cube" in p.name][0]
    with h5py.File(cube, "r") as f:
        assert f["object"].attrs["scale"] == 2.0
        assert f["object/bbox_max"][()].tolist() == [0.05] * 3
        assert f["object"].attrs["label_root"] == str(tmp_path)
    bad = tmp_path / "bad.txt"
    bad.write_text("%s -1\n" % mesh_path("cube"))
    refused = label(bad, "--out", tmp_path / "x", check=False)
    assert refused.returncode == 2
    assert refused.stderr == ("trigrasp: error: %s: line 1: expected a path and optionally a "
                              "scale > 0, got '%s -1'\n" % (bad, mesh_path("cube")))


def test_jaw_labels(dataset, tmp_path):
    out = tmp_path / "jaw"
    label(dataset, "--out", out, "--planner", "plan-jaw", "--max-width", 0.08, "--grasps", 40,
          "--K", 20, "--restarts", 2)
    with h5py.File(out / "objects" / "cube.off.h5", "r") as f:
        g = {k: v[()] for k, v in f["grasps"].items()}
        assert f["grasps"].attrs["contact"] == "soft"
        d_min, rho = f["grasps"].attrs["min_distance"], f["grasps"].attrs["distance_scale"]
    N = len(g["q"])
    assert N == 40 and g["transforms"].shape == (N, 4, 4) and g["contacts"].shape == (N, 2, 3)
    T = g["transforms"]
    # The frame: x from the first contact to the second, z the approach, origin their midpoint.
    a, b = g["contacts"][:, 0], g["contacts"][:, 1]
    assert np.allclose(T[:, :3, 3], (a + b) / 2, atol=1e-12)
    assert np.allclose(T[:, :3, 0] * g["width"][:, None], b - a, atol=1e-12)
    assert np.allclose(T[:, :3, 2], g["approach"], atol=1e-12)
    R = T[:, :3, :3]
    assert np.allclose(np.einsum("nji,njk->nik", R, R), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0)
    assert (T[:, 3] == [0, 0, 0, 1]).all()
    assert (g["width"] <= 0.08).all()
    # A closing line in force closure crosses the cube's 0.05 m between opposite faces, within
    # the friction cone (atan 0.5) of both normals.
    fc = g["force_closure"].astype(bool)
    assert (g["width"][fc] >= 0.05 - 1e-12).all()
    assert (g["width"][fc] <= 0.05 * np.sqrt(1 + 0.5 ** 2) + 1e-12).all()
    assert (g["positive"] == (g["force_closure"] & g["collision_free"])).all()
    assert (g["force_closure"] == (g["q_soft"] > 0)).all()
    assert g["positive"].sum() >= 1 and (1 - g["positive"]).sum() >= round(0.3 * N)
    # The pose distance (with the fingers' swap) of every pair is at least the stated one.
    flip = np.diag([-1.0, -1.0, 1.0])
    for i in range(N):
        for j in range(i):
            M = R[i].T @ R[j]
            angle = min(np.arccos(np.clip((np.trace(M) - 1) / 2, -1, 1)),
                        np.arccos(np.clip((np.trace(M @ flip) - 1) / 2, -1, 1)))
            assert np.linalg.norm(T[i, :3, 3] - T[j, :3, 3]) + rho * angle >= d_min


def test_labels_are_the_same_on_any_number_of_threads(dataset, tmp_path):
    runs = []
    for threads in (1, 2, 3):
        out = tmp_path / ("t%d" % threads)
        label(dataset, "--out", out, "--planner", "plan-jaw", "--max-width", 0.08, "--grasps", 20,
              "--K", 10, "--restarts", 2, "--robust", 5, "--threads", threads)
        runs.append({p.name: datasets_of(p) for p in (out / "objects").glob("*.h5")})
    assert runs[0] == runs[1] == runs[2]


def test_max_evaluations_bounds_each_object_the_same_on_any_number_of_threads(dataset, tmp_path):
    """--max-evaluations is the object's: shared among its planner episodes (150 grasps: 2), so
    each object makes at most the bound's evaluations in all, says that the bound ended its
    labelling, and gets the same labels on 1 and 2 threads; without the bound it makes more."""
    run = ["--grasps", 150, "--K", 20, "--restarts", 3]
    free = tmp_path / "free"
    label(dataset, "--out", free, *run)
    free_lines = {l["object"]: l for l in index_lines(free) if l["status"] == "labelled"}
    assert len(free_lines) == 5
    for line in free_lines.values():
        assert line["termination"] == "completed"
        assert line["evaluations"] > 200  # what the bound cuts
    files = []
    for threads in (1, 2):
        out = tmp_path / ("bounded%d" % threads)
        label(dataset, "--out", out, *run, "--max-evaluations", 200, "--threads", threads)
        lines = {l["object"]: l for l in index_lines(out) if l["status"] == "labelled"}
        assert lines.keys() == free_lines.keys()
        for name, line in lines.items():
            assert 0 < line["evaluations"] <= 200, line
            assert line["termination"] == "evaluation_limit", line
            assert line["grasps"] > 0
            with h5py.File(out / line["file"], "r") as f:
                assert f["grasps"].attrs["evaluations"] == line["evaluations"]
                assert f["grasps"].attrs["termination"] == "evaluation_limit"
                assert f["grasps"].attrs["planner_episodes"] == 2
                assert f["grasps/q"].shape[0] == line["grasps"]
        files.append({p.name: datasets_of(p) for p in (out / "objects").glob("*.h5")})
    assert files[0] == files[1]


def test_max_evaluations_too_small_for_an_objects_episodes_is_refused(dataset, tmp_path):
    refused = label(dataset, "--out", tmp_path / "o", "--grasps", 150, "--K", 20, "--restarts", 3,
                    "--max-evaluations", 40, check=False)
    assert refused.returncode == 2
    assert refused.stderr == (
        "trigrasp: error: --max-evaluations: the bound is per object, shared among its 2 planner "
        "episodes (one per 100 grasps), each at least K + restarts = 23: at least 46, got 40\n")
    assert not (tmp_path / "o").exists()


def test_time_limit_ends_an_objects_labelling(tmp_path):
    """An object whose planner episode alone would take seconds (a K phase of 300000 draws) is
    stopped by its --time-limit: it is labelled from what was scored in time, and says so."""
    folder = tmp_path / "data"
    folder.mkdir()
    shutil.copy(mesh_path("joystick"), folder / "joystick.off")
    out = tmp_path / "out"
    label(folder, "--out", out, "--grasps", 12, "--K", 300000, "--restarts", 2,
          "--time-limit", 0.5)
    [line] = index_lines(out)
    assert line["status"] == "labelled"
    assert line["termination"] == "time_limit"
    assert line["evaluations"] < 300000  # the K phase was interrupted
    with h5py.File(out / line["file"], "r") as f:
        assert f["grasps"].attrs["termination"] == "time_limit"
        assert f["grasps/q"].shape[0] == line["grasps"]


def write_off(path, V, F):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        for v in V:
            f.write(" ".join(repr(float(x)) for x in v) + "\n")
        for face in F:
            f.write(f"{len(face)} " + " ".join(map(str, face)) + "\n")


def test_units_label_a_millimetre_folder_and_a_forgotten_unit_is_named(tmp_path):
    """The cube and the C shape in millimetres: with --units mm the jaw labels them as the metre
    meshes; without, each object's index line and stderr name the likely unit."""
    folder = tmp_path / "mm"
    folder.mkdir()
    for name in ("cube", "c_shape"):
        V, F = read_off(mesh_path(name))
        write_off(str(folder / (name + ".off")), V * 1000.0, F)
    jaw = ["--planner", "plan-jaw", "--max-width", 0.08, "--grasps", 2, "--K", 20, "--restarts", 2]
    label(folder, "--out", tmp_path / "with_units", "--units", "mm", *jaw)
    metre = tmp_path / "m"
    metre.mkdir()
    for name in ("cube", "c_shape"):
        shutil.copy(mesh_path(name), metre / (name + ".off"))
    label(metre, "--out", tmp_path / "metres", *jaw)
    for name in ("cube", "c_shape"):
        with h5py.File(tmp_path / "with_units" / "objects" / (name + ".off.h5"), "r") as f, \
                h5py.File(tmp_path / "metres" / "objects" / (name + ".off.h5"), "r") as g:
            assert f["object"].attrs["units"] == "mm" and f["object"].attrs["scale"] == 0.001
            assert g["object"].attrs["units"] == "m" and g["object"].attrs["scale"] == 1.0
            assert np.allclose(f["object/bbox_max"][()], g["object/bbox_max"][()], atol=1e-15)
            # The same grasps as the metre mesh's, to the last bits the x1000 then x1e-3 moves.
            q, q_metre = f["grasps/q"][()], g["grasps/q"][()]
            assert q.shape == q_metre.shape and len(q) > 0
            assert np.allclose(q, q_metre, rtol=1e-9, atol=1e-12, equal_nan=True)
            assert np.allclose(f["grasps/width"][()], g["grasps/width"][()], atol=1e-9,
                               equal_nan=True)
    forgot = label(folder, "--out", tmp_path / "without", *jaw)
    lines = {line["object"]: line for line in index_lines(tmp_path / "without")}
    for name in ("cube.off", "c_shape.off"):
        assert "is it in mm? (--units mm)" in lines[name]["units_warning"]
        assert "[label] %s: warning: %s\n" % (name, lines[name]["units_warning"]) in forgot.stderr
    assert lines["cube.off"]["units_warning"] == \
        "the mesh is 50 m across; is it in mm? (--units mm)"


@pytest.mark.parametrize("args, message", [
    (["--out"], "--out: missing value"),
    (["DATA", "--planner", "walk", "--out", "O"],
     "--planner: expected plan, plan-jaw or sample, got 'walk'"),
    (["DATA", "--out", "O", "--shard", "4/3"], "--shard: expected K/N with 1 <= K <= N, got '4/3'"),
    (["DATA", "--out", "O", "--shard", "2/"], "--shard: expected K/N with 1 <= K <= N, got '2/'"),
    (["DATA", "--out", "O", "--shard", "1/x"], "--shard: expected K/N with 1 <= K <= N, got '1/x'"),
    (["DATA", "--out", "O", "--grasps", "0"], "--grasps: must be in [1, 1000000], got 0"),
    (["DATA", "--out", "O", "--negatives", "1.5"], "--negatives: must be in [0, 1], got 1.5"),
    (["DATA", "--out", "O", "--planner", "plan-jaw"], "--max-width: required with --planner plan-jaw"),
    (["DATA"], "--out: required"),
])
def test_bad_options_are_one_line(dataset, tmp_path, args, message):
    args = [str(dataset) if a == "DATA" else str(tmp_path / "o") if a == "O" else a for a in args]
    refused = label(*args, check=False)
    assert refused.returncode == 2
    assert refused.stderr == "trigrasp: error: %s\n" % message


def test_merge_refuses_shards_of_other_settings(dataset, tmp_path):
    out = tmp_path / "mixed"
    label(dataset, "--out", out, "--grasps", 1, "--K", 5, "--restarts", 1, "--shard", "1/2")
    label(dataset, "--out", out, "--grasps", 2, "--K", 5, "--restarts", 1, "--shard", "2/2")
    refused = label("--merge", out, check=False)
    assert refused.returncode == 2
    assert refused.stderr == ("trigrasp: error: %s: the shards ran on other lists, settings or "
                              "shard counts (run-1-of-2.json and run-2-of-2.json differ)\n" % out)
    assert not (out / "index.jsonl").exists()
    empty = tmp_path / "empty"
    empty.mkdir()
    refused = label("--merge", empty, check=False)
    assert refused.stderr == ("trigrasp: error: %s: no shards/run-K-of-N.json (not a `trigrasp "
                              "label --out` folder)\n" % empty)


def test_a_folder_that_is_not_one_of_labels_is_left_alone(dataset, tmp_path):
    other = tmp_path / "other"
    other.mkdir()
    (other / "index.jsonl").write_text("mine\n")
    refused = label(dataset, "--out", other, "--grasps", 1, check=False)
    assert refused.returncode == 2
    assert refused.stderr == ("trigrasp: error: %s: is not a folder of trigrasp labels; refusing "
                              "to write into it (use another --out)\n" % other)
    assert (other / "index.jsonl").read_text() == "mine\n"
