"""The mesh's options and the episode's bounds in Python: load(units=, strict=, fill_holes=) as
the commands' --units, --strict and --fill-holes, plan's max_evaluations and label's per
object; --units of smooth (with its patch file), plan-cloud and quality, and view and
simulate reading a result's mesh in its unit."""

import importlib.util
import json
import os
import re

import numpy as np
import pytest

import trigrasp

from conftest import MESHES, cli_error, cli_json, run_cli


def millimetre_copy(tmp_path, name):
    """datasets/meshes/NAME.off with every coordinate times 1000 (17 digits), faces as loaded."""
    mesh = trigrasp.load(os.path.join(MESHES, name + ".off"))
    path = tmp_path / (name + "_mm.off")
    lines = ["OFF", f"{mesh.num_vertices} {mesh.num_faces} 0"]
    lines += [" ".join(repr(float(x) * 1000.0) for x in v) for v in mesh.vertices]
    lines += ["3 " + " ".join(str(int(i)) for i in f) for f in mesh.faces]
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def test_a_millimetre_copy_loaded_with_units_mm_plans_the_metre_grasp(tmp_path):
    metre = trigrasp.load(os.path.join(MESHES, "joystick.off"))
    path = millimetre_copy(tmp_path, "joystick")
    milli = trigrasp.load(path, units="mm")
    assert abs(milli.vertices - metre.vertices).max() <= 1e-15  # a rounding per coordinate
    a = trigrasp.plan(metre, seed=4, K=40, restarts=3, threads=1)
    b = trigrasp.plan(milli, seed=4, K=40, restarts=3, threads=1)
    assert list(a.faces) == list(b.faces)
    assert abs(a.q - b.q) <= 1e-9 * abs(a.q)
    assert abs(a.points - b.points).max() <= 1e-10
    record = b.to_dict()
    assert record["mesh_input"]["units"] == "mm" and record["mesh_input"]["scale"] == 0.001
    assert record["settings"]["units"] == "mm"
    # The command with --units mm gives the same record, to the last bit.
    cli = cli_json("plan", path, "--units", "mm", "--seed", 4, "--K", 40, "--restarts", 3,
                   "--threads", 1)
    assert cli["q"] == record["q"] and cli["contacts"] == record["contacts"]


def test_the_mesh_keywords_are_refused_in_the_commands_words(tmp_path):
    path = os.path.join(MESHES, "cube.off")
    with pytest.raises(ValueError, match=r"^units: expected m, cm, mm or in, got 'km'$"):
        trigrasp.load(path, units="km")
    with pytest.raises(TypeError):
        trigrasp.load(path, strict="yes")
    fin = tmp_path / "fin.off"
    cube = trigrasp.load(path)
    a, b = (int(i) for i in cube.faces[0][:2])
    lines = ["OFF", f"{cube.num_vertices + 1} {cube.num_faces + 1} 0"]
    lines += [" ".join(repr(float(x)) for x in v) for v in cube.vertices] + ["0.5 0.5 0.5"]
    lines += ["3 " + " ".join(str(int(i)) for i in f) for f in cube.faces]
    lines += [f"3 {a} {b} {cube.num_vertices}"]
    fin.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match="1 non-manifold edge"):
        trigrasp.load(str(fin), strict=True)
    assert trigrasp.load(str(fin)).num_faces == cube.num_faces + 1


def test_max_evaluations_bounds_a_plan_and_names_its_termination():
    mesh = trigrasp.load(os.path.join(MESHES, "joystick.off"))
    r = trigrasp.plan(mesh, seed=5, max_evaluations=500, threads=2)
    assert r.evaluations <= 500
    assert r.termination == "evaluation_limit"
    again = trigrasp.plan(mesh, seed=5, max_evaluations=500, threads=1)
    assert again.q == r.q and list(again.faces) == list(r.faces)
    with pytest.raises(ValueError, match=r"^max_evaluations: max_evaluations must be 0"):
        trigrasp.plan(mesh, max_evaluations=50)


def test_label_bounds_each_object_in_python(tmp_path):
    """label's max_evaluations is the object's: too small for its episodes it is refused naming
    the keyword, before anything is written; within it, each object's line records the
    evaluations and the termination."""
    data = tmp_path / "data"
    data.mkdir()
    (data / "cube.off").write_text(open(os.path.join(MESHES, "cube.off")).read())
    with pytest.raises(ValueError, match=r"^max_evaluations: the bound is per object, shared "
                                         r"among its 2 planner episodes .* at least 46, got 40$"):
        trigrasp.label(str(data), out=str(tmp_path / "refused"), grasps=150, K=20, restarts=3,
                       max_evaluations=40)
    assert not (tmp_path / "refused").exists()
    [line] = trigrasp.label(str(data), out=str(tmp_path / "out"), grasps=150, K=20, restarts=3,
                            max_evaluations=100, threads=2)
    assert line["termination"] == "evaluation_limit"
    assert 0 < line["evaluations"] <= 100


def page_data(html):
    """The data a view page draws (its trigrasp-data script)."""
    match = re.search(r'<script type="application/json" id="trigrasp-data">(.*?)</script>', html,
                      re.S)
    return json.loads(match.group(1).replace("<\\/", "</"))


def millimetre_patches(tmp_path, name):
    """NAME.patches.json beside the millimetre copy of NAME, every length times 1000 (the
    patch file's format: datasets/README.md), "units" "mm"."""
    with open(os.path.join(MESHES, name + ".patches.json")) as f:
        patches = json.load(f)
    times = lambda v: [x * 1000.0 for x in v]  # noqa: E731
    for p in patches["patches"]:
        for key in ("point", "axis_point", "center", "height_range", "solid_height_range"):
            if key in p:
                p[key] = times(p[key])
        if "radius" in p:
            p["radius"] *= 1000.0
        for key in ("polygon", "control_points"):
            if key in p:
                p[key] = [times(q) for q in p[key]]
        for hole in p.get("holes", []):
            hole["center"] = times(hole["center"])
            hole["radius"] *= 1000.0
    patches["units"] = "mm"
    (tmp_path / (name + "_mm.patches.json")).write_text(json.dumps(patches))


def test_smooth_on_a_millimetre_copy_with_units_mm_finds_the_metre_grasp(tmp_path):
    # Planes (c_shape) and a cylinder, a sphere and holed planes (joystick).
    for name in ("c_shape", "joystick"):
        path = millimetre_copy(tmp_path, name)
        millimetre_patches(tmp_path, name)
        common = dict(seed=2, K=30, restarts=2, threads=1, max_iter=30)
        a = trigrasp.smooth(os.path.join(MESHES, name + ".off"), **common)
        b = trigrasp.smooth(path, units="mm", **common)
        assert list(a.patches) == list(b.patches), name
        assert abs(a.q - b.q) <= 1e-7 * abs(a.q), name
        # Ipopt's iterates carry the last bits the x1000 / x1e-3 round trip moves, and Q is flat
        # along a face near its optimum: the contacts agree to a tenth of a millimetre.
        assert abs(a.points - b.points).max() <= 1e-4, name
        assert b.to_dict()["mesh_input"]["units"] == "mm"
        # A Mesh loaded in millimetres carries its unit; the command reads the same.
        c = trigrasp.smooth(trigrasp.load(path, units="mm"), **common)
        assert c.q == b.q
        args = ["--seed", 2, "--K", 30, "--restarts", 2, "--threads", 1, "--max-iter", 30]
        cli = cli_json("smooth", path, "--units", "mm", *args)
        assert cli["q"] == b.q and cli["contacts"] == b.to_dict()["contacts"]
    # The patch file's own unit must be the mesh's reading.
    message = cli_error("smooth", path, "--seed", 2)
    assert message.endswith("joystick_mm.patches.json: its lengths are in mm (\"units\"), the "
                            "mesh is read in m (--units)"), message
    with pytest.raises(ValueError, match=r"^units: the Mesh was loaded with its own units"):
        trigrasp.smooth(trigrasp.load(path, units="mm"), units="mm")


def test_plan_cloud_reads_a_millimetre_cloud_and_mesh_with_units_mm(tmp_path):
    metre_mesh = os.path.join(MESHES, "joystick.off")
    path = millimetre_copy(tmp_path, "joystick")
    common = dict(seed=3, K=30, restarts=2, threads=1, points=1500)
    a = trigrasp.plan_cloud(from_mesh=metre_mesh, **common)
    b = trigrasp.plan_cloud(from_mesh=path, units="mm", **common)
    assert list(a.point_indices) == list(b.point_indices)
    assert abs(a.q - b.q) <= 1e-7 * abs(a.q)
    assert abs(a.q_true - b.q_true) <= 1e-7 * abs(a.q_true)
    assert abs(a.points - b.points).max() <= 1e-9
    # A cloud file in millimetres with its millimetre mesh: the metre cloud's grasp.
    mesh = trigrasp.load(metre_mesh)
    rng = np.random.default_rng(7)
    points = mesh.vertices[rng.choice(mesh.num_vertices, size=min(800, mesh.num_vertices),
                                      replace=False)]
    metre_cloud, milli_cloud = tmp_path / "cloud_m.ply", tmp_path / "cloud_mm.ply"
    head = (f"ply\nformat ascii 1.0\nelement vertex {len(points)}\n"
            "property double x\nproperty double y\nproperty double z\nend_header\n")
    for file, factor in ((metre_cloud, 1.0), (milli_cloud, 1000.0)):
        file.write_text(head + "".join(" ".join(repr(float(x) * factor) for x in p) + "\n"
                                       for p in points))
    file_args = dict(seed=3, K=30, restarts=2, threads=1)
    fa = trigrasp.plan_cloud(str(metre_cloud), mesh=metre_mesh, **file_args)
    fb = trigrasp.plan_cloud(str(milli_cloud), mesh=path, units="mm", **file_args)
    assert list(fa.point_indices) == list(fb.point_indices)
    assert abs(fa.q - fb.q) <= 1e-7 * abs(fa.q)
    assert fb.to_dict()["settings"]["units"] == "mm"
    assert fb.to_dict()["mesh_input"]["scale"] == 0.001


def test_quality_reads_a_millimetre_mesh_and_contacts_with_units_mm(tmp_path):
    path = millimetre_copy(tmp_path, "joystick")
    grasp = trigrasp.plan(trigrasp.load(os.path.join(MESHES, "joystick.off")), seed=1, K=30,
                          restarts=2, threads=1)
    metre = {"contacts": [{"p": list(map(float, p)), "n": list(map(float, n))}
                          for p, n in zip(grasp.points, grasp.normals)]}
    milli = {"contacts": [{"p": [x * 1000.0 for x in c["p"]], "n": c["n"]}
                          for c in metre["contacts"]]}
    faces = {"contacts": [{"face": int(f), "bary": list(map(float, b))}
                          for f, b in zip(grasp.faces, grasp.bary)]}
    code, out, err = run_cli("quality", "--mesh", os.path.join(MESHES, "joystick.off"),
                             stdin=json.dumps(metre) + "\n")
    assert code == 0, err
    q_metre = json.loads(out)["q"]
    assert abs(q_metre - grasp.q) <= 1e-12
    code, out, err = run_cli("quality", "--mesh", path, "--units", "mm",
                             stdin=json.dumps(milli) + "\n" + json.dumps(faces) + "\n")
    assert code == 0, err
    lines = [json.loads(line) for line in out.splitlines()]
    assert abs(lines[0]["q"] - q_metre) <= 1e-9 * q_metre
    assert abs(lines[1]["q"] - q_metre) <= 1e-9 * q_metre
    # A line's own torque origin and scale are lengths of the same unit.
    own = {"torque_origin": [0.01, -0.02, 0.05], "torque_scale": 0.07}
    code, out, err = run_cli("quality", "--mesh", os.path.join(MESHES, "joystick.off"),
                             stdin=json.dumps({**metre, **own}) + "\n")
    assert code == 0, err
    q_own = json.loads(out)["q"]
    assert abs(q_own - q_metre) > 1e-3  # another torque convention, another Q
    own_mm = {"torque_origin": [x * 1000.0 for x in own["torque_origin"]], "torque_scale": 70.0}
    code, out, err = run_cli("quality", "--mesh", path, "--units", "mm",
                             stdin=json.dumps({**milli, **own_mm}) + "\n")
    assert code == 0, err
    assert abs(json.loads(out)["q"] - q_own) <= 1e-9 * abs(q_own)


def test_view_and_simulate_read_the_mesh_as_the_result_was_planned(tmp_path):
    path = millimetre_copy(tmp_path, "cube")
    result = trigrasp.plan(trigrasp.load(path, units="mm"), seed=1, K=30, restarts=2, threads=1)
    record = tmp_path / "grasp.json"
    record.write_text(json.dumps(result.to_dict()))
    # The page of the millimetre file read as its record says is the metre cube's page.
    metre = trigrasp.plan(trigrasp.load(os.path.join(MESHES, "cube.off")), seed=1, K=30,
                          restarts=2, threads=1)
    data = [page_data(trigrasp.view(path, str(record))),
            page_data(trigrasp.view(os.path.join(MESHES, "cube.off"), metre))]
    assert data[0]["marker_radius"] == pytest.approx(data[1]["marker_radius"], rel=1e-12)
    assert data[0]["camera"]["position"] == pytest.approx(data[1]["camera"]["position"], rel=1e-9)
    code, out, err = run_cli("view", path, record, "--out", tmp_path / "cli.html")
    assert code == 0, err
    assert page_data((tmp_path / "cli.html").read_text()) == data[0]
    if importlib.util.find_spec("trigrasp_simulate") is None:
        pytest.skip("built without MuJoCo")
    metre_record = tmp_path / "metre.json"
    metre_record.write_text(json.dumps(metre.to_dict()))
    sims = []
    for mesh, grasp in ((path, record), (os.path.join(MESHES, "cube.off"), metre_record)):
        code, out, err = run_cli("simulate", mesh, grasp, "--directions", 2, "--bisections", 3,
                                 "--threads", 1)
        assert code == 0, err
        sims.append(json.loads(out))
    # --units says the same, or is refused for a result planned in another unit; a record made
    # elsewhere (no mesh_input) takes it.
    code, out, err = run_cli("simulate", path, record, "--units", "mm", "--directions", 2,
                             "--bisections", 3, "--threads", 1)
    assert code == 0, err
    assert json.loads(out)["q_sim"] == sims[0]["q_sim"]
    assert cli_error("simulate", path, record, "--units", "cm") == (
        "--units cm: %s was planned on the mesh read in mm" % record)
    bare = tmp_path / "bare.json"
    bare.write_text(json.dumps({"contacts": result.to_dict()["contacts"]}))
    code, out, err = run_cli("simulate", path, bare, "--units", "mm", "--directions", 2,
                             "--bisections", 3, "--threads", 1)
    assert code == 0, err
    assert json.loads(out)["mass"] == pytest.approx(sims[1]["mass"], rel=1e-9)
    # The millimetre file read in millimetres is the metre cube in physics: the same object, the
    # same contacts, the same outcome.
    assert abs(sims[0]["q"] - result.q) <= 1e-6
    assert sims[0]["mass"] == pytest.approx(sims[1]["mass"], rel=1e-9)
    assert (sims[0]["held"], sims[0]["failed"]) == (sims[1]["held"], sims[1]["failed"])
    assert sims[0]["q_sim"] == pytest.approx(sims[1]["q_sim"], rel=1e-3)
    for a, b in zip(sims[0]["contacts"], sims[1]["contacts"]):
        assert a["distance"] == pytest.approx(b["distance"], rel=1e-3, abs=1e-7)
