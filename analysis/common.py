"""Small helpers shared by the analysis scripts.

- parse_args(description, add_options=None): the pipeline's options (--root, --trigrasp);
  unknown options (--episodes, --threads, --quick, ...) are ignored.
- paper_values(root): analysis/paper_values.json, the paper's numbers, typed once.
- OBJECTS, DISPLAY_NAMES: the five objects of Table I in the paper's order.
- read_off(path): (vertices #V x 3 float array, faces #F x 3 int array) of a triangle OFF file.
- read_patches(path): a NAME.patches.json as a dict.
- mesh_edges(faces): per undirected edge, the faces using it.
- edge_stats(vertices, faces): boundary edges, closed, components (edge-connected), sharp edges.
- write_text(path, text): atomic write (temporary file in the same folder, then os.replace).
"""

import argparse
import json
import os
import tempfile

import numpy as np

OBJECTS = ["joystick", "c_shape", "teapot", "cube", "sphere"]
DISPLAY_NAMES = {"joystick": "Joystick", "c_shape": "C shape", "teapot": "Teapot",
                 "cube": "Cube", "sphere": "Sphere"}
# An edge is sharp when its two faces' normals differ by more than this (degrees).
SHARP_ANGLE_DEG = 30.0


def parse_args(description, add_options=None):
    parser = argparse.ArgumentParser(description=description)
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--root", default=os.path.dirname(here), help="repository root")
    parser.add_argument("--trigrasp", default=None,
                        help="the trigrasp command (default ROOT/build/bin/trigrasp)")
    parser.add_argument("--out-dir", default=None,
                        help="where the artifacts go (default ROOT/paper_figures)")
    if add_options:
        add_options(parser)
    args, _unknown = parser.parse_known_args()
    args.root = os.path.abspath(args.root)
    if args.trigrasp is None:
        args.trigrasp = os.path.join(args.root, "build", "bin", "trigrasp")
    args.out_dir = os.path.abspath(args.out_dir or os.path.join(args.root, "paper_figures"))
    os.makedirs(args.out_dir, exist_ok=True)
    return args


def paper_values(root):
    with open(os.path.join(root, "analysis", "paper_values.json")) as f:
        return json.load(f)


def read_off(path):
    with open(path) as f:
        tokens = [t for line in f for t in line.split("#", 1)[0].split()]
    if not tokens or tokens[0] != "OFF":
        raise ValueError(f"{path}: not an OFF file")
    nv, nf = int(tokens[1]), int(tokens[2])
    pos = 4
    vertices = np.array(tokens[pos:pos + 3 * nv], dtype=float).reshape(nv, 3)
    pos += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(tokens[pos])
        if k != 3:
            raise ValueError(f"{path}: a face with {k} vertices (triangles only)")
        faces.append([int(t) for t in tokens[pos + 1:pos + 4]])
        pos += 4
    return vertices, np.array(faces, dtype=int).reshape(-1, 3)


def read_patches(path):
    with open(path) as f:
        return json.load(f)


def mesh_edges(faces):
    edges = {}
    for fi, face in enumerate(faces):
        for e in range(3):
            a, b = int(face[e]), int(face[(e + 1) % 3])
            edges.setdefault((min(a, b), max(a, b)), []).append(fi)
    return edges


def edge_stats(vertices, faces, sharp_angle_deg=SHARP_ANGLE_DEG):
    """Counts on the mesh as stored: boundary edges (one face), components (faces joined across
    shared edges, so faces meeting at a single vertex are separate components, as the planner's
    walk sees them), and sharp edges (two faces whose normals differ by more than
    sharp_angle_deg)."""
    edges = mesh_edges(faces)
    normals = np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]],
                       vertices[faces[:, 2]] - vertices[faces[:, 0]])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    parent = list(range(len(faces)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    boundary = sharp = non_manifold = 0
    cos_limit = np.cos(np.radians(sharp_angle_deg))
    for users in edges.values():
        if len(users) == 1:
            boundary += 1
            continue
        if len(users) > 2:
            non_manifold += 1
        for other in users[1:]:
            parent[find(other)] = find(users[0])
        if len(users) == 2 and np.dot(normals[users[0]], normals[users[1]]) < cos_limit:
            sharp += 1
    components = len({find(i) for i in range(len(faces))})
    return {"boundary_edges": boundary, "closed": boundary == 0, "components": components,
            "sharp_edges": sharp, "non_manifold_edges": non_manifold}


def write_text(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
