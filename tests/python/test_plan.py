"""plan() and sample() against the `trigrasp` command: the same records, options and messages."""

import re

import numpy as np
import pytest

import trigrasp
from conftest import PAPER_MESHES, cli_error, cli_json, mesh_path, read_off
from test_cli_doc import docstring_sections, help_sections, keyword_of, signature_keywords


def flags_of(kwargs):
    """The command-line flags of plan() keywords, by the documented rule."""
    flags = []
    for key, value in kwargs.items():
        if key == "prune":
            if not value:
                flags.append("--no-prune")
            continue
        if value is True:
            flags.append("--" + key.replace("_", "-"))
            continue
        if isinstance(value, (list, tuple)):
            value = ",".join(map(str, value))
        flags.append(f"--{key.replace('_', '-')}={value!r}" if isinstance(value, float)
                     else f"--{key.replace('_', '-')}={value}")
    return flags


def keyword_message(cli_message):
    """The command's message with its leading flag named as the keyword."""
    return re.sub(r"^--([\w-]+):", lambda m: m.group(1).replace("-", "_") + ":", cli_message)


def without_time(record):
    record = dict(record)
    record.pop("seconds")
    return record


@pytest.mark.parametrize("name", PAPER_MESHES)
def test_plan_is_the_commands_record(meshes, name):
    for seed in (1, 7):
        r = trigrasp.plan(meshes[name], K=30, restarts=3, seed=seed)
        cli = cli_json("plan", mesh_path(name), "--K", 30, "--restarts", 3, "--seed", seed)
        assert r.q == cli["q"]
        assert without_time(r.to_dict()) == without_time(cli)
        assert r.faces.tolist() == [c["face"] for c in cli["contacts"]]
        assert r.bary.tolist() == [c["bary"] for c in cli["contacts"]]
        assert r.points.tolist() == [c["p"] for c in cli["contacts"]]
        assert r.normals.tolist() == [c["n"] for c in cli["contacts"]]
        assert r.force_closure == (r.q > 0) == cli["force_closure"]
        assert r.evaluations == cli["evaluations"] and r.seed == seed
        assert r.faces.dtype == np.int64 and r.bary.shape == (4, 2)
        assert r.points.shape == (4, 3) and r.normals.shape == (4, 3)


def test_defaults_are_the_commands(meshes):
    r = trigrasp.plan(meshes["joystick"])
    cli = cli_json("plan", mesh_path("joystick"))
    assert without_time(r.to_dict()) == without_time(cli)
    s = trigrasp.sample(meshes["cube"], 500)
    cli = cli_json("sample", mesh_path("cube"), "--evaluations", 500)
    assert without_time(s.to_dict()) == without_time(cli)


OPTION_SETS = [
    {"fingers": 3, "mu": 0.3, "cone_edges": 4, "metric": "linf"},
    {"convergence": "literal", "step_scope": "episode", "restart_start": "continue",
     "finger_order": [4, 1, 2, 3]},
    {"finger_order": [2], "step": 0.25, "min_step": 0.05},
    {"prune": False, "torque_scale": "mean_radius", "torque_origin": "bbox-centre"},
    {"torque_scale": 0.7, "torque_origin": "mesh-origin"},
    {"torque_scale": "unit", "torque_origin": "bbox-min", "polish": True},
    {"curve": True, "trace": True},
    {"evaluator": "qhull", "K": 5, "restarts": 1},
    {"fingers": 2, "contact": "soft"},
    {"contact": "soft", "torsion": "0.02rho", "min_mu": True},
    {"fingers": 3, "contact": "soft", "torsion": 0.004, "metric": "linf", "cone_edges": 4},
    {"max_span": 0.09, "polish": True},
    {"fingertip_radius": 0.008, "polish": True},
    {"polish_effort": "thorough"},
    {"polish": True, "polish_effort": "fast", "restarts": 4},
]


@pytest.mark.parametrize("options", OPTION_SETS, ids=lambda o: ",".join(o))
def test_options_are_the_commands(meshes, options):
    kwargs = {"K": 20, "restarts": 2, "seed": 3, **options}
    r = trigrasp.plan(meshes["joystick"], **kwargs)
    cli = cli_json("plan", mesh_path("joystick"), *flags_of(kwargs))
    assert without_time(r.to_dict()) == without_time(cli)
    if options.get("min_mu"):
        assert r.min_mu == cli["min_mu"] and 0 < r.min_mu <= 0.5 + 1e-4
    else:
        assert r.min_mu is None
    if options.get("curve"):
        assert r.curve.shape == (len(cli["curve"]),)
        assert np.array_equal(r.curve, np.array(cli["curve"], dtype=float), equal_nan=True)
    else:
        assert r.curve is None


# The mesh's options of the commands, which Python's load() takes.
MESH_FLAGS = ("--units", "--strict", "--fill-holes")


def test_every_plan_flag_is_a_keyword():
    _, out, _ = __import__("conftest").run_cli("plan", "--help")
    flags = re.findall(r"^  (--[\w-]+)", out, flags=re.M)
    assert "--cone-edges" in flags and "--polish" in flags
    signature = trigrasp.plan.__doc__.splitlines()[0]
    keywords = set(re.findall(r"(\w+): ", signature))
    # How the mesh is read is load()'s: plan takes a Mesh.
    load_keywords = set(re.findall(r"(\w+): ", trigrasp.load.__doc__.splitlines()[0]))
    for flag in flags:
        if flag in ("--out", "--force", "--help"):
            continue  # the command's result files
        keyword = "prune" if flag == "--no-prune" else flag[2:].replace("-", "_")
        if flag in MESH_FLAGS:
            assert keyword in load_keywords and keyword not in keywords, flag
        else:
            assert keyword in keywords, flag


@pytest.mark.parametrize("command", ["plan", "sample"])
def test_the_docstring_lists_its_keywords_in_the_sections_of_the_commands_help(command):
    function = getattr(trigrasp, command)
    documented = docstring_sections(function.__doc__)
    # Every keyword documented, and no other (none of a keyword that is gone).
    assert sorted(documented) == sorted(signature_keywords(function))
    _, out, _ = __import__("conftest").run_cli(command, "--help")
    for flag, section in help_sections(out).items():
        if flag in ("--out", "--force"):
            continue  # the command's result files
        if flag in MESH_FLAGS:
            assert section == "The mesh" and keyword_of(flag) not in documented, flag
            continue  # load()'s keywords
        assert documented.get(keyword_of(flag)) == section, (flag, section)
    assert documented["mesh"] is None


def test_the_same_on_any_number_of_threads(meshes):
    one = trigrasp.plan(meshes["teapot"], K=30, restarts=4, seed=2, threads=1)
    two = trigrasp.plan(meshes["teapot"], K=30, restarts=4, seed=2, threads=2)
    assert one.q == two.q and one.faces.tolist() == two.faces.tolist()
    assert one.bary.tolist() == two.bary.tolist()


def test_episodes_are_the_commands_batch(meshes):
    rs = trigrasp.plan(meshes["cube"], K=20, restarts=2, seed=5, episodes=3, threads=2)
    assert [r.seed for r in rs] == [5, 6, 7]
    code, out, err = __import__("conftest").run_cli(
        "plan", mesh_path("cube"), "--K", 20, "--restarts", 2, "--seed", 5, "--episodes", 3,
        "--threads", 2)
    assert code == 0, err
    import json
    records = [json.loads(line) for line in out.splitlines()]
    for r, cli in zip(rs, records):
        cli.pop("provenance")  # the command's result files: which build and inputs made them
        assert without_time(r.to_dict()) == without_time(cli)
    single = trigrasp.plan(meshes["cube"], K=20, restarts=2, seed=6, threads=1)
    assert rs[1].q == single.q and rs[1].faces.tolist() == single.faces.tolist()


def test_a_mesh_from_arrays_plans_as_its_file(meshes):
    for name in ("joystick", "c_shape"):
        V, F = read_off(mesh_path(name))
        r = trigrasp.plan(trigrasp.Mesh(V, F), K=30, restarts=3, seed=4)
        cli = cli_json("plan", mesh_path(name), "--K", 30, "--restarts", 3, "--seed", 4)
        assert r.q == cli["q"]
        assert r.faces.tolist() == [c["face"] for c in cli["contacts"]]
        assert r.bary.tolist() == [c["bary"] for c in cli["contacts"]]
        assert r.to_dict()["mesh"] == ""


def test_layouts_and_dtypes_give_the_same_mesh(meshes):
    V, F = read_off(mesh_path("sphere"))
    reference = trigrasp.plan(trigrasp.Mesh(V, F), K=20, restarts=2)
    wide = np.zeros((V.shape[0], 6))
    wide[:, ::2] = V  # a non-contiguous view
    variants = [
        (np.asfortranarray(V), np.asfortranarray(F)),
        (wide[:, ::2], F.astype(np.int32)),
        (V, F.astype(np.uint16)),
        (V.tolist(), F.tolist()),
    ]
    for Vx, Fx in variants:
        r = trigrasp.plan(trigrasp.Mesh(Vx, Fx), K=20, restarts=2)
        assert r.q == reference.q and r.bary.tolist() == reference.bary.tolist()
    # float32 vertices are widened exactly: the mesh of their float64 values.
    V32 = V.astype(np.float32)
    a = trigrasp.plan(trigrasp.Mesh(V32, F), K=20, restarts=2)
    b = trigrasp.plan(trigrasp.Mesh(V32.astype(np.float64), F), K=20, restarts=2)
    assert a.q == b.q and a.bary.tolist() == b.bary.tolist()


BAD_OPTIONS = [
    {"fingers": 1}, {"mu": -1.0}, {"mu": 101.0}, {"cone_edges": 2}, {"cone_edges": 257},
    {"K": 0}, {"restarts": 0}, {"step": 0.0}, {"step": 1.5}, {"min_step": 0.6},
    {"convergence": "never"}, {"step_scope": "world"}, {"restart_start": "later"},
    {"finger_order": [5]}, {"finger_order": [1, 1]}, {"finger_order": [0]},
    {"finger_order": "first"}, {"metric": "l2"}, {"evaluator": "slow"},
    {"torque_scale": "huge"}, {"torque_scale": 1e-9}, {"torque_scale": -1.0},
    {"torque_origin": "centre"}, {"threads": -1}, {"episodes": 0},
    {"contact": "firm"}, {"torsion": "abc"}, {"torsion": 0.01},
    {"contact": "soft", "torsion": -1.0}, {"contact": "soft", "torsion": "1e9rho"},
    {"max_span": 0.0}, {"max_span": -0.5}, {"polish_effort": "slow"},
]


@pytest.mark.parametrize("bad", BAD_OPTIONS, ids=lambda o: f"{o}")
def test_bad_options_raise_the_commands_message(meshes, bad):
    with pytest.raises(ValueError) as raised:
        trigrasp.plan(meshes["cube"], **bad)
    expected = keyword_message(cli_error("plan", mesh_path("cube"), *flags_of(bad)))
    assert str(raised.value) == expected


def test_bad_sample_options_raise_the_commands_message(meshes):
    for bad in ({"evaluations": 0}, {"evaluations": -3}):
        with pytest.raises(ValueError) as raised:
            trigrasp.sample(meshes["cube"], bad["evaluations"])
        expected = keyword_message(cli_error("sample", mesh_path("cube"), *flags_of(bad)))
        assert str(raised.value) == expected
    with pytest.raises(TypeError):
        trigrasp.sample(meshes["cube"], 100, K=10)  # the walker's own keywords are not sample's


def test_wrong_types_raise():
    with pytest.raises(ValueError, match="^finger_order: expected"):
        trigrasp.plan(trigrasp.load(mesh_path("cube")), finger_order=[1.5])
    with pytest.raises(ValueError, match="^torque_scale: expected"):
        trigrasp.plan(trigrasp.load(mesh_path("cube")), torque_scale=True)
    with pytest.raises(TypeError):
        trigrasp.plan("cube.off")


def test_a_reach_nothing_fits_gives_no_contacts(meshes):
    r = trigrasp.plan(meshes["cube"], K=10, restarts=1, max_span=1e-9)
    cli = cli_json("plan", mesh_path("cube"), "--K", 10, "--restarts", 1, "--max-span", 1e-9)
    assert without_time(r.to_dict()) == without_time(cli)
    assert r.q == -np.inf and not r.force_closure
    assert r.termination == "no_admissible_grasp"
    assert r.faces.shape == (0,) and r.points.shape == (0, 3) and r.bary.shape == (0, 2)
    s = trigrasp.sample(meshes["cube"], 10, max_span=1e-9)
    assert s.q == -np.inf and s.termination == "no_admissible_grasp"


def test_max_span_bounds_every_pair(meshes):
    for name in ("joystick", "teapot"):
        r = trigrasp.plan(meshes[name], K=20, restarts=2, max_span=0.08)
        d = np.linalg.norm(r.points[:, None, :] - r.points[None, :, :], axis=-1)
        assert d.max() <= 0.08
