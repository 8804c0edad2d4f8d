"""Robust scores (--robust) in plan, plan-jaw, quality, Python and label: one definition, and
without perturbations they are the plain grasp's."""
import json
import shutil

import h5py
import numpy as np
import pytest

from conftest import mesh_path, run_trigrasp

trigrasp = pytest.importorskip("trigrasp")

STILL = ["--contact-std", 0, "--mu-std", 0, "--translation-std", 0, "--rotation-std", 0]


def record(*args):
    return json.loads(run_trigrasp(*args).stdout)


def test_python_and_the_command_give_the_same_robust_scores():
    args = ["--K", 20, "--restarts", 2, "--seed", 3, "--robust", 15]
    cli = record("plan", mesh_path("joystick"), *args)
    mesh = trigrasp.load(mesh_path("joystick"))
    py = trigrasp.plan(mesh, K=20, restarts=2, seed=3, robust=15).to_dict()
    assert py["robust"] == cli["robust"] and cli["robust"]["samples"] == 15
    assert 0 <= cli["robust"]["pfc"] <= 1 and cli["robust"]["q_p05"] <= cli["robust"]["q_mean"]
    assert cli["settings"]["robust"]["contact_std"] == 0.0025
    # Another seed, other draws.
    other = record("plan", mesh_path("joystick"), *args[:-4], "--seed", 4, "--robust", 15)
    assert other["robust"] != cli["robust"]


@pytest.mark.parametrize("command", ["plan", "plan-jaw"])
def test_without_perturbations_the_robust_scores_are_the_grasps(command):
    extra = ["--max-width", 0.08] if command == "plan-jaw" else []
    r = record(command, mesh_path("cube"), "--K", 20, "--restarts", 2, "--robust", 6, *STILL,
               *extra)
    assert r["robust"]["pfc"] == (1.0 if r["force_closure"] else 0.0)
    assert r["robust"]["q_mean"] == pytest.approx(r["q"], rel=1e-9, abs=1e-12)
    assert r["robust"]["q_p05"] == pytest.approx(r["q"], rel=1e-9, abs=1e-12)


def test_quality_lines_get_robust_scores_from_their_line_numbers_stream():
    line = json.dumps({"contacts": [{"face": f, "bary": [0.3, 0.3]} for f in (0, 3, 6, 9)]})
    out = run_trigrasp("quality", "--mesh", mesh_path("cube"), "--robust", 10, "--seed", 2,
                       input=line + "\n" + line + "\n").stdout.splitlines()
    first, second = json.loads(out[0]), json.loads(out[1])
    assert first["q"] == second["q"] and first["robust"] != second["robust"]
    still = json.loads(run_trigrasp("quality", "--mesh", mesh_path("cube"), "--robust", 4,
                                    *STILL, input=line + "\n").stdout)
    assert still["robust"] == {"samples": 4, "pfc": 1.0, "q_mean": pytest.approx(still["q"]),
                               "q_p05": pytest.approx(still["q"])}
    refused = run_trigrasp("quality", "--robust", 4, check=False,
                           input=json.dumps({"contacts": [{"p": [0, 0, 0], "n": [1, 0, 0]}]}))
    assert json.loads(refused.stdout)["error"] == \
        "line 1: --robust needs --mesh: the surface the contacts move on"


def test_label_robust_scores_without_perturbations_are_the_grasps(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    shutil.copy(mesh_path("cube"), data / "cube.off")
    run_trigrasp("label", data, "--out", tmp_path / "out", "--planner", "plan-jaw",
                 "--max-width", 0.08, "--grasps", 20, "--K", 10, "--restarts", 2, "--robust", 3,
                 *STILL)
    with h5py.File(tmp_path / "out" / "objects" / "cube.off.h5", "r") as f:
        g = {k: v[()] for k, v in f["grasps"].items()}
    # The cube is convex: the jaw closing from its open width finds the grasp's own contacts.
    assert (g["pfc"] == g["force_closure"]).all()
    assert np.allclose(g["q_mean"], g["q_soft"], rtol=1e-9, atol=1e-12)
    assert np.allclose(g["q_p05"], g["q_soft"], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("mesh, keywords", [
    ("joystick", {}),
    ("teapot", {"contact": "soft", "mu": 0.4, "contact_std": 0.004, "mu_std": 0.05,
                "translation_std": 0.002, "rotation_std": 0.1}),
])
def test_python_quality_gives_the_commands_robust_scores(mesh, keywords):
    """quality(robust=...) of a batch is `trigrasp quality --robust` of the same grasps as lines,
    grasp b as line b + 1, for the same seed; on one thread and on two."""
    m = trigrasp.load(mesh_path(mesh))
    rng = np.random.default_rng(5)
    faces = rng.integers(0, m.faces.shape[0], size=(12, 3))
    u = rng.uniform(0.05, 0.45, size=(12, 3, 2))
    flags = [a for k, v in keywords.items() for a in ("--" + k.replace("_", "-"), v)]
    lines = "".join(json.dumps({"contacts": [{"face": int(f), "bary": [float(a), float(b)]}
                                             for f, (a, b) in zip(fs, us)]}) + "\n"
                    for fs, us in zip(faces, u))
    out = run_trigrasp("quality", "--mesh", mesh_path(mesh), "--robust", 25, "--seed", 7, *flags,
                       input=lines).stdout.splitlines()
    cli = [json.loads(line) for line in out]
    for threads in (1, 2):
        py = trigrasp.quality(m, faces, u, robust=25, seed=7, threads=threads, **keywords)
        assert py["samples"] == 25
        assert np.allclose(py["q"], [c["q"] for c in cli], rtol=0, atol=1e-12)
        for key in ("pfc", "q_mean", "q_p05"):
            assert np.allclose(py[key], [c["robust"][key] for c in cli], rtol=0, atol=1e-12), key
    # The draws vary: some grasps are neither always nor never in force closure, and another seed
    # gives other scores.
    assert any(0 < c["robust"]["pfc"] < 1 for c in cli)
    other = trigrasp.quality(m, faces, u, robust=25, seed=8, **keywords)
    assert not np.array_equal(other["q_mean"], py["q_mean"])
    # One grasp: floats, from the first stream (line 1's); without robust, Q alone as before.
    one = trigrasp.quality(m, faces[0], u[0], robust=25, seed=7, **keywords)
    assert one["q_mean"] == py["q_mean"][0] and isinstance(one["pfc"], float)
    assert isinstance(trigrasp.quality(m, faces[3], u[3], **keywords), float)
    with pytest.raises(ValueError, match="contact_std"):
        trigrasp.quality(m, faces, u, robust=5, contact_std=-1.0)
