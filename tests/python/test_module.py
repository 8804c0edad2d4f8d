"""The module itself: what it needs at import time, and a docstring on everything it offers."""

import subprocess
import sys

import pytest

import trigrasp
from conftest import mesh_path

PUBLIC = ["Mesh", "Result", "load", "plan", "plan_jaw", "sample", "quality", "quality_of_wrenches",
          "min_mu", "view", "smooth", "plan_cloud", "label", "load_labels", "to_acronym",
          "from_acronym", "to_graspnet", "from_graspnet", "simulate"]

# The functions whose library is loaded when they are first called: the extension module, the
# shared library it needs (as /proc/self/maps names it) and a call that loads it.
DEFERRED = [
    ("smooth", "_smooth", "libipopt", "trigrasp.smooth(%r, K=5, restarts=1)" % mesh_path("cube")),
    ("plan_cloud", "_cloud", "libpcl_", "trigrasp.plan_cloud(from_mesh=%r, K=5, restarts=1)"
     % mesh_path("cube")),
    ("label", "_label", "libhdf5", "trigrasp.label([%r], out=tempfile.mkdtemp(), grasps=1, K=5, "
     "restarts=1)" % mesh_path("cube")),
]


def test_import_needs_nothing_beyond_numpy():
    code = ("import sys; before = set(sys.modules); import trigrasp; "
            "print('\\n'.join(sorted(set(sys.modules) - before)))")
    new = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    outside = [m for m in new if m not in ("trigrasp", "trigrasp._core", "trigrasp._build")
               and m.split(".")[0] != "numpy"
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


def maps_after(code):
    """The shared libraries mapped into a fresh Python after `import trigrasp` and `code`."""
    script = ("import tempfile, trigrasp\n%s\n"
              "print(open('/proc/self/maps').read())" % code)
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stdout


def built(module):
    import importlib.util
    return importlib.util.find_spec("trigrasp." + module) is not None


def test_import_loads_no_heavy_library():
    maps = maps_after("")
    for _, module, library, _ in DEFERRED:
        assert library not in maps, library
        assert "trigrasp/%s." % module not in maps, module
    # Nor does reading what the package offers.
    maps = maps_after("dir(trigrasp); repr(trigrasp.smooth)")
    assert "libipopt" not in maps and "trigrasp/_smooth." not in maps


@pytest.mark.parametrize("name, module, library, call", DEFERRED)
def test_a_deferred_function_loads_its_library_when_called(name, module, library, call):
    if not built(module):
        pytest.skip("trigrasp.%s is not built (its library was not found)" % module)
    maps = maps_after(call)
    assert library in maps and "trigrasp/%s." % module in maps
    # The others stay unloaded.
    for other_name, other, other_library, _ in DEFERRED:
        if other != module and other_library != library:
            assert "trigrasp/%s." % other not in maps, other


def test_a_function_of_a_missing_module_names_what_is_missing(tmp_path):
    # A package whose _smooth is absent, as a build without Ipopt makes it: its own copy of the
    # package folder without that one module.
    import os
    import shutil
    package = os.path.dirname(trigrasp.__file__)
    copy = tmp_path / "trigrasp"
    copy.mkdir()
    for f in os.listdir(package):
        if not f.startswith("_smooth.") and f != "__pycache__":
            shutil.copy(os.path.join(package, f), copy / f)
    script = ("import trigrasp\n"
              "assert trigrasp.__file__.startswith(%r)\n"
              "print(trigrasp.smooth.__doc__.splitlines()[0])\n"
              "try:\n    trigrasp.smooth('x.off')\n"
              "except ImportError as e:\n    print(e)\n" % str(tmp_path))
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=str(tmp_path)))
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0] == "smooth(...): not available in this build."
    assert lines[1] == ("trigrasp.smooth needs Ipopt, and this build of trigrasp has no "
                        "trigrasp._smooth (TRIGRASP_BUILD_SMOOTH was off or Ipopt was not found "
                        "when it was built)")


def test_the_readme_and_the_python_page_list_every_function():
    import os
    import re
    from conftest import ROOT
    with open(os.path.join(ROOT, "README.md")) as f:
        readme = f.read()
    section = readme[readme.index("## Quick start: Python"):]
    section = section[:section.index("\n## ", 1)]
    listed = section[section.index("The functions are"):]
    listed = listed[:listed.index(";")]
    with open(os.path.join(ROOT, "docs", "python.md")) as f:
        page = f.read()
    table = re.findall(r"^\| `(\w+)\(", page, re.M)
    functions = sorted(set(trigrasp.__all__) - {"Result"})  # the functions and Mesh
    assert sorted(set(PUBLIC) - {"Result"}) == functions
    assert sorted(re.findall(r"`(\w+)`", listed)) == functions
    assert sorted(table) == functions
    assert "docs/python.md" in readme


def test_the_package_is_built_on_the_application_layer_not_on_the_command_line():
    import glob
    import os
    from conftest import ROOT
    sources = glob.glob(os.path.join(ROOT, "src", "python", "**", "*.*"), recursive=True)
    assert sources
    for path in sources:
        with open(path) as f:
            text = f.read()
        assert '"cli/' not in text and "trigrasp_cli" not in text, path
    # And no extension module is linked with the command line's library (the Makefiles' link
    # lines of the build under test, when it has them).
    build = os.environ.get("TRIGRASP_BUILD_DIR")
    links = glob.glob(os.path.join(build, "src", "python", "CMakeFiles", "*", "link.txt")) \
        if build else []
    for link in links:
        with open(link) as f:
            assert "trigrasp_cli" not in f.read(), link
