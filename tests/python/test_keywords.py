"""The module's keywords, as their option tables give them: a keyword a function does not take is
a TypeError naming the nearest one, a value of the wrong type a TypeError naming the keyword, and a
bad value a ValueError with the command's message, its keyword in place of its flag."""

import numpy as np
import pytest

import trigrasp
from conftest import cli_error, mesh_path
from test_plan import flags_of, keyword_message, without_time


@pytest.fixture(scope="module")
def cube():
    return trigrasp.load(mesh_path("cube"))


def one_grasp(mesh):
    return np.array([0, 3, 6, 9]), np.full((4, 2), 0.25)


def unexpected(function, keyword, nearest):
    return ("%s() got an unexpected keyword argument '%s'; did you mean '%s'?"
            % (function, keyword, nearest))


def test_an_unknown_keyword_names_the_nearest_one(cube):
    faces, bary = one_grasp(cube)
    W = np.hstack([np.eye(6), -np.eye(6)])
    cases = [
        (lambda: trigrasp.plan(cube, mu=0.5, cone_edgez=8), "plan", "cone_edgez", "cone_edges"),
        (lambda: trigrasp.plan(cube, fingerz=3), "plan", "fingerz", "fingers"),
        (lambda: trigrasp.plan(cube, polish_efort="fast"), "plan", "polish_efort",
         "polish_effort"),
        (lambda: trigrasp.plan(cube, restart=2), "plan", "restart", "restarts"),
        (lambda: trigrasp.sample(cube, 10, evaluator_="fast"), "sample", "evaluator_",
         "evaluator"),
        (lambda: trigrasp.quality(cube, faces, bary, torque_scal="unit"), "quality",
         "torque_scal", "torque_scale"),
        (lambda: trigrasp.min_mu(cube, faces, bary, mu=0.5), "min_mu", "mu", "mesh"),
        (lambda: trigrasp.quality_of_wrenches(W, group=3), "quality_of_wrenches", "group",
         "group_size"),
        (lambda: trigrasp.load(mesh_path("cube"), patchs=""), "load", "patchs", "patches"),
        (lambda: trigrasp.Mesh(cube.vertices, cube.faces, patch_id=None), "Mesh", "patch_id",
         "patch_ids"),
    ]
    for call, function, keyword, nearest in cases:
        with pytest.raises(TypeError) as raised:
            call()
        assert str(raised.value) == unexpected(function, keyword, nearest)
    # The walker's keywords are not the sampler's.
    for keyword in ("K", "restarts", "step", "convergence", "finger_order", "trace"):
        with pytest.raises(TypeError) as raised:
            trigrasp.sample(cube, 10, **{keyword: 2})
        assert str(raised.value).startswith(
            "sample() got an unexpected keyword argument '%s'; did you mean '" % keyword)


def test_the_arguments_are_counted_and_named(cube):
    expect = [
        (lambda: trigrasp.plan(cube, 4), "plan() takes 1 positional argument but 2 were given"),
        (lambda: trigrasp.plan(), "plan() missing required argument: 'mesh'"),
        (lambda: trigrasp.sample(cube), "sample() missing required argument: 'evaluations'"),
        (lambda: trigrasp.plan(cube, mesh=cube),
         "plan() got multiple values for argument 'mesh'"),
        (lambda: trigrasp.plan("cube.off"), "plan(): mesh must be a trigrasp.Mesh, got str"),
        (lambda: trigrasp.load(3), "load(): path must be a str, got int"),
    ]
    for call, message in expect:
        with pytest.raises(TypeError) as raised:
            call()
        assert str(raised.value) == message
    # The keyword form of a positional parameter is the same call.
    a = trigrasp.sample(cube, 50, seed=2)
    b = trigrasp.sample(mesh=cube, evaluations=50, seed=2)
    assert without_time(a.to_dict()) == without_time(b.to_dict())


def test_a_value_of_the_wrong_type_names_its_keyword(cube):
    expect = [
        ({"fingers": "4"}, "fingers: expected an int, got str"),
        ({"fingers": 4.0}, "fingers: expected an int, got float"),
        ({"fingers": True}, "fingers: expected an int, got bool"),
        ({"mu": "0.5"}, "mu: expected a float, got str"),
        ({"seed": 1.5}, "seed: expected an int, got float"),
        ({"polish": "yes"}, "polish: expected a bool, got str"),
        ({"metric": 1}, "metric: expected a str, got int"),
        ({"max_span": [1.0]}, "max_span: expected a float, got list"),
    ]
    for kwargs, message in expect:
        with pytest.raises(TypeError) as raised:
            trigrasp.plan(cube, **kwargs)
        assert str(raised.value) == message


def test_a_value_out_of_its_types_range_is_a_value_error(cube):
    expect = [
        ({"fingers": 2 ** 40}, "fingers: out of range, got 1099511627776"),
        ({"seed": -1}, "seed: expected a non-negative integer, got -1"),
        ({"seed": 2 ** 64}, "seed: expected a non-negative integer, got 18446744073709551616"),
        ({"mu": float("nan")}, "mu: expected a finite number, got nan"),
        ({"max_span": float("inf")}, "max_span: expected a finite number, got inf"),
    ]
    for kwargs, message in expect:
        with pytest.raises(ValueError) as raised:
            trigrasp.plan(cube, **kwargs)
        assert str(raised.value) == message


# A bad value is the command's message with the keyword for the flag; every message names it.
BAD_VALUES = [
    {"contact": "sof"}, {"metric": "l2"}, {"evaluator": "slow"}, {"torque_origin": "centre"},
    {"convergence": "never"}, {"polish_effort": "slow"}, {"torque_scale": "big"},
    {"torsion": "abc"}, {"finger_order": "4,x"}, {"cone_edges": 300}, {"episodes": -2},
]


@pytest.mark.parametrize("bad", BAD_VALUES, ids=lambda o: ",".join("%s=%s" % i for i in o.items()))
def test_a_bad_value_raises_the_commands_message_with_its_keyword(cube, bad):
    with pytest.raises(ValueError) as raised:
        trigrasp.plan(cube, **bad)
    cli = cli_error("plan", mesh_path("cube"), *flags_of(bad))
    keyword = next(iter(bad))
    assert cli.startswith("--%s: " % keyword.replace("_", "-"))
    assert str(raised.value) == keyword_message(cli)
    assert str(raised.value).startswith(keyword + ": ")


def test_the_documented_example_messages():
    cube = trigrasp.load(mesh_path("cube"))
    with pytest.raises(ValueError) as raised:
        trigrasp.plan(cube, contact="sof")
    assert str(raised.value) == "contact: unknown contact type 'sof' (expected hard or soft)"
    with pytest.raises(TypeError) as raised:
        trigrasp.plan(cube, mu=0.5, cone_edgez=8)
    assert "cone_edges" in str(raised.value) and "\n" not in str(raised.value)


def test_numpy_scalars_are_numbers(cube):
    plain = trigrasp.plan(cube, K=10, restarts=2, fingers=3, mu=0.7, torque_scale=0.8, seed=4)
    numpy = trigrasp.plan(cube, K=np.int32(10), restarts=np.int64(2), fingers=np.uint8(3),
                          mu=np.float64(0.7), torque_scale=np.float64(0.8),
                          seed=np.uint64(4))
    assert without_time(plain.to_dict()) == without_time(numpy.to_dict())
    assert numpy.to_dict()["settings"]["torque_scale"] == "0.8"


def test_the_results_arrays_are_built_once(cube):
    r = trigrasp.plan(cube, K=10, restarts=2)
    assert r.faces is r.faces and r.points is r.points
    assert not r.points.flags.writeable
    with pytest.raises(ValueError):
        r.points[0, 0] = 1.0
