"""The README's examples run as written.

Every fenced block of README.md that follows a line `<!-- runnable -->` is extracted and run, in
the README's order, in one temporary folder that holds links to the checkout's `datasets/`: shell
blocks with bash (-e, -u, pipefail), Python blocks with this interpreter. `trigrasp` is the command
under test (TRIGRASP_CLI) and comes first on PATH, and the module under test is on PYTHONPATH, as
the README's set-up puts them. A block that fails fails the test with its text and its output, so
a README command that stops working fails CI.
"""

import os
import re
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
README = os.path.join(ROOT, "README.md")
MARKER = "<!-- runnable -->"
FENCE = re.compile(r"^```(\w+)\s*$")


def runnable_blocks(text):
    """[(language, code, line)] of the blocks that follow the marker; the marker must be followed
    by a fence at once, and the fence must be closed."""
    lines = text.split("\n")
    blocks = []
    i = 0
    while i < len(lines):
        if lines[i].strip() != MARKER:
            i += 1
            continue
        fence = FENCE.match(lines[i + 1]) if i + 1 < len(lines) else None
        assert fence, "README.md line %d: %s is not followed by a fenced block" % (i + 1, MARKER)
        language = fence.group(1)
        body = []
        j = i + 2
        while j < len(lines) and lines[j].strip() != "```":
            body.append(lines[j])
            j += 1
        assert j < len(lines), "README.md line %d: the block is not closed" % (i + 2)
        blocks.append((language, "\n".join(body) + "\n", i + 2))
        i = j + 1
    return blocks


def test_the_marker_finds_blocks_and_refuses_a_dangling_one():
    text = "a\n<!-- runnable -->\n```sh\necho hi\n```\nb\n```sh\nnot marked\n```\n"
    assert runnable_blocks(text) == [("sh", "echo hi\n", 3)]
    with pytest.raises(AssertionError):
        runnable_blocks("<!-- runnable -->\ntext\n")
    with pytest.raises(AssertionError):
        runnable_blocks("<!-- runnable -->\n```sh\nopen\n")


BUILD = os.path.abspath(os.environ.get("TRIGRASP_BUILD_DIR", os.path.join(ROOT, "build")))
CLI = os.path.abspath(os.environ.get("TRIGRASP_CLI", os.path.join(BUILD, "bin", "trigrasp")))


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A folder that looks like the checkout to the README: datasets/ and build/ (the build under
    test) are links."""
    d = tmp_path_factory.mktemp("readme")
    os.symlink(os.path.join(ROOT, "datasets"), os.path.join(d, "datasets"))
    os.symlink(BUILD, os.path.join(d, "build"))
    return str(d)


def sanitized():
    cache = os.path.join(BUILD, "CMakeCache.txt")
    return os.path.isfile(cache) and re.search(r"^TRIGRASP_SANITIZE:BOOL=ON$",
                                               open(cache).read(), re.M) is not None


def environment():
    env = dict(os.environ)
    # `python3` is the interpreter the module was built for (Debian's, as on the README's fresh
    # machine; another python3 may come first on this PATH).
    env["PATH"] = os.pathsep.join([os.path.dirname(CLI), os.path.dirname(sys.executable),
                                   env.get("PATH", "")])
    env["PYTHONPATH"] = os.path.join(BUILD, "python") + os.pathsep + env.get("PYTHONPATH", "")
    if sanitized():
        # A program linked against the sanitizer build's static library needs the sanitizer
        # runtimes at link time (CMake takes LDFLAGS as a new project's linker flags), and its
        # own code compiled with ASan too: Eigen allocates by hand, and frees accordingly, when
        # __SANITIZE_ADDRESS__ is defined, so an Eigen matrix made in the library and freed in an
        # uninstrumented program is a bad free (CMake takes CXXFLAGS as its compiler flags).
        env["LDFLAGS"] = "-fsanitize=address,undefined"
        env["CXXFLAGS"] = "-fsanitize=address,undefined"
    return env


BLOCKS = runnable_blocks(open(README, encoding="utf-8").read())


def test_the_readme_has_runnable_examples():
    languages = {language for language, _, _ in BLOCKS}
    assert {"sh", "python"} <= languages, languages


@pytest.mark.parametrize("block", BLOCKS, ids=lambda b: "line%d-%s" % (b[2], b[0]))
def test_readme_block_runs(workdir, block):
    language, code, line = block
    if language in ("sh", "bash", "shell"):
        command = ["bash", "-euo", "pipefail", "-c", code]
    elif language == "python":
        command = [sys.executable, "-c", code]
    else:
        pytest.fail("README.md line %d: a runnable block must be sh or python, not %s"
                    % (line, language))
    run = subprocess.run(command, cwd=workdir, env=environment(), capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, ("README.md line %d exited %d:\n%s\n--- stdout\n%s\n--- stderr\n%s"
                                 % (line, run.returncode, code, run.stdout[-4000:],
                                    run.stderr[-4000:]))
