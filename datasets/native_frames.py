#!/usr/bin/env python3
"""The paper objects in the frames their authors' files plausibly had, for the fidelity study.

trigrasp's meshes (datasets/meshes/NAME.off) are in metres, in frames chosen here. With torques
about the centre of mass divided by the largest radius, Q does not depend on the frame. But the
plainest implementation of the paper's Eq. 1 takes torques p x f in the file's own units about
the file's own origin, and then Q depends on both. These variants put each object in a frame its
source defines (or, where nothing does, in one its construction suggests), so that reading can
be tested; they do not replace the metric meshes.

Each variant is x' = s x + t of a metric mesh, same faces, written in the shortest decimal form
that reads back to the same double. Running this script rewrites datasets/meshes/native/ (the
output is the same on every run); tests/native_frames_test.cpp checks the relation on the
committed files.

    /usr/bin/python3 datasets/native_frames.py [--root ROOT]
"""

import argparse
import json
import os
import tempfile

# name: (source object, scale s, translation t, provenance)
VARIANTS = {
    "sphere_unit": ("sphere", 25.0, (0.0, 0.0, 0.0),
                    "the unit sphere at the origin: the common frame of a sphere"),
    "cube_unit": ("cube", 20.0, (0.5, 0.5, 0.5),
                  "the unit cube [0, 1]^3: the common frame of a cube (a box from the origin)"),
    "teapot_newell": ("teapot", 25.0, (0.0, 0.0, 0.0),
                      "Newell's teapot in the units of its control points (3.15 tall, the "
                      "bottom at z = 0)"),
    "teapot_glut": ("teapot", 12.5, (0.0, 0.0, -0.75),
                    "the GLUT teapot of size 1: Newell's control points moved down by 1.5 and "
                    "halved (glutSolidTeapot), so about vertically centred; GLUT also turns z "
                    "to y, which changes no Q"),
    "joystick_construction": ("joystick", 20.0, (0.0, 0.0, 0.0),
                              "the joystick in its construction units (the base [-1, 1]^2 x "
                              "[0, 1], datasets/README.md)"),
    "c_shape_x25": ("c_shape", 25.0, (0.0, 0.0, 0.0),
                    "the C shape with 2 units of width, the scale of the joystick's "
                    "construction, and the origin at a corner as built"),
}


def read_off(path):
    with open(path) as f:
        tokens = f.read().split()
    if tokens[0] != "OFF":
        raise SystemExit("%s: not an OFF file" % path)
    nv, nf = int(tokens[1]), int(tokens[2])
    values = tokens[4:4 + 3 * nv]
    vertices = [tuple(float(x) for x in values[3 * i:3 * i + 3]) for i in range(nv)]
    faces = tokens[4 + 3 * nv:]
    face_lines = []
    k = 0
    for _ in range(nf):
        count = int(faces[k])
        face_lines.append(" ".join(faces[k:k + count + 1]))
        k += count + 1
    return vertices, face_lines


def number(x):
    if x == 0.0:
        x = 0.0  # no "-0"
    text = repr(x)
    return text[:-2] if text.endswith(".0") else text


def off_text(vertices, face_lines):
    lines = ["OFF", "%d %d 0" % (len(vertices), len(face_lines))]
    lines += [" ".join(number(c) for c in v) for v in vertices]
    lines += face_lines
    return "\n".join(lines) + "\n"


def write(path, text):
    folder = os.path.dirname(path)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--root", default=os.path.dirname(here), help="repository root")
    args = parser.parse_args()
    meshes = os.path.join(args.root, "datasets", "meshes")
    out = os.path.join(meshes, "native")
    os.makedirs(out, exist_ok=True)
    provenance = {}
    for name, (source, s, t, why) in VARIANTS.items():
        vertices, faces = read_off(os.path.join(meshes, source + ".off"))
        moved = [tuple(s * c + o for c, o in zip(v, t)) for v in vertices]
        write(os.path.join(out, name + ".off"), off_text(moved, faces))
        provenance[name] = {"file": "datasets/meshes/native/%s.off" % name,
                            "source": "datasets/meshes/%s.off" % source,
                            "scale": s, "translation": list(t), "frame": why}
    write(os.path.join(out, "native_frames.json"), json.dumps(provenance, indent=1) + "\n")
    for name in VARIANTS:
        print(os.path.join(out, name + ".off"))


if __name__ == "__main__":
    main()
