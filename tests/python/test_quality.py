"""quality() and quality_of_wrenches() against `trigrasp quality` and analytic values."""

import json

import numpy as np
import pytest

import trigrasp
from conftest import cli_json, mesh_path, run_cli
from test_cli_doc import docstring_sections, help_sections, keyword_of, signature_keywords


def random_grasps(mesh, count, n=4, seed=7):
    """Faces (count, n) and barycentric coordinates (count, n, 2), uniform in each triangle."""
    rng = np.random.default_rng(seed)
    faces = rng.integers(0, mesh.num_faces, size=(count, n))
    u = rng.random((count, n, 2))
    flip = u.sum(axis=2) > 1
    u[flip] = 1 - u[flip]
    return faces, u


def cli_qualities(lines, *flags):
    """The command's output objects; exit code 1 when a line was refused, as its error says."""
    code, out, err = run_cli("quality", *flags, stdin="".join(json.dumps(l) + "\n" for l in lines))
    records = [json.loads(line) for line in out.splitlines()]
    assert code == (1 if any("error" in r for r in records) else 0), err
    return records


def contact_lines(faces, bary):
    return [{"contacts": [{"face": int(f), "bary": [float(a), float(b)]}
                          for f, (a, b) in zip(fs, bs)]} for fs, bs in zip(faces, bary)]


def test_batch_quality_is_the_commands_on_10000_grasps(meshes):
    mesh = meshes["joystick"]
    faces, bary = random_grasps(mesh, 10000)
    q = trigrasp.quality(mesh, faces, bary)
    assert q.shape == (10000,) and q.dtype == np.float64
    cli = np.array([r["q"] for r in cli_qualities(contact_lines(faces, bary), "--mesh",
                                                    mesh_path("joystick"))])
    assert np.max(np.abs(q - cli)) <= 1e-12
    assert 0 < np.count_nonzero(q > 0) < len(q)  # both sides of force closure are in the batch


def test_other_models_are_the_commands(meshes):
    mesh = meshes["teapot"]
    faces, bary = random_grasps(mesh, 300, n=3, seed=2)
    q = trigrasp.quality(mesh, faces, bary, mu=0.3, cone_edges=6, metric="linf")
    cli = np.array([r["q"] for r in cli_qualities(
        contact_lines(faces, bary), "--mesh", mesh_path("teapot"), "--mu", 0.3, "--cone-edges", 6,
        "--metric", "linf")])
    assert np.max(np.abs(q - cli)) <= 1e-12


def test_the_quality_of_a_planned_grasp_is_its_q(meshes):
    for name in ("cube", "c_shape"):
        for kwargs in ({}, {"mu": 0.8, "cone_edges": 5, "torque_scale": "mean_radius"}):
            r = trigrasp.plan(meshes[name], K=20, restarts=2, **kwargs)
            assert trigrasp.quality(meshes[name], r.faces, r.bary, **kwargs) == pytest.approx(
                r.q, abs=1e-12)


def test_threads_layouts_and_dtypes_do_not_change_q(meshes):
    mesh = meshes["sphere"]
    faces, bary = random_grasps(mesh, 2000, seed=3)
    q = trigrasp.quality(mesh, faces, bary, threads=1)
    assert np.array_equal(q, trigrasp.quality(mesh, faces, bary, threads=2))
    wide = np.zeros((2000, 8), dtype=np.int64)
    wide[:, ::2] = faces
    assert np.array_equal(q, trigrasp.quality(mesh, wide[:, ::2], np.asfortranarray(bary)))
    assert np.array_equal(q, trigrasp.quality(mesh, faces.astype(np.int32), bary))
    b32 = bary.astype(np.float32)
    assert np.array_equal(trigrasp.quality(mesh, faces, b32),
                          trigrasp.quality(mesh, faces, b32.astype(np.float64)))
    single = trigrasp.quality(mesh, faces[17], bary[17])
    assert isinstance(single, float) and single == q[17]


def test_wrenches_analytic_values():
    # The cross-polytope +-e_i: the ball of radius 1/sqrt(6) touches each of its facets.
    W = np.hstack([np.eye(6), -np.eye(6)])
    assert trigrasp.quality_of_wrenches(W) == pytest.approx(1 / np.sqrt(6), abs=1e-15)
    assert trigrasp.quality_of_wrenches(W, evaluator="qhull") == pytest.approx(
        1 / np.sqrt(6), abs=1e-15)
    # The simplex of the e_i misses the origin by 1/sqrt(6).
    assert trigrasp.quality_of_wrenches(np.eye(6)) == pytest.approx(-1 / np.sqrt(6), abs=1e-15)
    # Q scales with the wrenches.
    assert trigrasp.quality_of_wrenches(2.5 * W) == pytest.approx(2.5 / np.sqrt(6), abs=1e-15)


def test_wrench_batches_are_the_commands():
    rng = np.random.default_rng(11)
    W = rng.normal(size=(500, 6, 24)) + np.array([0.3, 0, 0, 0, 0, 0])[None, :, None]
    q = trigrasp.quality_of_wrenches(W)
    assert q.shape == (500,)
    cli = [r["q"] for r in cli_qualities([{"wrenches": w.T.tolist()} for w in W])]
    assert np.max(np.abs(q - np.array(cli))) <= 1e-12
    assert q[3] == trigrasp.quality_of_wrenches(W[3])
    assert np.array_equal(q, trigrasp.quality_of_wrenches(np.asfortranarray(W), threads=1))
    linf = trigrasp.quality_of_wrenches(W[:20, :, :12], metric="linf", group_size=3)
    cli = [r["q"] for r in cli_qualities([{"wrenches": w.T.tolist(), "group_size": 3}
                                          for w in W[:20, :, :12]], "--metric", "linf")]
    assert np.max(np.abs(linf - np.array(cli))) <= 1e-12


def test_bad_grasps_raise_the_commands_message(meshes):
    mesh = meshes["cube"]
    faces, bary = random_grasps(mesh, 10, seed=5)
    nf = mesh.num_faces
    cases = []
    f = faces.copy(); f[3, 1] = nf + 5; cases.append((f, bary, 3, 1))
    f = faces.copy(); f[4, 0] = -1; cases.append((f, bary, 4, 0))
    b = bary.copy(); b[6, 2] = [0.9, 0.3]; cases.append((faces, b, 6, 2))
    b = bary.copy(); b[2, 3] = [np.nan, 0.1]; cases.append((faces, b, 2, 3))
    b = bary.copy(); b[8, 0] = [-0.5, 0.1]; cases.append((faces, b, 8, 0))
    for f, b, grasp, contact in cases:
        with pytest.raises(ValueError) as raised:
            trigrasp.quality(mesh, f, b)
        line = contact_lines(f[grasp:grasp + 1], b[grasp:grasp + 1])
        if np.isnan(b[grasp]).any():
            expected = (f"grasp {grasp}: contact {contact}: surface point on face {f[grasp, contact]}"
                        ": non-finite coordinates (nan, 0.10000000000000001)")
        else:
            expected = cli_qualities(line, "--mesh", mesh_path("cube"))[0]["error"].replace(
                "line 1: ", f"grasp {grasp}: ")
        assert str(raised.value) == expected


def test_bad_shapes_and_options_raise(meshes):
    mesh = meshes["cube"]
    faces, bary = random_grasps(mesh, 10)
    expect = [
        (faces, bary[:, :3], "bary: expected shape (B, n, 2) for faces (B, n), got (10, 3, 2)"),
        (faces, bary[:5], "bary: expected shape (B, n, 2) for faces (B, n), got (5, 4, 2)"),
        (faces[0], bary, "bary: expected shape (n, 2) for faces (n,), got (10, 4, 2)"),
        (faces[None], bary[None], "faces: expected shape (n,) or (B, n), got (1, 10, 4)"),
        (faces.astype(float), bary, "faces: expected an integer array, got dtype float64"),
        (faces[:, :0], bary[:, :0], "faces: a grasp needs at least one contact"),
    ]
    for f, b, message in expect:
        with pytest.raises(ValueError) as raised:
            trigrasp.quality(mesh, f, b)
        assert str(raised.value) == message
    with pytest.raises(ValueError, match="^mu: mu must be"):
        trigrasp.quality(mesh, faces, bary, mu=-1.0)
    with pytest.raises(ValueError, match="^cone_edges: cone_edges must be"):
        trigrasp.quality(mesh, faces, bary, cone_edges=300)
    with pytest.raises(ValueError, match=r"^metric: unknown metric 'l3' \(expected l1 or linf\)$"):
        trigrasp.quality(mesh, faces, bary, metric="l3")
    assert len(trigrasp.quality(mesh, faces[:0], bary[:0])) == 0


def test_bad_wrenches_raise_the_librarys_message():
    W = np.hstack([np.eye(6), -np.eye(6)])
    bad = W.copy(); bad[2, 5] = np.inf
    expect = [
        (W[:5], {}, "W: expected shape (6, k) or (B, 6, k), got (5, 12)"),
        (W.ravel(), {}, "W: expected shape (6, k) or (B, 6, k), got (72,)"),
        (bad, {}, "wrench 5 entry 2 is not finite"),
        (np.stack([W, bad]), {}, "grasp 1: wrench 5 entry 2 is not finite"),
        (W[:, :0], {}, "no wrenches (N = 0)"),
        (W, {"metric": "linf", "group_size": 5},
         "the L-infinity metric needs whole contacts: 12 wrenches are not a multiple of "
         "group_size 5"),
        (np.ones((6, 4097)), {}, "at most 4096 wrenches (e.g. 512 contacts of 8 cone edges), got 4097"),
        (W, {"threads": -2}, "threads: threads must be non-negative, got -2"),
    ]
    for w, kwargs, message in expect:
        with pytest.raises(ValueError) as raised:
            trigrasp.quality_of_wrenches(w, **kwargs)
        assert str(raised.value) == message


def test_soft_contacts_and_min_mu_are_the_commands(meshes):
    mesh = meshes["c_shape"]
    faces, bary = random_grasps(mesh, 200, n=2, seed=9)
    lines = contact_lines(faces, bary)
    flags = ("--mesh", mesh_path("c_shape"), "--contact", "soft", "--torsion", "0.03rho")
    cli = cli_qualities(lines, *flags, "--min-mu")
    q = trigrasp.quality(mesh, faces, bary, contact="soft", torsion="0.03rho")
    assert np.max(np.abs(q - np.array([r["q"] for r in cli]))) <= 1e-12
    assert np.all(q > trigrasp.quality(mesh, faces, bary))  # the torsion only adds wrenches
    mu = trigrasp.min_mu(mesh, faces, bary, contact="soft", torsion="0.03rho")
    expected = np.array([np.inf if r["min_mu"] is None else r["min_mu"] for r in cli])
    assert np.array_equal(mu, expected)
    assert np.isinf(mu).any() and np.isfinite(mu).any()
    # A grasp that closes at mu 0.5 has its threshold at most there (the bracket's upper end,
    # 1e-4 wide), one that does not has it above.
    assert np.all(mu[q > 0] <= 0.5 + 1e-4) and np.all(mu[q <= 0] > 0.5)
    assert np.all(np.isinf(trigrasp.min_mu(mesh, faces, bary)))  # two hard fingers never close
    with pytest.raises(ValueError) as raised:
        trigrasp.quality(mesh, faces, bary, contact="soft", torsion="2e6rho")
    assert str(raised.value).startswith("torsion: torsion must be > 0 and at most 1000000 times")


def test_the_docstrings_list_their_keywords_in_the_sections_of_the_commands_help():
    # Every keyword documented, and no other.
    for function in (trigrasp.quality, trigrasp.min_mu, trigrasp.quality_of_wrenches):
        documented = docstring_sections(function.__doc__)
        assert sorted(documented) == sorted(signature_keywords(function)), function.__name__
    # A keyword that is a flag of `trigrasp quality` is in that flag's section; the model's
    # torque_scale and torque_origin, which the command reads from each line, in plan's.
    _, quality_help, _ = run_cli("quality", "--help")
    _, plan_help, _ = run_cli("plan", "--help")
    plan_sections = help_sections(plan_help)
    in_help = {keyword_of(flag): section for flag, section in help_sections(quality_help).items()}
    for flag in ("--torque-scale", "--torque-origin"):
        in_help[keyword_of(flag)] = plan_sections[flag]
    for function in (trigrasp.quality, trigrasp.min_mu):
        documented = docstring_sections(function.__doc__)
        for keyword, section in documented.items():
            if keyword in in_help:
                assert section == in_help[keyword], (function.__name__, keyword)
        assert documented["faces"] == documented["bary"] == "The grasps"
        assert documented["threads"] == "The evaluation"
    assert docstring_sections(trigrasp.quality.__doc__)["torque_origin"] == "The grasp model"
