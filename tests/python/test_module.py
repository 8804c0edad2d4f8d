"""The module itself: what it needs at import time, and a docstring on everything it offers."""

import subprocess
import sys

import trigrasp

PUBLIC = ["Mesh", "Result", "load", "plan", "sample", "quality", "quality_of_wrenches", "min_mu",
          "simulate"]


def test_import_needs_nothing_beyond_numpy():
    code = ("import sys; before = set(sys.modules); import trigrasp; "
            "print('\\n'.join(sorted(set(sys.modules) - before)))")
    new = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    outside = [m for m in new if m != "trigrasp" and m.split(".")[0] != "numpy"
               and m.split(".")[0] not in sys.stdlib_module_names]
    assert outside == []


def test_everything_public_has_a_docstring():
    assert set(PUBLIC) <= set(dir(trigrasp))
    assert trigrasp.__doc__ and trigrasp.__version__
    for name in PUBLIC:
        assert len(getattr(trigrasp, name).__doc__ or "") > 60, name
    for cls in (trigrasp.Mesh, trigrasp.Result):
        for attr, value in vars(cls).items():
            if not attr.startswith("_"):
                assert value.__doc__, f"{cls.__name__}.{attr}"
    for name in ("quality", "quality_of_wrenches", "Mesh", "plan"):
        assert "(B, " in getattr(trigrasp, name).__doc__ or "(N, 3)" in getattr(
            trigrasp, name).__doc__ or "(n," in getattr(trigrasp, name).__doc__, name
