#!/usr/bin/env python3
"""Random grasps of a mesh as `trigrasp quality` input: one JSON line per grasp, each contact a
uniformly chosen face and a uniform point in it (barycentric alpha1, alpha2).

    python3 tests/bench/random_grasps.py datasets/meshes/joystick.off 10000 > grasps.jsonl
    time build/bin/trigrasp quality --mesh datasets/meshes/joystick.off grasps.jsonl > fast.jsonl
    time build/bin/trigrasp quality --mesh datasets/meshes/joystick.off --evaluator qhull \\
        grasps.jsonl > qhull.jsonl
"""
import argparse
import json
import random


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", help="an OFF mesh")
    parser.add_argument("count", type=int, help="number of grasps")
    parser.add_argument("--fingers", type=int, default=4)
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()
    with open(args.mesh) as f:
        tokens = [t for line in f for t in line.split("#")[0].split()]
    if not tokens or tokens[0] != "OFF":
        parser.error("%s: not an OFF file" % args.mesh)
    faces = int(tokens[2])
    rng = random.Random(args.seed)
    for _ in range(args.count):
        contacts = []
        for _ in range(args.fingers):
            a, b = rng.random(), rng.random()
            if a + b > 1:
                a, b = 1 - a, 1 - b
            contacts.append({"face": rng.randrange(faces), "bary": [a, b]})
        print(json.dumps({"contacts": contacts}))


if __name__ == "__main__":
    main()
