#!/usr/bin/env python3
"""Table I: the number of triangles in each mesh, against the paper.

For each object of datasets/meshes, `trigrasp info` gives the triangle count, closed, components
and boundary edges as the planner's mesh core sees them; the same numbers are computed here from
the OFF file independently and must agree. Sharp edges (the two faces' normals differ by more
than 30 degrees) are counted here from the OFF file. Writes paper_figures/table1.md and .csv;
exits 1 when a count differs from the paper's.
"""

import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

COLUMNS = ["object", "paper_triangles", "triangles", "match", "closed", "components",
           "boundary_edges", "sharp_edges"]


def trigrasp_info(trigrasp, mesh):
    if not os.access(trigrasp, os.X_OK):
        sys.exit(f"table1: error: {trigrasp} not found (build it first: ./reproduce build)")
    run = subprocess.run([trigrasp, "info", mesh], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"table1: error: trigrasp info {mesh}: {run.stderr.strip()}")
    return json.loads(run.stdout)


def rows(args):
    paper = common.paper_values(args.root)["table1"]["triangles"]
    out = []
    for name in common.OBJECTS:
        mesh = common.mesh_file(args.root, name)
        info = trigrasp_info(args.trigrasp, mesh)
        vertices, faces = common.read_off(mesh)
        own = common.edge_stats(vertices, faces)
        own["triangles"] = len(faces)
        for key in ("triangles", "closed", "components", "boundary_edges"):
            if info[key] != own[key]:
                sys.exit(f"table1: error: {name}: trigrasp info gives {key} = {info[key]}, "
                         f"the OFF file {own[key]}")
        out.append({"object": common.DISPLAY_NAMES[name], "paper_triangles": paper[name],
                    "triangles": info["triangles"],
                    "match": "yes" if info["triangles"] == paper[name] else "no",
                    "closed": "yes" if info["closed"] else "no",
                    "components": info["components"], "boundary_edges": info["boundary_edges"],
                    "sharp_edges": own["sharp_edges"]})
    return out


def main():
    args = common.parse_args(__doc__.splitlines()[0])
    table = rows(args)
    source = common.paper_values(args.root)["table1"]["source"]
    header = ["Object", "Paper # triangles", "Ours", "Match", "Closed", "Components",
              "Boundary edges", "Sharp edges (> 30°)"]
    md = [f"# Table I: number of triangles in the meshes", "",
          f"Paper values from {source}. Ours: `datasets/meshes/NAME.off` (built by "
          "`build_meshes`), counted by `trigrasp info`; sharp edges: interior edges whose two "
          f"face normals differ by more than {common.SHARP_ANGLE_DEG:g} degrees. Components are "
          "edge-connected.", "",
          "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in table:
        md.append("| " + " | ".join(str(r[c]) for c in COLUMNS) + " |")
    folder = args.out_dir
    common.write_text(os.path.join(folder, "table1.md"), "\n".join(md) + "\n")
    common.write_csv(os.path.join(folder, "table1.csv"), COLUMNS,
                     [[r[c] for c in COLUMNS] for r in table])
    print("\n".join(md[4:]))
    if any(r["match"] != "yes" for r in table):
        sys.exit("table1: error: a triangle count differs from the paper's")


if __name__ == "__main__":
    main()
