#!/usr/bin/env python3
"""Writes the fuzzing harnesses' seed corpus (tests/fuzz/corpus/NAME/) from the project's own
test inputs: the small dataset meshes and their patch files, a tetrahedron and a cube in every
encoding the loader reads, the quality lines and command lines of the CLI tests, and small point
clouds; and the files of the repairs and the readers' extras (--new: those alone). Run from
anywhere; the corpus is committed, this script is how it was made."""
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "tests", "fuzz", "corpus")

TET_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TET_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
CUBE_V = [(x, y, z) for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)]
CUBE_Q = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]


def write(name, filename, data):
    d = os.path.join(OUT, name)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, filename), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def off(V, F, keyword="OFF"):
    s = "%s\n%d %d 0\n" % (keyword, len(V), len(F))
    s += "".join(" ".join(repr(float(c)) for c in v) + ("" if keyword == "OFF" else " 1") + "\n"
                 for v in V)
    return s + "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in F)


def binary_off(V, F):
    b = b"OFF BINARY\n" + struct.pack(">iii", len(V), len(F), 0)
    for v in V:
        b += struct.pack(">fff", *v)
    for f in F:
        b += struct.pack(">i", len(f)) + struct.pack(">" + "i" * len(f), *f) + struct.pack(">i", 0)
    return b


def obj(V, F):
    return ("# a test\no thing\n" + "".join("v %r %r %r\n" % tuple(map(float, v)) for v in V)
            + "vn 0 0 1\n" + "".join("f " + " ".join(str(i + 1) for i in f) + "\n" for f in F))


def triangles(F):
    return [t for f in F for t in ([f] if len(f) == 3 else [(f[0], f[i], f[i + 1])
                                                          for i in range(1, len(f) - 1)])]


def stl_ascii(V, F):
    s = "solid t\n"
    for f in triangles(F):
        s += "facet normal 0 0 0\nouter loop\n" + "".join(
            "vertex %r %r %r\n" % tuple(map(float, V[i])) for i in f) + "endloop\nendfacet\n"
    return s + "endsolid t\n"


def stl_binary(V, F):
    T = triangles(F)
    b = b"binary stl".ljust(80, b" ") + struct.pack("<I", len(T))
    for f in T:
        b += struct.pack("<fff", 0, 0, 0) + b"".join(struct.pack("<fff", *V[i]) for i in f) + b"\0\0"
    return b


def ply(V, F, binary):
    head = ("ply\nformat %s 1.0\ncomment test\nelement vertex %d\nproperty double x\n"
            "property double y\nproperty double z\nelement face %d\n"
            "property list uchar int vertex_indices\nend_header\n"
            % ("binary_little_endian" if binary else "ascii", len(V), len(F)))
    if not binary:
        return head + "".join("%r %r %r\n" % tuple(map(float, v)) for v in V) + "".join(
            "%d %s\n" % (len(f), " ".join(map(str, f))) for f in F)
    b = head.encode() + b"".join(struct.pack("<ddd", *v) for v in V)
    return b + b"".join(struct.pack("<B", len(f)) + struct.pack("<" + "i" * len(f), *f) for f in F)


def ply_extras(V, F, fmt):
    """Extra vertex and face properties (scalars and lists), an element between and after."""
    head = ("ply\nformat %s 1.0\nelement vertex %d\nproperty uchar red\nproperty float x\n"
            "property float y\nproperty float z\nproperty list uchar ushort wedge\n"
            "element material 1\nproperty short shine\nelement face %d\nproperty uchar flags\n"
            "property list uchar uint vertex_indices\nproperty list uchar float texcoord\n"
            "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
            % (fmt, len(V), len(F)))
    if fmt == "ascii":
        return (head + "".join("9 %r %r %r 1 7\n" % tuple(map(float, v)) for v in V) + "3\n"
                + "".join("1 %d %s 2 0.5 0.5\n" % (len(f), " ".join(map(str, f))) for f in F)
                + "0 1\n")
    e = ">" if fmt == "binary_big_endian" else "<"
    b = head.encode() + b"".join(struct.pack(e + "BfffBH", 9, *v, 1, 7) for v in V)
    b += struct.pack(e + "h", 3)
    for f in F:
        b += struct.pack(e + "BB", 1, len(f)) + struct.pack(e + "I" * len(f), *f)
        b += struct.pack(e + "Bff", 2, 0.5, 0.5)
    return b + struct.pack(e + "ii", 0, 1)


def obj_extras(V, F):
    """Continued lines, line and point elements, a face of two corners, negative indices."""
    s = "# extras\nmtllib a.mtl\n" + "".join("v %r %r \\\n %r\n" % tuple(map(float, v)) for v in V)
    s += "vt 0 0\nl 1 2 3\np 1\nf 1 2\n"
    return s + "".join("f " + " ".join(str(i - len(V)) for i in f) + "\n" for f in F)


def main():
    # What the repair mends: a fin on an edge of the cube, a face of two corners, a short STL
    # facet, the cube's faces each with their own, slightly moved vertices.
    fin_V = CUBE_V + [(0, -3, -3)]
    write("mesh_off", "fin.off", off(fin_V, CUBE_Q + [(0, 1, 8)]))
    write("mesh_off", "short_face.off", off(TET_V, TET_F + [(0, 1)]))
    write("mesh_stl", "short_facet.stl", stl_ascii(TET_V, TET_F).replace(
        "endsolid", "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nendloop\nendfacet\nendsolid"))
    seam_V, seam_F = [], []
    for q, quad in enumerate(CUBE_Q):
        seam_F.append(tuple(len(seam_V) + k for k in range(4)))
        seam_V += [tuple(c + 1e-7 * q for c in CUBE_V[i]) for i in quad]
    write("mesh_stl", "seams.stl", stl_binary(seam_V, seam_F))
    write("mesh_obj", "extras.obj", obj_extras(TET_V, TET_F))
    for fmt in ("ascii", "binary_little_endian", "binary_big_endian"):
        write("mesh_ply", "extras_%s.ply" % fmt, ply_extras(TET_V, TET_F, fmt))
    if "--new" in sys.argv:
        return 0
    for name, V, F in (("tet", TET_V, TET_F), ("cube", CUBE_V, CUBE_Q)):
        write("mesh_off", name + ".off", off(V, F))
        write("mesh_off", name + "_coff.off", off(V, F, "COFF").replace(" 1\n", "\n"))
        write("mesh_off", name + "_4off.off", off(V, F, "4OFF"))
        write("mesh_off", name + "_binary.off", binary_off(V, F))
        write("mesh_obj", name + ".obj", obj(V, F))
        write("mesh_stl", name + "_ascii.stl", stl_ascii(V, F))
        write("mesh_stl", name + "_binary.stl", stl_binary(V, F))
        write("mesh_ply", name + "_ascii.ply", ply(V, F, False))
        write("mesh_ply", name + "_binary.ply", ply(V, F, True))
    for mesh in ("cube", "c_shape"):
        with open(os.path.join(ROOT, "datasets", "meshes", mesh + ".off"), "rb") as f:
            write("mesh_off", "dataset_" + mesh + ".off", f.read())
    with open(os.path.join(ROOT, "datasets", "meshes", "cube.patches.json"), "rb") as f:
        write("patches", "dataset_cube.patches.json", f.read())
    write("patches", "face_patch.json",
          '{"patches": [{"id": 0, "kind": "plane"}], "face_patch": [0,0,0,0,0,0,0,0,0,0,0,0]}')

    # Quality lines: the first byte picks the mesh (bit 0) and the metric (bit 1).
    axes = "[[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]," \
           "[-1,0,0,0,0,0],[0,-1,0,0,0,0],[0,0,-1,0,0,0],[0,0,0,-1,0,0],[0,0,0,0,-1,0]," \
           "[0,0,0,0,0,-1]]"
    sphere = ('{"contacts": [{"p": [1,0,0], "n": [1,0,0]}, {"p": [-1,0,0], "n": [-1,0,0]}, '
              '{"p": [0,0.6,0.8], "n": [0,0.6,0.8]}, {"p": [0,-0.8,-0.6], "n": [0,-0.8,-0.6]}], '
              '"mu": 0.5, "cone_edges": 6, "torque_origin": [0,0,0], "torque_scale": 1.0}')
    bary = '{"contacts": [{"face": 0, "bary": [0.2, 0.3]}, {"face": 3, "bary": [0.5, 0.1]}, ' \
           '{"face": 7, "bary": [0.3, 0.3]}, {"face": 10, "bary": [0.1, 0.6]}]}'
    write("quality", "axes", b"\0" + ('{"wrenches": %s}' % axes).encode())
    write("quality", "axes_linf", b"\2" + ('{"wrenches": %s, "group_size": 2}' % axes).encode())
    write("quality", "sphere", b"\0" + sphere.encode())
    write("quality", "bary", b"\1" + bary.encode())
    write("quality", "outside", b"\0" + b'{"wrenches": [[1,2,3,4,5,6],[2,2,3,4,5,6]]}')

    # Command lines: the first byte picks plan (0), sample (1) or plan-jaw (2).
    for i, (cmd, line) in enumerate([
            (0, "cube.off --K 10 --restarts 2 --seed 3 --mu 0.4"),
            (0, "cube.off --fingers 3 --step 0.3 --min-step 0.01 --finger-order 2,1,3"),
            (0, "cube.off --torque-scale unit --torque-origin bbox-min --metric linf"),
            (0, "cube.off --episodes 5 --out r.jsonl --force --polish --curve --trace"),
            (1, "cube.off --evaluations 100 --cone-edges 6 --threads 2"),
            (2, "cube.off --convergence literal --step-scope episode --restart-start continue")]):
        write("options", "line%d" % i, bytes([cmd]) + line.replace(" ", "\0").encode())

    # Point clouds: the first byte picks PLY (1) or PCD (0).
    pts = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0.5, 0.5, 0.5)]
    pcd = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
           "WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n" % (len(pts), len(pts))
           + "".join("%g %g %g\n" % p for p in pts))
    write("cloud", "ascii_pcd", b"\0" + pcd.encode())
    write("cloud", "binary_pcd", b"\0" + pcd.replace("DATA ascii", "DATA binary").split(
        "DATA binary\n")[0].encode() + b"DATA binary\n" + b"".join(struct.pack("<fff", *p) for p in pts))
    cloud_ply = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                 "property float z\nend_header\n" % len(pts) + "".join("%g %g %g\n" % p for p in pts))
    write("cloud", "ascii_ply", b"\1" + cloud_ply.encode())
    return 0


if __name__ == "__main__":
    sys.exit(main())
