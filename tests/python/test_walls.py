"""The library's walls (docs/design.md, "Layers"): a module's internal/ headers are included by that
module alone, and what it offers the others is in src/trigrasp/internal/, whose headers include
no module's internal/ header. Tests, which test the internal units, are outside the walls."""

import os
import re

from conftest import ROOT

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
MODULE_INTERNAL = re.compile(r"^trigrasp/([a-z_]+)/internal/")


def sources():
    for top in ("src", "baselines", "datasets"):
        for folder, _, files in os.walk(os.path.join(ROOT, top)):
            for name in files:
                if name.endswith((".h", ".cpp", ".inc")):
                    path = os.path.join(folder, name)
                    yield os.path.relpath(path, ROOT), open(path, encoding="utf-8").read()


def module_of(path):
    """'mesh' for src/trigrasp/mesh/..., None for anything else."""
    parts = path.split(os.sep)
    if parts[:2] == ["src", "trigrasp"] and len(parts) > 3 and parts[2] != "internal":
        return parts[2]
    return None


def test_no_unit_includes_another_modules_internal_headers():
    holes = []
    seen = 0
    for path, text in sources():
        for header in INCLUDE.findall(text):
            m = MODULE_INTERNAL.match(header)
            if not m:
                continue
            seen += 1
            if module_of(path) != m.group(1):
                holes.append("%s includes %s" % (path, header))
    assert seen > 0  # the modules do include their own internals: the pattern matches
    assert holes == []


def test_the_shared_internal_headers_name_their_module_and_include_no_internal_header():
    folder = os.path.join(ROOT, "src", "trigrasp", "internal")
    headers = sorted(n for n in os.listdir(folder) if n.endswith(".h"))
    assert headers
    for name in headers:
        text = open(os.path.join(folder, name), encoding="utf-8").read()
        prose = re.sub(r"\s*\n//\s*", " ", text)  # the comments' lines joined
        assert "A shared internal of the library" in prose, name
        assert not [h for h in INCLUDE.findall(text) if MODULE_INTERNAL.match(h)], name
