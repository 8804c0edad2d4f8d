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
        else:
            # qhull hulls of 24 contacts x 8 edges: a tenth of a second or more each.
            rng = np.random.default_rng(1)
            faces = rng.integers(0, mesh.num_faces, size=(20000, 24))
            bary = np.full((20000, 24, 2), 1 / 3)
            trigrasp.quality(mesh, faces, bary, evaluator="qhull", threads=2)
    except KeyboardInterrupt:
        print("interrupted")
        sys.exit(0)
    print("finished")
""")


@pytest.mark.parametrize("what", ["plan", "quality"])
def test_ctrl_c_stops_a_batch(what):
    # Hours of work if Ctrl-C were not seen; the timeout only stops a test that would hang.
    p = subprocess.run([sys.executable, "-c", SCRIPT, mesh_path("joystick"), what],
                       capture_output=True, text=True, timeout=120, env=os.environ)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "interrupted"
