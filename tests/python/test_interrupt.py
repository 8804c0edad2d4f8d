"""Ctrl-C during a long batch raises KeyboardInterrupt at the next grasp boundary."""

import os
import subprocess
import sys
import textwrap

import pytest

from conftest import mesh_path

SCRIPT = textwrap.dedent("""
    import os, signal, sys, threading
    import numpy as np
    import trigrasp
    mesh = trigrasp.load(sys.argv[1])
    what = sys.argv[2]
    # SIGINT as a terminal sends it, to the process, once the batch is under way.
    threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    try:
        if what == "plan":
            trigrasp.plan(mesh, episodes=1000000, threads=1)
        elif what == "plan_jaw":
            trigrasp.plan_jaw(mesh, max_width=0.1, episodes=1000000, threads=1)
        elif what == "smooth":
            trigrasp.smooth(sys.argv[1], K=10, restarts=1, episodes=1000000, threads=1)
        elif what == "plan_cloud":
            trigrasp.plan_cloud(from_mesh=sys.argv[1], episodes=1000000, threads=1)
        elif what == "label":
            # One object of a million grasps: the object under way is discarded.
            out = sys.argv[3]
            trigrasp.label([sys.argv[1]], out=out, grasps=1000000, threads=1)
        else:
            # qhull hulls of 24 contacts x 8 edges: a tenth of a second or more each.
            rng = np.random.default_rng(1)
            faces = rng.integers(0, mesh.num_faces, size=(20000, 24))
            bary = np.full((20000, 24, 2), 1 / 3)
            trigrasp.quality(mesh, faces, bary, evaluator="qhull", threads=2)
    except KeyboardInterrupt:
        print("interrupted")
        if what == "label":
            print(sorted(os.listdir(os.path.join(sys.argv[3], "objects"))))
        sys.exit(0)
    print("finished")
""")


def built(module):
    import importlib.util
    return importlib.util.find_spec("trigrasp." + module) is not None


@pytest.mark.parametrize("what", ["plan", "quality", "plan_jaw", "smooth", "plan_cloud"])
def test_ctrl_c_stops_a_batch(what):
    module = {"smooth": "_smooth", "plan_cloud": "_cloud"}.get(what)
    if module and not built(module):
        pytest.skip("trigrasp.%s is not built" % module)
    # Hours of work if Ctrl-C were not seen; the timeout only stops a test that would hang.
    p = subprocess.run([sys.executable, "-c", SCRIPT, mesh_path("joystick"), what],
                       capture_output=True, text=True, timeout=120, env=os.environ)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "interrupted"


def test_ctrl_c_stops_label_and_discards_the_object_under_way(tmp_path):
    if not built("_label"):
        pytest.skip("trigrasp._label is not built")
    p = subprocess.run([sys.executable, "-c", SCRIPT, mesh_path("joystick"), "label",
                        str(tmp_path / "labels")],
                       capture_output=True, text=True, timeout=120, env=os.environ)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split("\n")[:2] == ["interrupted", "[]"]
    assert "[label] interrupted: 0 of 1 objects done" in p.stderr
