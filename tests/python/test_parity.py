"""Each function of the module against its command on three paper meshes or more: the same records
bit for bit (but for wall times), and the same Q to the last bit."""

import json

import numpy as np
import pytest

import trigrasp
from conftest import cli_json, mesh_path, run_cli
from test_plan import flags_of, without_time
from test_quality import contact_lines, random_grasps

MESHES = ["joystick", "c_shape", "teapot", "sphere"]


def cli_lines(args, stdin=None):
    code, out, err = run_cli(*args, stdin=stdin)
    assert code == 0, err
    return [json.loads(line) for line in out.splitlines()]


SAMPLE_OPTIONS = [
    {},
    {"fingers": 3, "mu": 0.8, "cone_edges": 5, "metric": "linf", "curve": True},
    {"torque_scale": "mean_radius", "torque_origin": "bbox-min", "min_mu": True},
    {"contact": "soft", "torsion": "0.03rho", "fingers": 2, "max_span": 0.2},
]


@pytest.mark.parametrize("name", MESHES)
def test_sample_is_the_commands_record(meshes, name):
    for options in SAMPLE_OPTIONS:
        kwargs = {"seed": 5, **options}
        r = trigrasp.sample(meshes[name], 300, **kwargs)
        cli = cli_json("sample", mesh_path(name), "--evaluations", 300, *flags_of(kwargs))
        assert without_time(r.to_dict()) == without_time(cli)
        assert r.q == cli["q"] and r.faces.tolist() == [c["face"] for c in cli["contacts"]]


PLAN_OPTIONS = [
    {"contact": "soft", "torsion": 0.004, "fingers": 2, "min_mu": True},
    {"polish": True, "restarts": 3, "trace": True},
    {"torque_scale": 0.9, "finger_order": [2, 1], "convergence": "literal", "curve": True},
]


@pytest.mark.parametrize("name", MESHES)
def test_plan_and_its_batches_are_the_commands_records(meshes, name):
    for options in PLAN_OPTIONS:
        kwargs = {"K": 20, "restarts": 2, "seed": 9, **options}
        r = trigrasp.plan(meshes[name], **kwargs)
        cli = cli_json("plan", mesh_path(name), *flags_of(kwargs))
        assert without_time(r.to_dict()) == without_time(cli)
    batch = trigrasp.plan(meshes[name], K=15, restarts=2, seed=3, episodes=3, threads=2)
    lines = cli_lines(["plan", mesh_path(name), "--K", 15, "--restarts", 2, "--seed", 3,
                       "--episodes", 3, "--threads", 2])
    for r, cli in zip(batch, lines):
        cli.pop("provenance")  # the command's result files: which build and inputs made them
        assert without_time(r.to_dict()) == without_time(cli)


@pytest.mark.parametrize("name", MESHES)
def test_quality_and_min_mu_are_the_commands_to_the_last_bit(meshes, name):
    mesh = meshes[name]
    faces, bary = random_grasps(mesh, 300, n=3, seed=4)
    model = {"mu": 0.6, "cone_edges": 6, "contact": "soft", "torsion": "0.04rho"}
    q = trigrasp.quality(mesh, faces, bary, **model)
    mu = trigrasp.min_mu(mesh, faces, bary, **{k: v for k, v in model.items() if k != "mu"})
    flags = ["--mesh", mesh_path(name), *flags_of(model), "--min-mu"]
    cli = cli_lines(["quality", *flags],
                    stdin="".join(json.dumps(line) + "\n" for line in contact_lines(faces, bary)))
    assert q.tolist() == [r["q"] for r in cli]
    assert mu.tolist() == [np.inf if r["min_mu"] is None else r["min_mu"] for r in cli]
    # And the Q of a planned grasp is its q.
    r = trigrasp.plan(mesh, K=20, restarts=2, **model)
    assert trigrasp.quality(mesh, r.faces, r.bary, **model) == r.q


@pytest.mark.parametrize("name", MESHES)
def test_quality_of_wrenches_is_the_commands_to_the_last_bit(meshes, name):
    # The wrench sets of random grasps' cone edges, in the mesh's frame: each a contact point and
    # its face's normal, the edges n_in + mu t for tangents t (written here from the definition).
    mesh = meshes[name]
    faces, bary = random_grasps(mesh, 100, n=4, seed=6)
    V, F = mesh.vertices, mesh.faces
    corners = V[F[faces]]  # (B, n, 3, 3)
    p = corners[:, :, 0] + bary[..., :1] * (corners[:, :, 1] - corners[:, :, 0]) + \
        bary[..., 1:] * (corners[:, :, 2] - corners[:, :, 0])
    n_in = -mesh.face_normals[faces]
    t1 = np.cross(n_in, [0.3, 0.5, 0.7])
    t1 /= np.linalg.norm(t1, axis=-1, keepdims=True)
    t2 = np.cross(n_in, t1)
    W = []
    for b in range(len(faces)):
        columns = []
        for i in range(faces.shape[1]):
            for k in range(4):
                a = 2 * np.pi * k / 4
                d = n_in[b, i] + 0.5 * (np.cos(a) * t1[b, i] + np.sin(a) * t2[b, i])
                columns.append(np.concatenate([d, np.cross(p[b, i] - mesh.center_of_mass, d)]))
        W.append(np.array(columns).T)
    W = np.array(W)
    for kwargs, flags in (({}, []), ({"metric": "linf", "group_size": 4}, ["--metric", "linf"]),
                          ({"evaluator": "qhull"}, ["--evaluator", "qhull"])):
        q = trigrasp.quality_of_wrenches(W, **kwargs)
        lines = [{"wrenches": w.T.tolist(), "group_size": 4} for w in W]
        cli = cli_lines(["quality", *flags], stdin="".join(json.dumps(l) + "\n" for l in lines))
        assert q.tolist() == [r["q"] for r in cli]


@pytest.mark.parametrize("name", MESHES)
def test_load_and_mesh_are_the_commands_info(meshes, name):
    from conftest import read_off
    assert meshes[name].info() == cli_json("info", mesh_path(name))
    V, F = read_off(mesh_path(name))
    info = cli_json("info", mesh_path(name))
    info.pop("patches", None)  # arrays come without a patch file
    assert trigrasp.Mesh(V, F).info() == info
