"""Fixtures of the Python module's tests: the module, the `trigrasp` command and the meshes.

Run by `./reproduce test` after ctest, as

    TRIGRASP_CLI=build-asan/bin/trigrasp PYTHONPATH=build-asan/python python3 -m pytest tests/python

TRIGRASP_CLI is the command whose results the module must reproduce (the same build);
TRIGRASP_BUILD_DIR, when set, is the build folder (the install test installs it).
"""

import json
import os
import subprocess

import numpy as np
import pytest

import trigrasp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MESHES = os.path.join(ROOT, "datasets", "meshes")
PAPER_MESHES = ["cube", "sphere", "joystick", "c_shape", "teapot"]


def cli_path():
    path = os.environ.get("TRIGRASP_CLI", os.path.join(ROOT, "build", "bin", "trigrasp"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"TRIGRASP_CLI={path} is not an executable trigrasp command")
    return path


def run_cli(*args, stdin=None):
    """(exit code, stdout, stderr) of `trigrasp ARGS...`."""
    p = subprocess.run([cli_path(), *map(str, args)], input=stdin, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def run_trigrasp(*args, check=True, **kwargs):
    """The finished `trigrasp ARGS...` (a CompletedProcess, text); check: exit 0 is asserted.
    kwargs go to subprocess.run (env=..., for example)."""
    result = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True,
                            **kwargs)
    if check:
        assert result.returncode == 0, result.stderr
    return result


def cli_json(*args):
    code, out, err = run_cli(*args)
    assert code == 0, err
    return json.loads(out)


def cli_error(*args):
    """The message of a refused command: its one stderr line without 'trigrasp: error: '."""
    code, out, err = run_cli(*args)
    assert code == 2, (code, out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("trigrasp: error: "), err
    return lines[0][len("trigrasp: error: "):]


def mesh_path(name):
    return os.path.join(MESHES, name + ".off")


def read_off(path):
    """Vertices and faces of a triangle OFF file, parsed in Python (no trigrasp code)."""
    with open(path) as f:
        words = [w for line in f for w in line.split("#")[0].split()]
    assert words[0] == "OFF"
    nv, nf = int(words[1]), int(words[2])
    at = 4
    V = np.array(words[at:at + 3 * nv], dtype=np.float64).reshape(nv, 3)
    at += 3 * nv
    F = []
    for _ in range(nf):
        k = int(words[at])
        F.append([int(w) for w in words[at + 1:at + 1 + k]])
        at += 1 + k
    return V, np.array(F, dtype=np.int64)


@pytest.fixture(scope="session")
def meshes():
    return {name: trigrasp.load(mesh_path(name)) for name in PAPER_MESHES}


@pytest.fixture
def tmp(tmp_path):
    return str(tmp_path)
