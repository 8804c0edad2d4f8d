"""`cmake --install` puts the module into the prefix's site-packages, importable from there."""

import os
import re
import subprocess
import sys

import pytest

from conftest import mesh_path


def test_installed_module_plans(tmp):
    build = os.environ.get("TRIGRASP_BUILD_DIR")
    if not build:
        pytest.skip("TRIGRASP_BUILD_DIR (the build folder to install) is not set")
    with open(os.path.join(build, "CMakeCache.txt")) as f:
        site = re.search(r"^TRIGRASP_PYTHON_INSTALL_DIR:\w+=(.*)$", f.read(), re.M).group(1)
    prefix = os.path.join(tmp, "prefix")
    subprocess.run(["cmake", "--install", build, "--prefix", prefix], check=True,
                   capture_output=True)
    env = dict(os.environ, PYTHONPATH=os.path.join(prefix, site))
    code = ("import trigrasp; m = trigrasp.load(%r); r = trigrasp.plan(m, K=10, restarts=1); "
            "print(trigrasp.__file__); print(r.force_closure)" % mesh_path("cube"))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out[0].startswith(os.path.join(prefix, site) + os.sep)
    assert out[1] == "True"
