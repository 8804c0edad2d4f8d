"""Small helpers shared by the analysis scripts.

- parse_args(description, add_options=None, complete=None, argv=None): the options every target
  takes (--root, --trigrasp, --out-dir) and the script's own; the output folder is created.
  Unknown options go to complete(args, unknown) when given and are ignored otherwise (table1
  and fig4 are passed the pipeline's --episodes, --threads, --quick, ...).
- add_repository_options(parser), resolve_repository(args): --root and --trigrasp alone, with
  their defaults (smoke.py).
- paper_values(root): analysis/paper_values.json, the paper's numbers, typed once.
- OBJECTS, DISPLAY_NAMES: the five objects of Table I in the paper's order, and the name each
  has in tables and figures.
- TARGETS: the pipeline targets in the order `./reproduce` makes them.
- mesh_file(root, name): ROOT/datasets/meshes/NAME.off, whether or not it exists yet.
- PipelineError, fail(message): a target cannot go on; pipeline.run_target prints the message
  as one line and exits 2.
- read_json(path, default=None): a JSON file, or default when it does not exist.
- atomic_open(path, mode="w"): a file written to a temporary in the same folder, renamed over path
  (os.replace) only when the block succeeds, the temporary removed otherwise. write_text(path,
  text), write_json(path, value), write_csv(path, header, rows) and save_figure(fig, path) write
  through it.
- matplotlib_pyplot(): pyplot on the Agg backend (no display).
- fmt(value, digits=4), pct(fraction), markdown_table(header, rows, align=None): table cells.
- read_off(path): (vertices #V x 3 float array, faces #F x 3 int array) of a triangle OFF file.
- face_normals(vertices, faces): the faces' unit normals (#F x 3).
- mesh_edges(faces): per undirected edge, the faces using it.
- edge_stats(vertices, faces): boundary edges, closed, components (edge-connected), sharp edges
  (SHARP_ANGLE_DEG).
"""

import argparse
import contextlib
import io
import json
import math
import os
import tempfile

OBJECTS = ["joystick", "c_shape", "teapot", "cube", "sphere"]
DISPLAY_NAMES = {"joystick": "Joystick", "c_shape": "C shape", "teapot": "Teapot",
                 "cube": "Cube", "sphere": "Sphere"}

# The pipeline targets (analysis/TARGET.py) in the order of ALL_TARGETS in ./reproduce.
TARGETS = ["table1", "fig4", "calibrate", "fidelity", "table2", "table3", "table4", "fig5",
           "fig6", "fig7", "fig_scaling", "best_known", "table5", "fig6b", "table6", "grippers",
           "physics", "report", "label_bench"]

# An edge is sharp when its two faces' normals differ by more than this (degrees).
SHARP_ANGLE_DEG = 30.0


def add_repository_options(parser):
    """--root and --trigrasp, which every target and smoke.py take."""
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        help="repository root (default: the parent of analysis/)")
    parser.add_argument("--trigrasp", default=None,
                        help="the trigrasp binary (default: ROOT/build/bin/trigrasp)")


def resolve_repository(args):
    """Makes args.root and args.trigrasp absolute; the binary defaults to ROOT/build/bin/trigrasp."""
    args.root = os.path.abspath(args.root)
    if args.trigrasp is None:
        args.trigrasp = os.path.join(args.root, "build", "bin", "trigrasp")
    args.trigrasp = os.path.abspath(args.trigrasp)


def parse_args(description, add_options=None, complete=None, argv=None):
    """--root, --trigrasp and --out-dir, then add_options(parser)'s; creates the output folder.

    ./reproduce passes every target the pipeline's options, so a target ignores the options it
    does not know, or hands them to complete(args, unknown), which finishes the script's own
    options before any folder is made."""
    parser = argparse.ArgumentParser(description=description)
    add_repository_options(parser)
    parser.add_argument("--out-dir", default=None, help="artifacts (default: ROOT/paper_figures)")
    if add_options:
        add_options(parser)
    args, unknown = parser.parse_known_args(argv)
    resolve_repository(args)
    args.out_dir = os.path.abspath(args.out_dir or os.path.join(args.root, "paper_figures"))
    if complete:
        complete(args, unknown)
    os.makedirs(args.out_dir, exist_ok=True)
    return args


def mesh_file(root, name):
    return os.path.join(root, "datasets", "meshes", name + ".off")


def paper_values(root):
    path = os.path.join(root, "analysis", "paper_values.json")
    data = read_json(path)
    if data is None:
        fail("%s not found: the paper's values are typed there" % path)
    return data


class PipelineError(Exception):
    pass


def fail(message):
    raise PipelineError(message)


def read_json(path, default=None):
    try:
        with open(path) as handle:
            return json.load(handle)
    except FileNotFoundError:
        return default


@contextlib.contextmanager
def atomic_open(path, mode="w"):
    """Writes to a temporary file in the same folder, renamed over path only on success, so a
    reader never sees half a file and an interrupted run leaves the previous one."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", dir=folder)
    try:
        with os.fdopen(fd, mode) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_text(path, text):
    with atomic_open(path, "w") as handle:
        handle.write(text)


def write_json(path, value):
    write_text(path, json.dumps(value, indent=2, sort_keys=True) + "\n")


def write_csv(path, header, rows):
    """rows: lists of values; floats written with repr-like precision, None as empty."""
    out = io.StringIO()
    out.write(",".join(header) + "\n")
    for row in rows:
        out.write(",".join(csv_cell(v) for v in row) + "\n")
    write_text(path, out.getvalue())


def csv_cell(value):
    if value is None:
        return ""
    if isinstance(value, float):
        if math.isnan(value):
            return ""
        return "%.6g" % value
    text = str(value)
    if "," in text or '"' in text:
        text = '"' + text.replace('"', '""') + '"'
    return text


def save_figure(fig, path, dpi=150):
    """Saves a matplotlib figure atomically (PNG)."""
    with atomic_open(path, "wb") as handle:
        fig.savefig(handle, format="png", dpi=dpi, bbox_inches="tight")


def matplotlib_pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def fmt(value, digits=4):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if isinstance(value, int):
        return str(value)
    return "%.*f" % (digits, value)


def pct(fraction):
    """A fraction as a whole percentage: 0.25 -> "25%"."""
    return "%.0f%%" % (100 * fraction)


def markdown_table(header, rows, align=None):
    align = align or ["l"] + ["r"] * (len(header) - 1)
    marks = {"l": ":---", "r": "---:", "c": ":---:"}
    lines = ["| " + " | ".join(header) + " |",
             "| " + " | ".join(marks[a] for a in align) + " |"]
    for row in rows:
        lines.append("| " + " | ".join(str(c) for c in row) + " |")
    return "\n".join(lines) + "\n"


# numpy is imported inside the functions that use it: the pipeline scripts that need no arrays,
# and smoke.py, import this module and run without it.


def read_off(path):
    import numpy as np
    with open(path) as f:
        tokens = [t for line in f for t in line.split("#", 1)[0].split()]
    if not tokens or tokens[0] != "OFF":
        fail("%s is not an OFF file" % path)
    nv, nf = int(tokens[1]), int(tokens[2])
    vertices = np.array(tokens[4:4 + 3 * nv], dtype=float).reshape(nv, 3)
    rest = np.array(tokens[4 + 3 * nv:4 + 3 * nv + 4 * nf], dtype=np.int64).reshape(nf, 4)
    if (rest[:, 0] != 3).any():
        fail("%s has non-triangular faces" % path)
    return vertices, rest[:, 1:]


def face_normals(vertices, faces):
    import numpy as np
    normals = np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]],
                       vertices[faces[:, 2]] - vertices[faces[:, 0]])
    return normals / np.linalg.norm(normals, axis=1)[:, None]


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
    import numpy as np
    edges = mesh_edges(faces)
    normals = face_normals(vertices, faces)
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

