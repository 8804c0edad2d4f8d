"""The labels' HDF5 layout is the schema of docs/formats.md, read with h5py alone; load_labels
returns it as numpy arrays; the GraspNet and ACRONYM conversions of the jaw's frame."""
import os
import re
import shutil

import h5py
import numpy as np
import pytest

from conftest import ROOT, mesh_path, run_trigrasp

trigrasp = pytest.importorskip("trigrasp")

TYPES = {"float64": "<f8", "int64": "<i8", "uint8": "|u1"}


def schema():
    """The rows of docs/formats.md's label schema: {path: (kind, type, shape, when)}."""
    text = open(os.path.join(ROOT, "docs", "formats.md")).read()
    table = text.split("<!-- label schema begin -->")[1].split("<!-- label schema end -->")[0]
    rows = {}
    for line in table.strip().splitlines()[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0].strip("`")] = tuple(cells[1:5])
    return rows


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    root = tmp_path_factory.mktemp("schema")
    data = root / "data"
    data.mkdir()
    shutil.copy(mesh_path("cube"), data / "cube.off")
    shutil.copy(mesh_path("teapot"), data / "teapot.off")  # open: its volume is NaN
    run_trigrasp("label", data, "--out", root / "jaw", "--planner", "plan-jaw", "--max-width",
                 0.08, "--grasps", 30, "--K", 10, "--restarts", 2, "--robust", 4)
    run_trigrasp("label", data, "--out", root / "hand", "--grasps", 10, "--K", 10,
                 "--restarts", 2)
    return {"jaw": root / "jaw" / "objects", "hand": root / "hand" / "objects"}


def entries(path):
    """{path: (kind, dtype, shape, value)} of every attribute and dataset of a file."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            prefix = "/" + name if name else ""
            for key, value in obj.attrs.items():
                out[(prefix or "/") + "@" + key if not prefix else prefix + "@" + key] = \
                    ("attribute", value)
            if isinstance(obj, h5py.Dataset):
                out["/" + name] = ("dataset", obj)
                out["/" + name] = ("dataset", (obj.dtype.str, obj.shape))
        visit("", f)
        f.visititems(visit)
    return out


def attribute_type(value):
    if isinstance(value, str):
        return "string"
    return {np.float64: "float64", np.int64: "int64", np.uint8: "uint8"}.get(type(value))


@pytest.mark.parametrize("run", ["jaw", "hand"])
def test_every_entry_is_the_schemas(files, run):
    rows = schema()
    for path in sorted(files[run].glob("*.h5")):
        found = entries(path)
        with h5py.File(path, "r") as f:
            N = f["grasps/q"].shape[0]
            n = f["grasps/contacts"].shape[1]
        assert N > 0 and n == (2 if run == "jaw" else 4)
        for name, (kind, what) in found.items():
            group = name.split("@")[0]
            if "@" in name and (group + "@*") in rows:
                # Settings and index fields: numbers and UTF-8 strings, never bytes or JSON.
                assert attribute_type(what) is not None, (name, type(what))
                assert not (isinstance(what, str) and what.lstrip().startswith(("{", "["))), name
                continue
            assert name in rows, "%s: %s is not in docs/formats.md" % (path.name, name)
            kind_doc, type_doc, shape_doc, when = rows[name]
            assert kind == kind_doc, name
            if kind == "attribute":
                assert attribute_type(what) == type_doc, (name, type(what))
            else:
                dtype, shape = what
                assert dtype == TYPES[type_doc], name
                expected = tuple({"N": N, "n": n}.get(d, None) or int(d)
                                 for d in re.findall(r"\w+", shape_doc))
                assert shape == expected, (name, shape, shape_doc)
        for name, (kind, type_doc, shape_doc, when) in rows.items():
            # held and q_sim are label --simulate's (test_simulate.py labels with it).
            if name.endswith("@*") or (when == "jaw" and run != "jaw") or "--simulate" in when:
                continue
            assert name in found, "%s: %s is missing" % (path.name, name)
        with h5py.File(path, "r") as f:
            if run == "jaw":
                assert f["grasps"].attrs["robust_samples"] == 4
                assert np.isfinite(f["grasps/pfc"][()]).all()
            else:
                assert np.isnan(f["grasps/pfc"][()]).all()
            if path.name == "teapot.off.h5":
                assert np.isnan(f["object"].attrs["volume"])


def test_load_labels_returns_the_files_arrays(files):
    path = files["jaw"] / "cube.off.h5"
    labels = trigrasp.load_labels(str(path))
    with h5py.File(path, "r") as f:
        for name, dataset in f["grasps"].items():
            a = labels["grasps"][name]
            assert isinstance(a, np.ndarray) and a.dtype == dataset.dtype
            assert np.array_equal(a, dataset[()], equal_nan=True), name
        assert labels["object"]["file"] == "cube.off"
        assert labels["object"]["scale"] == 1.0 and labels["object"]["units"] == "m"
        assert np.array_equal(labels["object"]["center_of_mass"], f["object/center_of_mass"][()])
        assert labels["settings"]["jaw_max_width"] == 0.08
        assert labels["index"]["grasps"] == 30
    assert labels["format_version"] == 2
    with pytest.raises(ValueError, match="not a trigrasp labels file"):
        other = files["jaw"].parent / "other.h5"
        h5py.File(other, "w").close()
        trigrasp.load_labels(str(other))


def known_grasp():
    """A jaw closing along +y on contacts (0, -0.02, 0.1) and (0, 0.02, 0.1), approaching along
    -z (from above)."""
    x, z = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, -1.0])
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, [0.0, 0.0, 0.1]
    return T


def test_graspnet_rows_of_a_known_grasp_and_back():
    T = known_grasp()
    grasps = {"transforms": T[None], "width": np.array([0.04]), "min_mu": np.array([0.3]),
              "collision_free": np.array([1], dtype=np.uint8)}
    row = trigrasp.to_graspnet(grasps, object_id=7, height=0.02, depth=0.03)[0]
    assert row.shape == (17,)
    assert row[0] == pytest.approx(0.8) and row[1] == 0.04 and row[2] == 0.02 and row[3] == 0.03
    R = row[4:13].reshape(3, 3)
    # GraspNet: x the approach (-z here), y the closing axis (+y), z = x cross y.
    assert np.allclose(R[:, 0], [0, 0, -1]) and np.allclose(R[:, 1], [0, 1, 0])
    assert np.allclose(R[:, 2], np.cross(R[:, 0], R[:, 1]))
    # Its translation: where the fingers enter, depth / 2 before the contacts' midpoint.
    assert np.allclose(row[13:16], [0, 0, 0.1 + 0.015])
    assert row[16] == 7
    assert np.allclose(trigrasp.from_graspnet(row[None])[0], T, atol=1e-15)
    # A grasp that needs more friction than GraspNet's range, or collides, scores 0.
    grasps["min_mu"] = np.array([1.5])
    assert trigrasp.to_graspnet(grasps)[0, 0] == 0
    grasps["min_mu"], grasps["collision_free"] = np.array([0.3]), np.array([0], dtype=np.uint8)
    assert trigrasp.to_graspnet(grasps)[0, 0] == 0


def test_acronym_transforms_of_a_known_grasp_and_back():
    T = known_grasp()
    A = trigrasp.to_acronym(T[None])[0]
    # The same axes; the hand's base 0.0891 m back along the approach: above the grasp.
    assert np.array_equal(A[:3, :3], T[:3, :3])
    assert np.allclose(A[:3, 3], [0, 0, 0.1 + 0.5 * (0.0659999996 + 0.112169998)])
    assert np.allclose(trigrasp.from_acronym(A[None])[0], T, atol=1e-15)
    assert np.allclose(trigrasp.to_acronym(T[None], offset=0.1)[0][:3, 3], [0, 0, 0.2])


def test_graspnet_export_of_labelled_grasps(files):
    labels = trigrasp.load_labels(str(files["jaw"] / "cube.off.h5"))
    rows = trigrasp.to_graspnet(labels, object_id=3)
    g = labels["grasps"]
    assert rows.shape == (len(g["q"]), 17)
    assert np.allclose(trigrasp.from_graspnet(rows), g["transforms"], atol=1e-12)
    ok = np.isfinite(g["min_mu"]) & (g["min_mu"] <= 1) & g["collision_free"].astype(bool)
    assert np.allclose(rows[ok, 0], 1.1 - g["min_mu"][ok]) and (rows[~ok, 0] == 0).all()
    assert (rows[:, 1] == g["width"]).all() and (rows[:, 16] == 3).all()
