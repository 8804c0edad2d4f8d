"""analysis/pipeline.py prefetch(): the missing episodes cut into pieces, run two at a time, and
merged into each setting's results file. The merged file must hold what one run of the whole
command writes (every record the same apart from its time), and a piece file left by an
interrupted run must be merged, never lost or duplicated."""

import argparse
import json
import os
import sys

import pytest

from conftest import MESHES, ROOT, cli_path

sys.path.insert(0, os.path.join(ROOT, "analysis"))
import pipeline  # noqa: E402


def plan_command(args, settings, count, out):
    return [cli_path(), "plan", os.path.join(MESHES, settings["object"] + ".off"), "--K", "20",
            "--restarts", "3", "--mu", "1", "--seed", str(settings["first_seed"]),
            "--episodes", str(count), "--threads", str(args.threads), "--out", out]


def run_args(tmp_path, threads):
    return argparse.Namespace(root=ROOT, results_dir=str(tmp_path), threads=threads,
                              trigrasp=cli_path())


def without_time(records):
    return [{k: v for k, v in r.items() if k != "seconds"} for r in records]


def test_pieces_cover_the_missing_seeds_largest_first_down_to_one():
    missing = list(range(1, 101)) + [150, 151, 153]
    pieces = pipeline.pieces_of(missing, 2)
    covered = [seed for first, count in pieces for seed in range(first, first + count)]
    assert sorted(covered) == missing and len(covered) == len(set(covered))
    first_run = [count for first, count in pieces if first <= 100]
    assert first_run[0] == 34  # a third of 100, rounded up
    assert all(a >= b for a, b in zip(first_run, first_run[1:])) and first_run[-1] == 1
    assert (150, 1) in pieces and (151, 1) in pieces and (153, 1) in pieces
    assert pipeline.pieces_of([], 2) == []


def test_merge_keeps_the_lines_in_seed_order_and_replaces_only_failures(tmp_path):
    path = tmp_path / "cube-key.jsonl"
    line = {s: json.dumps({"seed": s, "q": s / 10}) + "\n" for s in range(1, 6)}
    path.write_text(line[1] + json.dumps({"seed": 3, "error": "x"}) + "\n" + line[2])
    (tmp_path / "cube-key.part3.jsonl").write_text(line[3] + line[4] + '{"seed": 5, "q"')
    (tmp_path / "cube-key.part1.jsonl").write_text(json.dumps({"seed": 1, "q": -1}) + "\n")
    (tmp_path / "cube-other.part9.jsonl").write_text(line[5])
    pipeline.merge_pieces(str(path))
    # Seed 1 was finished and stays; seed 3's failure is replaced; the torn line is dropped.
    assert path.read_text() == line[1] + line[2] + line[3] + line[4]
    assert sorted(os.listdir(tmp_path)) == ["cube-key.jsonl", "cube-other.part9.jsonl"]


@pytest.mark.parametrize("cached", [[], [2, 3, 9]])
def test_prefetched_pieces_are_the_episodes_of_one_run(tmp_path, cached):
    settings = {"object": "cube", "first_seed": 1, "case": "prefetch test"}
    count = 12
    whole = pipeline.episodes(run_args(tmp_path / "one", 1), "plan", settings, count,
                              command=plan_command)
    args = run_args(tmp_path / "two", 2)
    folder = tmp_path / "two" / "plan"
    folder.mkdir(parents=True)
    stem = "cube-" + pipeline.settings_key(settings)
    lines = pipeline.record_lines(str(tmp_path / "one" / "plan" / (stem + ".jsonl")))
    # Episodes already in the cache, one of them in a piece an interrupted run left behind.
    (folder / (stem + ".jsonl")).write_text("".join(lines[s][0] for s in cached[:2]))
    if cached:
        (folder / (stem + ".part9.jsonl")).write_text(lines[9][0])
    job = {"experiment": "plan", "settings": settings, "count": count, "command": plan_command}
    pipeline.prefetch(args, [job])
    assert pipeline.piece_paths(str(folder / (stem + ".jsonl"))) == []
    merged = pipeline.read_records(str(folder / (stem + ".jsonl")))
    assert sorted(merged) == list(range(1, count + 1))
    assert without_time(merged[s] for s in sorted(merged)) == without_time(whole)
    # episodes() finds every one of them and runs nothing more.
    assert pipeline.PREFETCHED.pop(str(folder / (stem + ".jsonl"))) == count - len(cached)
    again = pipeline.episodes(args, "plan", settings, count, command=plan_command)
    assert without_time(again) == without_time(whole)
