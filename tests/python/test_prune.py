"""analysis/prune.py (`./reproduce prune`): the results cache's entries of other builds go, the
current build's entries, entries without a code version and files without settings stay."""

import hashlib
import json
import os
import subprocess
import sys

from conftest import ROOT

PRUNE = os.path.join(ROOT, "analysis", "prune.py")


def entry(folder, stem, code, *suffixes):
    """A cache entry: STEM.settings.json (code omitted when None) and a file per suffix."""
    folder.mkdir(parents=True, exist_ok=True)
    settings = {"command": "plan", "object": "cube"}
    if code is not None:
        settings["code"] = code
    (folder / (stem + ".settings.json")).write_text(json.dumps(settings))
    for suffix in suffixes:
        (folder / (stem + suffix)).write_text("x" * 1000)


def prune(binary, results, *extra):
    return subprocess.run([sys.executable, PRUNE, "--root", ROOT, "--trigrasp", str(binary),
                           "--results-dir", str(results), *extra],
                          capture_output=True, text=True)


def test_removes_the_entries_of_other_builds_only(tmp_path):
    binary = tmp_path / "trigrasp"
    binary.write_bytes(b"this build")
    code = hashlib.sha256(b"this build").hexdigest()[:16]
    results = tmp_path / "results"
    entry(results / "plan", "cube-current", code, ".jsonl")
    entry(results / "plan", "cube-old", "0123456789abcdef", ".jsonl", ".jsonl.lock")
    entry(results / "fig6b", "old", "fedcba9876543210", ".json")
    entry(results / "scaling" / "deep", "old", "fedcba9876543210", ".jsonl")
    entry(results / "sample", "no-code", None, ".jsonl")
    (results / "fig6").mkdir()
    (results / "fig6" / "fig6-seed70.json").write_text("{}")
    (results / "timings.json").write_text("{}")
    (results / "plan" / "broken.settings.json").write_text("{not json")
    before = sorted(p.relative_to(results).as_posix() for p in results.rglob("*") if p.is_file())

    dry = prune(binary, results, "--dry-run")
    assert dry.returncode == 0, dry.stderr
    assert "would remove 3 entries, 0.0 MB" in dry.stdout
    after_dry = sorted(p.relative_to(results).as_posix() for p in results.rglob("*") if p.is_file())
    assert after_dry == before

    done = prune(binary, results)
    assert done.returncode == 0, done.stderr
    assert "[prune] plan: removed 1 entry of other builds, 0.0 MB" in done.stdout
    assert "[prune] scaling/deep: removed 1 entry" in done.stdout
    assert "[prune] removed 3 entries" in done.stdout and "(kept: code %s)" % code in done.stdout
    left = sorted(p.relative_to(results).as_posix() for p in results.rglob("*") if p.is_file())
    assert left == ["fig6/fig6-seed70.json", "plan/broken.settings.json",
                    "plan/cube-current.jsonl", "plan/cube-current.settings.json",
                    "sample/no-code.jsonl", "sample/no-code.settings.json", "timings.json"]

    again = prune(binary, results)
    assert again.returncode == 0 and "removed 0 entries" in again.stdout


def test_a_missing_cache_or_binary_is_one_line_and_exit_2(tmp_path):
    binary = tmp_path / "trigrasp"
    binary.write_bytes(b"b")
    missing = prune(binary, tmp_path / "nowhere")
    assert missing.returncode == 2
    assert missing.stderr.strip() == "trigrasp: error: prune: %s is not a folder" % (
        tmp_path / "nowhere")
    (tmp_path / "results").mkdir()
    no_binary = prune(tmp_path / "absent", tmp_path / "results")
    assert no_binary.returncode == 2
    assert no_binary.stderr.strip().startswith("trigrasp: error: prune: ")
    assert len(no_binary.stderr.strip().splitlines()) == 1
