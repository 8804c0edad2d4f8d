"""Each function of the module against its command on three paper meshes or more: the same records
bit for bit (but for wall times), and the same Q to the last bit."""

import json
import os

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


def without_times(value):
    """A record without its wall times at any depth ("seconds": the restarts', the walker's)."""
    if isinstance(value, dict):
        return {k: without_times(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [without_times(v) for v in value]
    return value


JAW_OPTIONS = [
    {"max_width": 0.09},
    {"max_width": 0.12, "min_width": 0.01, "approaches": 4, "mu": 0.8, "min_mu": True},
    {"max_width": 0.1, "K": 12, "restarts": 2, "finger_depth": 0.01, "trace": True},
]


@pytest.mark.parametrize("name", MESHES)
def test_plan_jaw_and_its_batches_are_the_commands_records(meshes, name):
    for options in JAW_OPTIONS:
        kwargs = {"K": 20, "restarts": 2, "seed": 4, **options}
        r = trigrasp.plan_jaw(meshes[name], **kwargs)
        cli = cli_json("plan-jaw", mesh_path(name), *flags_of(kwargs))
        assert without_time(r.to_dict()) == without_time(cli)
        assert r.q == (cli["q"] if cli["q"] is not None else -np.inf)
        assert r.faces.tolist() == [c["face"] for c in cli["contacts"]]
        if cli["width"] is None:
            assert r.width is None and r.pose is None and r.termination == "no_admissible_grasp"
        else:
            assert r.width == cli["width"] and r.approach.tolist() == cli["approach"]
            assert r.pose.tolist() == cli["pose"]
    batch = trigrasp.plan_jaw(meshes[name], max_width=0.1, K=10, restarts=1, seed=2, episodes=3,
                              threads=2)
    lines = cli_lines(["plan-jaw", mesh_path(name), "--max-width", 0.1, "--K", 10, "--restarts",
                       1, "--seed", 2, "--episodes", 3, "--threads", 2])
    for r, cli in zip(batch, lines):
        cli.pop("provenance")
        assert without_time(r.to_dict()) == without_time(cli)
    assert [r.seed for r in batch] == [2, 3, 4]


def built(module):
    import importlib.util
    return importlib.util.find_spec("trigrasp." + module) is not None


needs_smooth = pytest.mark.skipif(not built("_smooth"), reason="trigrasp.smooth not built (Ipopt)")
needs_cloud = pytest.mark.skipif(not built("_cloud"), reason="trigrasp.plan_cloud not built (PCL)")
needs_label = pytest.mark.skipif(not built("_label"), reason="trigrasp.label not built (HDF5)")

SMOOTH_MESHES = ["cube", "sphere", "c_shape", "joystick"]
SMOOTH_OPTIONS = [
    {},
    {"fingers": 3, "mu": 0.7, "metric": "linf", "max_iter": 30, "trace": True},
    {"assign": "patches", "gradient": "fd", "max_iter": 20},  # four of the mesh's patches
]


@needs_smooth
@pytest.mark.parametrize("name", SMOOTH_MESHES)
def test_smooth_is_the_commands_record(meshes, name):
    path = mesh_path(name)
    ids = sorted(set(meshes[name].patch_ids.tolist()))
    for options in SMOOTH_OPTIONS:
        kwargs = {"K": 10, "restarts": 1, "seed": 3, **options}
        if kwargs.get("assign") == "patches":
            kwargs["assign"] = [ids[i % len(ids)] for i in range(4)]
        r = trigrasp.smooth(path, **kwargs)
        cli = cli_json("smooth", path, *flags_of(kwargs))
        assert without_times(r.to_dict()) == without_times(cli)
        assert r.q == cli["q"] and r.planner == "smooth"
        assert r.points.tolist() == [c["p"] for c in cli["contacts"]]
        assert r.patches.tolist() == [c["patch"] for c in cli["contacts"]]
    # A Mesh loaded from the file is its file.
    r = trigrasp.smooth(meshes[name], K=10, restarts=1, seed=3)
    assert without_times(r.to_dict()) == without_times(
        cli_json("smooth", path, "--K", 10, "--restarts", 1, "--seed", 3))
    batch = trigrasp.smooth(path, K=8, restarts=1, episodes=2, threads=2)
    lines = cli_lines(["smooth", path, "--K", 8, "--restarts", 1, "--episodes", 2, "--threads", 2])
    for r, cli in zip(batch, lines):
        cli.pop("provenance")
        assert without_times(r.to_dict()) == without_times(cli)


CLOUD_OPTIONS = [
    {},
    {"points": 3000, "noise": 0.0005, "k": 15, "fingers": 3, "curve": True},
    {"radius": 0.01, "cloud_torque": True, "mu": 0.8, "trace": True},
]


def write_ply(path, points):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n" % len(points))
        for p in points:
            f.write("%r %r %r\n" % tuple(float(x) for x in p))


@needs_cloud
@pytest.mark.parametrize("name", MESHES)
def test_plan_cloud_is_the_commands_record(meshes, name, tmp_path):
    path = mesh_path(name)
    for options in CLOUD_OPTIONS:
        kwargs = {"K": 15, "restarts": 2, "seed": 6, **options}
        r = trigrasp.plan_cloud(from_mesh=path, **kwargs)
        cli = cli_json("plan-cloud", "--from-mesh", path, *flags_of(kwargs))
        assert without_times(r.to_dict()) == without_times(cli)
        assert r.q == cli["q"] and r.q_true == cli["q_true"]
        assert r.point_indices.tolist() == [c["point"] for c in cli["contacts"]]
        assert r.true_faces.tolist() == [c["true"]["face"] for c in cli["contacts"]]
    # A cloud file, with and without its mesh: the mesh's vertices and face centres as the cloud.
    mesh = meshes[name]
    cloud = tmp_path / "cloud.ply"
    write_ply(cloud, np.vstack([mesh.vertices, mesh.vertices[mesh.faces].mean(axis=1)]))
    for extra in ({}, {"mesh": path}):
        kwargs = {"K": 15, "restarts": 2, "k": 8, **extra}
        r = trigrasp.plan_cloud(str(cloud), **kwargs)
        cli = cli_json("plan-cloud", cloud, *flags_of(kwargs))
        assert without_times(r.to_dict()) == without_times(cli)
        assert (r.true_points is None) == (not extra)
    batch = trigrasp.plan_cloud(from_mesh=path, K=10, restarts=1, episodes=2, threads=2)
    lines = cli_lines(["plan-cloud", "--from-mesh", path, "--K", 10, "--restarts", 1,
                       "--episodes", 2, "--threads", 2])
    for r, cli in zip(batch, lines):
        cli.pop("provenance")
        assert without_times(r.to_dict()) == without_times(cli)


def label_files(folder):
    """Every file of a label folder: an HDF5 file's datasets and attributes but the timings, a
    JSON Lines file's records without "seconds", a JSON file as it is."""
    from test_label import datasets_of
    out = {}
    for root, _, files in os.walk(folder):
        for f in files:
            path = os.path.join(root, f)
            key = os.path.relpath(path, folder)
            if f.endswith(".h5"):
                out[key] = datasets_of(path)
            elif f.endswith(".jsonl"):
                with open(path) as lines:
                    out[key] = [without_times(json.loads(l)) for l in lines]
            else:
                with open(path) as text:
                    out[key] = without_times(json.load(text))
    return out


LABEL_OPTIONS = [
    {"grasps": 2, "K": 10, "restarts": 1},
    {"grasps": 2, "planner": "plan-jaw", "max_width": 0.1, "K": 10, "restarts": 1, "seed": 3},
    {"grasps": 3, "planner": "sample", "evaluations": 40, "fingers": 3},
]


@needs_label
def test_label_writes_the_commands_files(tmp_path):
    import shutil
    data = tmp_path / "meshes"
    data.mkdir()
    names = ["cube", "c_shape", "sphere"]
    for name in names:
        shutil.copy(mesh_path(name), data / (name + ".off"))
    for i, options in enumerate(LABEL_OPTIONS):
        py_out, cli_out = tmp_path / ("py%d" % i), tmp_path / ("cli%d" % i)
        index = trigrasp.label(str(data), out=str(py_out), threads=2, **options)
        run_cli_ok(["label", data, "--out", cli_out, "--threads", 2, *flags_of(options)])
        files = label_files(cli_out)
        assert sorted(files) == sorted(label_files(py_out))
        assert label_files(py_out) == files
        assert [without_times(l) for l in index] == files["index.jsonl"]
        assert [l["object"] for l in index] == sorted(n + ".off" for n in names)
    # A list of meshes is the manifest that lists their absolute paths.
    manifest = tmp_path / "list.txt"
    paths = [os.path.abspath(data / (n + ".off")) for n in names]
    manifest.write_text("".join(p + "\n" for p in paths[:2]) + paths[2] + " 2.5\n")
    py_out, cli_out = tmp_path / "py_list", tmp_path / "cli_list"
    trigrasp.label([paths[0], trigrasp.load(paths[1]), (paths[2], 2.5)], out=py_out, grasps=2,
                   K=10, restarts=1)
    run_cli_ok(["label", manifest, "--out", cli_out, "--grasps", 2, "--K", 10, "--restarts", 1])
    # But for label_root, the manifest's folder: a list's is the temporary one of its manifest.
    py_files, cli_files = label_files(py_out), label_files(cli_out)
    for files in (py_files, cli_files):
        for name, content in files.items():
            if name.endswith(".h5"):
                content.pop("object@label_root")
    assert py_files == cli_files


def run_cli_ok(args):
    code, out, err = run_cli(*args)
    assert code == 0, err


def test_view_is_the_commands_page(meshes, tmp_path):
    import test_view
    if not os.path.exists(os.path.join(os.environ.get("TRIGRASP_BUILD_DIR", "build"), "share",
                                       "trigrasp", "viewer.js")):
        pytest.skip("the viewer asset is not built (Node.js and npm)")
    for name, command in (("joystick", ["plan", "--K", 20, "--restarts", 2, "--trace"]),
                          ("c_shape", ["plan-jaw", "--max-width", 0.1, "--K", 20]),
                          ("teapot", ["sample", "--evaluations", 50])):
        result = tmp_path / (name + ".json")
        code, out, err = run_cli(command[0], mesh_path(name), *command[1:])
        assert code == 0, err
        result.write_text(out)
        page = tmp_path / (name + ".html")
        run_cli_ok(["view", mesh_path(name), result, "--out", page])
        html = page.read_text()
        assert trigrasp.view(mesh_path(name), str(result)) == html
        assert trigrasp.view(meshes[name], json.loads(out)) == html
        written = tmp_path / (name + "_py.html")
        assert trigrasp.view(meshes[name], result, out=str(written)) == str(written)
        assert written.read_text() == html
    # A Result is its record: the page of the record written to a file and viewed by the command.
    r = trigrasp.plan(meshes["sphere"], K=10, restarts=1)
    result = tmp_path / "sphere.json"
    result.write_text(json.dumps(r.to_dict()))
    run_cli_ok(["view", mesh_path("sphere"), result, "--out", tmp_path / "sphere.html"])
    assert trigrasp.view(meshes["sphere"], r) == (tmp_path / "sphere.html").read_text()


@needs_label
def test_label_shards_and_their_merge_are_the_commands(tmp_path):
    import shutil
    data = tmp_path / "meshes"
    data.mkdir()
    for name in ("cube", "c_shape", "sphere"):
        shutil.copy(mesh_path(name), data / (name + ".off"))
    py_out, cli_out = tmp_path / "py", tmp_path / "cli"
    options = {"grasps": 1, "K": 8, "restarts": 1}
    for k in (1, 2):
        # One shard of several returns nothing: the index is the merge's.
        assert trigrasp.label(data, out=py_out, shard="%d/2" % k, **options) is None
        run_cli_ok(["label", data, "--out", cli_out, "--shard", "%d/2" % k, *flags_of(options)])
    assert not (py_out / "index.jsonl").exists()
    index = trigrasp.label(merge=py_out)
    run_cli_ok(["label", "--merge", cli_out])
    assert label_files(py_out) == label_files(cli_out)
    assert [without_times(l) for l in index] == label_files(cli_out)["index.jsonl"]
    with pytest.raises(ValueError) as raised:
        trigrasp.label(data, merge=py_out)
    assert str(raised.value) == "merge: takes no input"
