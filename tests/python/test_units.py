"""The mesh's options and the episode's bounds in Python: load(units=, strict=, fill_holes=) as
the commands' --units, --strict and --fill-holes, plan's max_evaluations and label's per object."""

import json
import os

import pytest

import trigrasp

from conftest import MESHES, cli_json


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
