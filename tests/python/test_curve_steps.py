"""--curve-steps: the record's curve as its steps, which the pipeline reads instead of --curve.

The steps, expanded, must be the --curve array of the same episode to the last bit (the pipeline's
own reader, analysis/pipeline.py curve_at, does the expanding), and the switch must leave every
result of the episode as it is without it.
"""

import json
import os
import sys

import numpy as np
import pytest

from conftest import MESHES, ROOT, run_trigrasp

sys.path.insert(0, os.path.join(ROOT, "analysis"))
import pipeline  # noqa: E402


def records(*args):
    out = run_trigrasp(*args).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def check_steps(record, every_evaluation=True):
    """every_evaluation: the curve has one value per evaluation of the record (a polished
    record counts a few evaluations that its curve does not have)."""
    steps = record["curve_steps"]["steps"]
    curve = np.array([np.nan if v is None else v for v in record["curve"]], dtype=float)
    assert record["curve_steps"]["length"] == len(curve)
    if every_evaluation:
        assert len(curve) == record["evaluations"]
    at = [s[0] for s in steps]
    assert at[0] == 1 and all(b > a for a, b in zip(at, at[1:]))
    # A step is where the value changes, and nowhere else.
    changes = 1 + int(np.count_nonzero(curve[1:] != curve[:-1]))
    assert len(steps) == changes
    expanded = pipeline.curve_at(record, np.arange(len(curve) + 3))
    assert np.array_equal(expanded[:len(curve)], curve, equal_nan=True)
    assert np.all(expanded[len(curve):] == curve[-1])  # held past the end, as Fig. 7 averages
    # A record with the steps alone reads the same.
    alone = {k: v for k, v in record.items() if k != "curve"}
    assert pipeline.curve_length(alone) == len(curve)
    assert np.array_equal(pipeline.curve_at(alone, np.arange(len(curve))), curve, equal_nan=True)


@pytest.mark.parametrize("mesh", ["teapot", "sphere"])
def test_plan_steps_are_the_curve_and_leave_the_result(mesh):
    path = os.path.join(MESHES, mesh + ".off")
    common = [path, "--K", 30, "--restarts", 4, "--mu", 1.0, "--seed", 5, "--episodes", 3,
              "--threads", 1]
    with_steps = records("plan", *common, "--curve", "--curve-steps", "--trace")
    plain = records("plan", *common)
    for a, b in zip(with_steps, plain):
        check_steps(a)
        # Recording the curve orders each batch of candidates as the paper does (not by their
        # bounds): only the work done differs, never the result or the number of evaluations.
        for key in ("q", "contacts", "evaluations", "triangles_visited", "triangles_visited_all",
                    "threshold", "best_restart", "start_q", "restarts"):
            assert a[key] == b[key], key
    assert any(len(r["curve_steps"]["steps"]) > 5 for r in with_steps)


def test_polished_plan_and_sample_steps_are_the_curve():
    path = os.path.join(MESHES, "joystick.off")
    for record in records("plan", path, "--K", 20, "--restarts", 3, "--polish", "--seed", 2,
                          "--episodes", 2, "--curve", "--curve-steps"):
        check_steps(record, every_evaluation=False)
    for record in records("sample", path, "--evaluations", 400, "--seed", 2, "--episodes", 2,
                          "--curve", "--curve-steps"):
        check_steps(record)


def test_steps_alone_are_what_the_record_carries():
    path = os.path.join(MESHES, "cube.off")
    (record,) = records("plan", path, "--K", 10, "--restarts", 2, "--episodes", 1,
                        "--curve-steps")
    assert "curve" not in record and record["curve_steps"]["length"] == record["evaluations"]
