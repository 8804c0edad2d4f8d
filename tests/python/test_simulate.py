"""trigrasp.simulate: the command's records, from a path or from Results, and its errors; the
module imports without MuJoCo (the run is the module trigrasp_simulate, loaded on the first
call)."""

import importlib.util
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import trigrasp
from conftest import MESHES, run_cli

CUBE = os.path.join(MESHES, "cube.off")
HAS_PHYSICS = importlib.util.find_spec("trigrasp_simulate") is not None
needs_physics = pytest.mark.skipif(not HAS_PHYSICS, reason="built without MuJoCo")
FAST = {"directions": 2, "bisections": 3, "threads": 1}


def test_import_loads_no_physics():
    code = "import sys, trigrasp; print('trigrasp_simulate' in sys.modules, callable(trigrasp.simulate))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "True"]


def test_the_keywords_are_the_commands_options():
    doc = trigrasp.simulate.__doc__
    assert doc.startswith("simulate(mesh: str, result: str | dict | Result | list, *, density: ")
    for keyword in ("fingertip_radius", "grip_weights", "min_q_sim", "directions", "seed"):
        assert keyword + ":" in doc
    with pytest.raises(TypeError, match="did you mean 'directions'"):
        trigrasp.simulate(CUBE, {}, directons=3)


@needs_physics
def test_a_result_gives_the_commands_record(tmp_path):
    mesh = trigrasp.load(CUBE)
    result = trigrasp.plan(mesh, seed=1)
    path = tmp_path / "g.json"
    path.write_text(json.dumps(result.to_dict()))
    from_result = trigrasp.simulate(CUBE, result, **FAST)
    from_path = trigrasp.simulate(CUBE, str(path), **FAST)
    code, out, err = run_cli("simulate", CUBE, path, "--directions", 2, "--bisections", 3,
                             "--threads", 1)
    assert code == 0, err
    from_cli = json.loads(out)
    for r in (from_result, from_path, from_cli):
        r.pop("seconds")
        r.pop("result")
    assert from_path == from_cli
    assert from_result == from_cli
    assert from_cli["held"] is True
    assert abs(from_cli["q"] - result.q) < 1e-6
    both = trigrasp.simulate(CUBE, [result, result.to_dict()], **FAST)
    assert isinstance(both, list) and len(both) == 2


@needs_physics
def test_a_bad_value_is_the_commands_message():
    with pytest.raises(ValueError, match=r"^timestep: timestep must be > 0, got -1$"):
        trigrasp.simulate(CUBE, {"contacts": []}, timestep=-1.0)
    with pytest.raises(ValueError, match="not a unit vector"):
        trigrasp.simulate(CUBE, {"contacts": [{"p": [0.025, 0, 0], "n": [2, 0, 0]}]})


@needs_physics
def test_the_fingertips_are_the_radius_the_grasp_was_planned_for(tmp_path):
    result = trigrasp.plan(trigrasp.load(CUBE), seed=2, K=20, restarts=2, fingertip_radius=0.004)
    assert result.to_dict()["settings"]["fingertip_radius"] == 0.004
    planned = trigrasp.simulate(CUBE, result, **FAST)
    assert planned["fingertip_radius"] == 0.004
    assert planned["settings"]["fingertip_radius"] == 0.004
    given = trigrasp.simulate(CUBE, result, fingertip_radius=0.003, **FAST)
    assert given["fingertip_radius"] == 0.003
    point = trigrasp.simulate(CUBE, trigrasp.plan(trigrasp.load(CUBE), seed=2, K=20, restarts=2),
                              **FAST)
    assert point["fingertip_radius"] == pytest.approx(min(5e-3, 0.1 * 0.025 * 3 ** 0.5))
    # Two grasps planned for other fingertips cannot share one scene.
    path = tmp_path / "two.jsonl"
    path.write_text(json.dumps(result.to_dict()) + "\n" +
                    json.dumps(trigrasp.plan(trigrasp.load(CUBE), seed=3, K=20, restarts=2,
                                             fingertip_radius=0.002).to_dict()) + "\n")
    code, out, err = run_cli("simulate", CUBE, path, "--directions", 2)
    assert code == 2
    assert err.strip().endswith("line 2 was planned for another --fingertip-radius than line 1; "
                                "give simulate --fingertip-radius"), err


@needs_physics
def test_a_jaw_result_is_held_by_the_jaw_and_the_gripper_keyword_chooses():
    mesh = trigrasp.load(CUBE)
    result = trigrasp.plan_jaw(mesh, max_width=0.08, seed=1)
    jaw = trigrasp.simulate(CUBE, result, directions=0, threads=1)
    assert jaw["gripper"] == "jaw"
    assert jaw["held"] and jaw["lift_held"] and jaw["shake_held"], jaw
    assert jaw["settings"]["gripper"] == "auto"
    # Half the grip the weight needs at mu = 0.5: the lift drops it.
    weak = trigrasp.simulate(CUBE, result, directions=0, threads=1, grip=0.3)
    assert not weak["held"] and not weak["lift_held"]
    tips = trigrasp.simulate(CUBE, result, directions=0, threads=1, gripper="fingertips")
    assert tips["gripper"] == "fingertips" and tips["lift_held"] is None
    with pytest.raises(ValueError,
                       match=r"^gripper: unknown gripper 'hand' \(expected auto, fingertips or jaw\)$"):
        trigrasp.simulate(CUBE, result, gripper="hand")


@needs_physics
def test_label_simulate_writes_what_simulate_says_of_each_grasp(tmp_path):
    import h5py

    folder = tmp_path / "objects"
    folder.mkdir()
    (folder / "cube.off").write_text(open(CUBE).read())
    jaw_record = json.loads(run_cli("plan-jaw", CUBE, "--max-width", 0.08, "--K", 10,
                                    "--restarts", 1)[1])
    for planner, extra in (("plan", []), ("plan-jaw", ["--max-width", 0.08])):
        out = tmp_path / planner
        code, _, err = run_cli("label", folder, "--out", out, "--planner", planner,
                               "--grasps", 3, "--threads", 2, "--simulate", *extra)
        assert code == 0, err
        with h5py.File(out / "objects" / "cube.off.h5") as f:
            g = f["grasps"]
            held, q_sim = g["held"][:], g["q_sim"][:]
            records = []
            for i in range(len(held)):
                record = {"contacts": [{"p": list(map(float, p)), "n": list(map(float, n))}
                                       for p, n in zip(g["contacts"][i], g["normals"][i])]}
                if planner == "plan-jaw":
                    record.update(planner="plan-jaw", pose=g["transforms"][i].tolist(),
                                  width=float(g["width"][i]), settings=jaw_record["settings"])
                records.append(record)
        path = tmp_path / (planner + ".jsonl")
        path.write_text("".join(json.dumps(r) + "\n" for r in records))
        code, out_text, err = run_cli("simulate", CUBE, path, "--threads", 2)
        assert code == 0, err
        sims = [json.loads(line) for line in out_text.splitlines()]
        assert [int(s["held"]) for s in sims] == list(held), planner
        for s, q in zip(sims, q_sim):
            if s["q_sim"] is None:
                assert np.isnan(q)
            else:
                assert s["q_sim"] == q, planner
        assert held.any(), planner  # the cube's positives hold
