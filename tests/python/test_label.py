"""`trigrasp label`: a data set's labels, one HDF5 file per object, resumable and sharded.

The files are read with h5py (Debian's python3-h5py), independently of the writer.
"""
import json
import os
import shutil
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

from conftest import mesh_path, read_off, run_trigrasp

CLI = os.environ.get("TRIGRASP_CLI", "build/bin/trigrasp")
OBJECTS = ["joystick", "c_shape", "teapot", "cube", "sphere"]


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
    """Every dataset and attribute of an HDF5 file but the timings, as Python values."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            for key, value in obj.attrs.items():
                value = value.decode() if isinstance(value, bytes) else value
                if key == "index":
                    value = without_timing(json.loads(value))
                out[name + "@" + key] = value
            if isinstance(obj, h5py.Dataset) and name != "grasps/seconds":
                out[name] = obj[()].tolist()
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
    label(dataset, "--out", out, "--grasps", 3, "--K", 20, "--restarts", 2, "--min-mu")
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
        assert line["status"] == "labelled" and line["grasps"] == 3
        assert line["force_closure"] == 3


def test_the_files_hold_the_planners_records(dataset, whole):
    path = whole / "objects" / "tools__joystick.off.h5"
    with h5py.File(path, "r") as f:
        grasps = f["grasps"]
        assert grasps["seeds"][()].tolist() == [1, 2, 3]
        assert grasps["contacts_face"].shape == (3, 4)
        assert grasps["points"].shape == (3, 4, 3) and grasps["contacts_bary"].shape == (3, 4, 2)
        assert f["object"].attrs["file"].decode() == "tools/joystick.off"
        info = json.loads(f["object"].attrs["info"].decode())
        q = grasps["q"][()]
        faces = grasps["contacts_face"][()]
        bary = grasps["contacts_bary"][()]
        min_mu = grasps["min_mu"][()]
        settings = json.loads(grasps.attrs["settings"].decode())
    copy = str(dataset / "tools" / "joystick.off")  # without the patch file beside it
    assert info == json.loads(subprocess.run([CLI, "info", copy], capture_output=True,
                                             text=True).stdout)
    for i, seed in enumerate((1, 2, 3)):
        record = json.loads(subprocess.run(
            [CLI, "plan", mesh_path("joystick"), "--K", "20", "--restarts", "2", "--seed",
             str(seed), "--min-mu"], capture_output=True, text=True).stdout)
        assert q[i] == record["q"]
        assert faces[i].tolist() == [c["face"] for c in record["contacts"]]
        assert bary[i].tolist() == [c["bary"] for c in record["contacts"]]
        assert min_mu[i] == record["min_mu"]
    assert settings["K"] == 20 and settings["restarts"] == 2


def test_a_rerun_keeps_the_finished_objects(dataset, whole, tmp_path):
    out = tmp_path / "again"
    shutil.copytree(whole, out)
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "objects").iterdir()}
    result = label(dataset, "--out", out, "--grasps", 3, "--K", 20, "--restarts", 2, "--min-mu")
    assert "6 objects (6 kept from an earlier run, 0 refused)" in result.stderr
    assert {p.name: p.stat().st_mtime_ns for p in (out / "objects").iterdir()} == stamps
    # Other settings: every object is labelled again.
    result = label(dataset, "--out", out, "--grasps", 2, "--K", 20, "--restarts", 2)
    assert "(0 kept from an earlier run, 1 refused)" in result.stderr


def test_resume_after_sigkill_gives_the_uninterrupted_result(dataset, whole, tmp_path):
    out = tmp_path / "killed"
    args = [CLI, "label", str(dataset), "--out", str(out), "--grasps", "3", "--K", "20",
            "--restarts", "2", "--min-mu", "--threads", "1"]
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
    args = [CLI, "label", str(dataset), "--out", str(out), "--grasps", "40", "--K", "20",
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
        label(dataset, "--out", out, "--grasps", 3, "--K", 20, "--restarts", 2, "--min-mu",
              "--shard", "%d/3" % k)
        parts.append({json.loads(l)["object"] for l in
                      (out / "shards" / ("index-%d-of-3.jsonl" % k)).read_text().splitlines()})
    assert all(parts) and not (parts[0] & parts[1] or parts[0] & parts[2] or parts[1] & parts[2])
    assert set.union(*parts) == {l["object"] for l in index_lines(whole)}
    label("--merge", out)
    assert [without_timing(l) for l in index_lines(out)] == \
        [without_timing(l) for l in index_lines(whole)]
    for p in (whole / "objects").iterdir():
        # The same layout and every value but the timings. (Not the same size: an object's index
        # attribute is its JSON line, whose seconds take more or fewer characters.)
        assert layout_of(out / "objects" / p.name) == layout_of(p), p.name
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
        assert json.loads(f["object"].attrs["info"].decode())["bbox"]["max"] == [0.05] * 3
    bad = tmp_path / "bad.txt"
    bad.write_text("%s -1\n" % mesh_path("cube"))
    refused = label(bad, "--out", tmp_path / "x", check=False)
    assert refused.returncode == 2
    assert refused.stderr == ("trigrasp: error: %s: line 1: expected a path and optionally a "
                              "scale > 0, got '%s -1'\n" % (bad, mesh_path("cube")))


def test_jaw_labels(dataset, tmp_path):
    out = tmp_path / "jaw"
    label(dataset, "--out", out, "--planner", "plan-jaw", "--max-width", 0.08, "--grasps", 2,
          "--K", 20, "--restarts", 2)
    with h5py.File(out / "objects" / "cube.off.h5", "r") as f:
        assert f["grasps/pose"].shape == (2, 4, 4)
        assert np.allclose(f["grasps/width"][()], 0.05, atol=1e-6)
        assert f["grasps/contacts_face"].shape == (2, 2)
        q = f["grasps/q"][()]
        faces = f["grasps/contacts_face"][()]
        width = f["grasps/width"][()]
    # Each label is the episode of `trigrasp plan-jaw` with its seed, bit for bit.
    for i, seed in enumerate((1, 2)):
        record = json.loads(subprocess.run(
            [CLI, "plan-jaw", mesh_path("cube"), "--max-width", "0.08", "--K", "20",
             "--restarts", "2", "--seed", str(seed)], capture_output=True, text=True).stdout)
        assert q[i] == record["q"]
        assert faces[i].tolist() == [c["face"] for c in record["contacts"]]
        assert width[i] == record["width"]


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
    with h5py.File(tmp_path / "with_units" / "objects" / "cube.off.h5", "r") as f:
        info = json.loads(f["object"].attrs["info"].decode())
        assert info["units"] == "mm" and info["scale"] == 0.001
        assert np.allclose(info["bbox"]["max"], [0.025] * 3, atol=1e-15)
        assert np.allclose(f["grasps/width"][()], 0.05, atol=1e-6)
        q = f["grasps/q"][()]
    for i, seed in enumerate((1, 2)):
        record = json.loads(subprocess.run(
            [CLI, "plan-jaw", mesh_path("cube"), "--max-width", "0.08", "--K", "20",
             "--restarts", "2", "--seed", str(seed)], capture_output=True, text=True).stdout)
        assert abs(q[i] - record["q"]) <= 1e-9 * abs(record["q"])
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
    (["DATA", "--out", "O", "--grasps", "0"], "--grasps: must be at least 1, got 0"),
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
