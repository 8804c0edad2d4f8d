"""Mesh(), load() and Mesh.info() against `trigrasp info`, and every refusal's message."""

import os
import struct

import numpy as np
import pytest

import trigrasp
from conftest import PAPER_MESHES, cli_error, cli_json, mesh_path, read_off

TETRA_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


@pytest.mark.parametrize("name", PAPER_MESHES)
def test_info_is_the_commands(meshes, name):
    assert meshes[name].info() == cli_json("info", mesh_path(name))
    assert meshes[name].path == mesh_path(name)


def test_arrays_go_through_the_loaders_repair(tmp):
    V, F = read_off(mesh_path("teapot"))
    mesh = trigrasp.Mesh(V, F)
    info = cli_json("info", mesh_path("teapot"))
    info.pop("patches")  # the patch file beside the OFF file; arrays come without one
    assert mesh.info() == info
    assert mesh.path is None
    # A triangle soup (every triangle with its own corners, as an STL) is merged as the file is.
    soup_V = V[F].reshape(-1, 3)
    soup_F = np.arange(3 * len(F)).reshape(-1, 3)
    path = os.path.join(tmp, "teapot.stl")
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(F)))
        for tri in soup_V.reshape(-1, 3, 3).astype(np.float32):
            f.write(struct.pack("<12fH", 0, 0, 0, *tri.ravel(), 0))
    from_file = trigrasp.load(path)
    from_arrays = trigrasp.Mesh(soup_V.astype(np.float32), soup_F)
    # The same mesh and the same repairs, but for the corners merged: the arrays list every
    # triangle's corners as points of their own, which the repair merges and counts, while an
    # STL's reader numbers equal corners as one point as it reads (the format has no indices).
    arrays_info, file_info = from_arrays.info(), from_file.info()
    assert arrays_info["repairs"].pop("duplicate_vertices_merged") == 3 * len(F) - len(V)
    assert file_info["repairs"].pop("duplicate_vertices_merged") == 0
    cli_info = cli_json("info", path)
    cli_info["repairs"].pop("duplicate_vertices_merged")
    assert arrays_info == file_info == cli_info
    assert np.array_equal(from_arrays.vertices, from_file.vertices)
    assert np.array_equal(from_arrays.faces, from_file.faces)


def test_a_repaired_tetrahedron():
    mesh = trigrasp.Mesh(TETRA_V, TETRA_F[:, ::-1])  # every face inward: turned outward
    info = mesh.info()
    assert info["closed"] and info["triangles"] == 4 and info["vertices"] == 4
    assert info["volume"] == pytest.approx(1 / 6, rel=1e-15)
    assert info["area"] == pytest.approx(1.5 + np.sqrt(3) / 2, rel=1e-15)
    n = mesh.face_normals
    centroids = mesh.vertices[mesh.faces].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", n, centroids - mesh.center_of_mass) > 0)
    assert mesh.num_faces == 4 and mesh.num_vertices == 4
    assert mesh.faces.dtype == np.int32 and mesh.vertices.dtype == np.float64
    with pytest.raises(ValueError):
        mesh.vertices[0, 0] = 5.0  # read-only views of the mesh
    quad = trigrasp.Mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2, 3]])
    assert quad.num_faces == 2 and quad.info()["boundary_edges"] == 4
    patched = trigrasp.Mesh(TETRA_V, TETRA_F, patch_ids=[0, 0, 1, 2])
    assert sorted(patched.patch_ids.tolist()) == [0, 0, 1, 2]
    assert trigrasp.Mesh(TETRA_V, TETRA_F).patch_ids is None


BAD_SHAPES = [
    (TETRA_V[:, :2], TETRA_F, "vertices: expected shape (N, 3), got (4, 2)"),
    (TETRA_V.ravel(), TETRA_F, "vertices: expected shape (N, 3), got (12,)"),
    (TETRA_V, TETRA_F[:, :2], "faces: expected shape (M, 3), or (M, k) with k >= 3, got (4, 2)"),
    (TETRA_V, TETRA_F.astype(float), "faces: expected an integer array, got dtype float64"),
    (TETRA_V.astype(complex), TETRA_F,
     "vertices: expected an array of numbers, got dtype complex128"),
    (TETRA_V > 0, TETRA_F, "vertices: expected an array of numbers, got dtype bool"),
    ("not numbers", TETRA_F, "vertices: expected an array of numbers, got dtype <U11"),
    (TETRA_V, np.array([[0, 1, 2**40]]),
     "face 0 has vertex index 1099511627776 out of range (4 vertices)"),
    (TETRA_V, np.array([[0, 1, 2**64 - 1]], dtype=np.uint64),
     "faces: 18446744073709551615 is out of range"),
]


@pytest.mark.parametrize("V,F,message", BAD_SHAPES)
def test_bad_arrays_raise(V, F, message):
    with pytest.raises(ValueError) as raised:
        trigrasp.Mesh(V, F)
    assert str(raised.value) == message


def write_off(path, V, F):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        for v in V:
            f.write(" ".join(repr(float(x)) for x in v) + "\n")
        for face in F:
            f.write(f"{len(face)} " + " ".join(map(str, face)) + "\n")


BAD_MESHES = {
    "index_high": (TETRA_V, TETRA_F + 1),
    "index_negative": (TETRA_V, TETRA_F - 1),
    "no_faces": (TETRA_V, np.zeros((0, 3), dtype=int)),
    "not_finite": (np.array([[0, 0, 0], [1, 0, float("inf")], [0, 1, 0]]), [[0, 1, 2]]),
    "degenerate": (np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]]), [[0, 1, 2]]),
}

# Three faces on one edge: split by the repair, refused by a strict load.
NON_MANIFOLD = ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]],
                [[0, 1, 2], [1, 0, 3], [0, 1, 4]])


@pytest.mark.parametrize("name", sorted(BAD_MESHES))
def test_bad_meshes_raise_the_loaders_message(tmp, name):
    V, F = BAD_MESHES[name]
    path = os.path.join(tmp, name + ".off")
    write_off(path, np.asarray(V, dtype=float), np.asarray(F, dtype=int))
    with pytest.raises(ValueError) as raised:
        trigrasp.Mesh(V, F)
    assert path + ": " + str(raised.value) == cli_error("info", path)


def test_a_non_manifold_edge_is_split_and_refused_when_strict(tmp):
    V, F = NON_MANIFOLD
    path = os.path.join(tmp, "non_manifold.off")
    write_off(path, np.asarray(V, dtype=float), np.asarray(F, dtype=int))
    mesh = trigrasp.Mesh(V, F)
    assert mesh.info()["repairs"]["non_manifold_edges_split"] == 1
    assert mesh.info() == trigrasp.load(path).info()
    with pytest.raises(ValueError) as raised:
        trigrasp.load(path, strict=True)
    assert str(raised.value) == cli_error("info", path, "--strict")
    assert "1 non-manifold edge(s) (shared by more than two faces)" in str(raised.value)


def test_patch_ids_are_checked():
    with pytest.raises(ValueError, match=r"^patch_ids: expected shape \(M,\), one per face, got \(3,\)$"):
        trigrasp.Mesh(TETRA_V, TETRA_F, patch_ids=[0, 1, 2])
    with pytest.raises(ValueError, match=r"^patch_ids: -1 is not a patch id$"):
        trigrasp.Mesh(TETRA_V, TETRA_F, patch_ids=[0, 1, 2, -1])


def test_bad_files_raise_the_commands_message(tmp):
    files = {
        "missing.off": None,
        "empty.off": "",
        "short.off": "OFF\n4 4 0\n0 0 0\n1 0 0\n",
        "index.off": "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
        "mesh.xyz": "1 2 3\n",
        "words.obj": "v 1 2\n",
    }
    for name, text in files.items():
        path = os.path.join(tmp, name)
        if text is not None:
            with open(path, "w") as f:
                f.write(text)
        with pytest.raises(ValueError) as raised:
            trigrasp.load(path)
        assert str(raised.value) == cli_error("info", path), name
