"""The functions of every other command (plan_jaw, smooth, plan_cloud, label, view): keywords from
their commands' option tables, so a keyword a function does not take is a TypeError naming the
nearest one, a bad value the command's ValueError with the keyword for the flag; their results'
arrays are built once."""

import importlib.util
import json

import pytest

import trigrasp
from conftest import cli_error, mesh_path, run_cli
from test_plan import flags_of, keyword_message

CUBE = mesh_path("cube")


def built(module):
    return importlib.util.find_spec("trigrasp." + module) is not None


def skip_unless(module):
    return pytest.mark.skipif(not built(module), reason="trigrasp.%s is not built" % module)


@pytest.fixture(scope="module")
def cube():
    return trigrasp.load(CUBE)


def unexpected(function, keyword, nearest):
    return ("%s() got an unexpected keyword argument '%s'; did you mean '%s'?"
            % (function, keyword, nearest))


# (function, its module or None, positional arguments, a wrong keyword, the nearest keyword)
TYPOS = [
    ("plan_jaw", None, ("cube",), {"max_width": 0.1, "max_widht": 0.1}, "max_widht", "max_width"),
    ("plan_jaw", None, ("cube",), {"max_width": 0.1, "aproaches": 4}, "aproaches", "approaches"),
    ("view", None, ("cube", "r.json"), {"episod": 2}, "episod", "episode"),
    ("smooth", "_smooth", (CUBE,), {"max_iters": 3}, "max_iters", "max_iter"),
    ("smooth", "_smooth", (CUBE,), {"cone_edgez": 8}, "cone_edgez", "cone_edges"),
    ("plan_cloud", "_cloud", (), {"from_mseh": CUBE}, "from_mseh", "from_mesh"),
    ("plan_cloud", "_cloud", (), {"from_mesh": CUBE, "nosie": 0.1}, "nosie", "noise"),
    ("label", "_label", ("x",), {"out": "y", "grasp": 2}, "grasp", "grasps"),
    ("label", "_label", ("x",), {"out": "y", "max_widht": 0.1}, "max_widht", "max_width"),
]


@pytest.mark.parametrize("function, module, args, kwargs, keyword, nearest", TYPOS,
                         ids=[t[4] for t in TYPOS])
def test_an_unknown_keyword_names_the_nearest_one(cube, function, module, args, kwargs, keyword,
                                                  nearest):
    if module and not built(module):
        pytest.skip("trigrasp.%s is not built" % module)
    args = tuple(cube if a == "cube" else a for a in args)
    with pytest.raises(TypeError) as raised:
        getattr(trigrasp, function)(*args, **kwargs)
    assert str(raised.value) == unexpected(function, keyword, nearest)


def test_wrong_types_and_missing_arguments(cube):
    expect = [
        (lambda: trigrasp.plan_jaw(cube), "plan_jaw() missing required argument: 'max_width'"),
        (lambda: trigrasp.plan_jaw(cube, max_width="0.1"), "max_width: expected a float, got str"),
        (lambda: trigrasp.plan_jaw(CUBE, max_width=0.1),
         "plan_jaw(): mesh must be a trigrasp.Mesh, got str"),
        (lambda: trigrasp.view(cube), "view() missing required argument: 'result'"),
        (lambda: trigrasp.view(cube, 3), "view(): result must be a result, its to_dict() or a "
                                         "result file's path, got int"),
        (lambda: trigrasp.view(3, {}), "view(): mesh must be a trigrasp.Mesh or a str, got int"),
        (lambda: trigrasp.view(cube, "r.json", episode="1"), "episode: expected an int, got str"),
    ]
    if built("_smooth"):
        expect += [
            (lambda: trigrasp.smooth(), "smooth() missing required argument: 'mesh'"),
            (lambda: trigrasp.smooth(3), "smooth(): mesh must be a str, os.PathLike or "
                                         "trigrasp.Mesh, got int"),
            (lambda: trigrasp.smooth(CUBE, max_iter=1.5), "max_iter: expected an int, got float"),
        ]
    if built("_cloud"):
        expect += [
            (lambda: trigrasp.plan_cloud(CUBE, 2),
             "plan_cloud() takes 1 positional argument but 2 were given"),
            (lambda: trigrasp.plan_cloud(from_mesh=CUBE, cloud_torque="yes"),
             "cloud_torque: expected a bool, got str"),
        ]
    if built("_label"):
        expect += [
            (lambda: trigrasp.label(CUBE), "label() missing required argument: 'out'"),
            (lambda: trigrasp.label(out="x"), "label() missing required argument: 'input'"),
            (lambda: trigrasp.label([CUBE], out="x", planner="plan-jaw"),
             "label() missing required argument: 'max_width' (required with planner='plan-jaw')"),
            (lambda: trigrasp.label([3], out="x"),
             "label(): input must be a str, os.PathLike or trigrasp.Mesh, got int"),
            (lambda: trigrasp.label(CUBE, out="x", grasps="2"), "grasps: expected an int, got str"),
        ]
    for call, message in expect:
        with pytest.raises(TypeError) as raised:
            call()
        assert str(raised.value) == message


# A bad value: the command's message with the keyword for its flag.
JAW_BAD = [{"max_width": -1.0}, {"max_width": 0.1, "min_width": 0.2},
           {"max_width": 0.1, "approaches": 0}, {"max_width": 0.1, "torsion": "abc"}]


@pytest.mark.parametrize("bad", JAW_BAD, ids=lambda o: ",".join("%s=%s" % i for i in o.items()))
def test_plan_jaw_raises_the_commands_message(cube, bad):
    with pytest.raises(ValueError) as raised:
        trigrasp.plan_jaw(cube, **bad)
    cli = cli_error("plan-jaw", CUBE, *flags_of(bad))
    assert cli.startswith("--")
    assert str(raised.value) == keyword_message(cli)


SMOOTH_BAD = [{"max_iter": -1}, {"gradient": "exact"}, {"tol": -1.0}, {"assign": "1,x"},
              {"metric": "l2"}, {"patches": "/nonexistent.patches.json"}]


@skip_unless("_smooth")
@pytest.mark.parametrize("bad", SMOOTH_BAD, ids=lambda o: ",".join("%s=%s" % i for i in o.items()))
def test_smooth_raises_the_commands_message(bad):
    with pytest.raises(ValueError) as raised:
        trigrasp.smooth(CUBE, **bad)
    assert str(raised.value) == keyword_message(cli_error("smooth", CUBE, *flags_of(bad)))


CLOUD_BAD = [{"points": 0}, {"noise": -0.1}, {"k": 1}, {"step_radius": -1.0}, {"orient_k": 0}]


@skip_unless("_cloud")
@pytest.mark.parametrize("bad", CLOUD_BAD, ids=lambda o: ",".join("%s=%s" % i for i in o.items()))
def test_plan_cloud_raises_the_commands_message(bad):
    with pytest.raises(ValueError) as raised:
        trigrasp.plan_cloud(from_mesh=CUBE, **bad)
    cli = cli_error("plan-cloud", "--from-mesh", CUBE, *flags_of(bad))
    assert str(raised.value) == keyword_message(cli)


@skip_unless("_cloud")
def test_plan_cloud_checks_where_the_cloud_comes_from(tmp_path):
    # The command's checks, in the keywords' words.
    cases = [
        ({}, "expected a cloud file or from_mesh (one of them)"),
        ({"cloud": "c.ply", "from_mesh": CUBE}, "expected a cloud file or from_mesh (one of them)"),
        ({"from_mesh": CUBE, "mesh": CUBE},
         "mesh: only for a cloud file; from_mesh already gives the mesh"),
        ({"cloud": "c.ply", "points": 10}, "points: only with from_mesh"),
        ({"cloud": "c.ply", "noise": 0.1}, "noise: only with from_mesh"),
        ({"from_mesh": CUBE, "k": 10, "radius": 0.01},
         "k and radius: give one neighbourhood, not both"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError) as raised:
            trigrasp.plan_cloud(**kwargs)
        assert str(raised.value) == message
    # And a missing file is the command's message.
    with pytest.raises(ValueError) as raised:
        trigrasp.plan_cloud(str(tmp_path / "none.ply"))
    assert str(raised.value) == cli_error("plan-cloud", tmp_path / "none.ply")


@skip_unless("_label")
def test_label_raises_the_commands_message(tmp_path):
    out = str(tmp_path / "out")
    cases = [
        {"grasps": 0}, {"planner": "grasp"}, {"shard": "3/2"},
        {"planner": "sample", "evaluations": 10, "K": 5},  # a planner refuses the others' keywords
    ]
    for bad in cases:
        with pytest.raises(ValueError) as raised:
            trigrasp.label(CUBE, out=out, **bad)
        cli = cli_error("label", CUBE, "--out", out, *flags_of(bad))
        assert str(raised.value) == keyword_message(cli), bad
    # A list's own manifest is no name the caller knows.
    with pytest.raises(ValueError) as raised:
        trigrasp.label([CUBE, CUBE], out=out)
    assert str(raised.value) == "input: lists %s twice" % CUBE


def test_view_raises_the_commands_message(cube, tmp_path):
    other = tmp_path / "other.json"
    code, text, err = run_cli("plan", mesh_path("sphere"), "--K", 5, "--restarts", 1)
    assert code == 0, err
    other.write_text(text)
    with pytest.raises(ValueError) as raised:
        trigrasp.view(CUBE, str(other))
    assert str(raised.value) == cli_error("view", CUBE, other, "--out", tmp_path / "o.html")
    bad = tmp_path / "bad.json"
    bad.write_text("[1, 2]")
    with pytest.raises(ValueError) as raised:
        trigrasp.view(CUBE, str(bad))
    assert str(raised.value) == cli_error("view", CUBE, bad, "--out", tmp_path / "o.html")
    with pytest.raises(ValueError) as raised:
        trigrasp.view(cube, json.loads(text))  # a record of the sphere, given as a dict
    assert str(raised.value).startswith("result: made on a mesh with hash ")


def test_the_results_arrays_are_built_once(cube):
    results = [trigrasp.plan_jaw(cube, max_width=0.1, K=10, restarts=1)]
    if built("_smooth"):
        results.append(trigrasp.smooth(CUBE, K=5, restarts=1))
    if built("_cloud"):
        results.append(trigrasp.plan_cloud(from_mesh=CUBE, K=5, restarts=1))
    for r in results:
        assert r.points is r.points and r.normals is r.normals
        assert not r.points.flags.writeable
        assert r.points.shape == (len(r.to_dict()["contacts"]), 3)
