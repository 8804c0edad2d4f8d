"""Removes the results cache's episodes of other builds of `trigrasp`.

    python3 analysis/prune.py --root ROOT --trigrasp build/bin/trigrasp [--results-dir DIR]
                              [--dry-run]

A cache entry is RESULTS/<experiment>/<stem>.settings.json with its episodes beside it
(<stem>.jsonl, or <stem>.json, and the <stem>.jsonl.lock of a run). Every key holds the code
version, the SHA-256 of the binary that ran the episodes (pipeline.py), so an entry of another
version is never served again; it only takes room, about a gigabyte per regeneration of every
target. This removes each entry whose settings name a code version other than the given
binary's. Entries whose settings name no code version, files without settings, and everything
outside RESULTS are left alone. Prints, per experiment, the entries removed (with --dry-run:
that would be) and the space freed, and the total. `./reproduce prune` runs it on results/.
"""

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import pipeline as pl  # noqa: E402

SETTINGS = ".settings.json"
# What an entry's episodes are stored as, beside its settings (the stem's suffixes), and the
# piece files of an interrupted pipeline.prefetch().
EPISODE_SUFFIXES = (".jsonl", ".json", ".jsonl.lock")


def stale_entries(results_dir, code):
    """(experiment, [paths of an entry]) for every entry of another code version, sorted."""
    entries = []
    for folder, _, files in sorted(os.walk(results_dir)):
        for name in sorted(files):
            if not name.endswith(SETTINGS):
                continue
            path = os.path.join(folder, name)
            try:
                with open(path) as handle:
                    settings = json.load(handle)
            except (OSError, ValueError):
                continue  # not a settings file this can read: left alone
            version = settings.get("code") if isinstance(settings, dict) else None
            if version is None or version == code:
                continue
            stem = path[:-len(SETTINGS)]
            paths = [path] + [stem + s for s in EPISODE_SUFFIXES if os.path.isfile(stem + s)]
            paths += pl.piece_paths(stem + ".jsonl")
            entries.append((os.path.relpath(folder, results_dir), paths))
    return entries


def megabytes(size):
    return "%.1f MB" % (size / 1e6)


def entries_text(count):
    return "%d %s" % (count, "entry" if count == 1 else "entries")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    common.add_repository_options(parser)
    parser.add_argument("--results-dir", default=None, help="the cache (default: ROOT/results)")
    parser.add_argument("--dry-run", action="store_true",
                        help="print what would be removed, remove nothing")
    args, unknown = parser.parse_known_args()  # ./reproduce passes the pipeline's options too
    common.resolve_repository(args)
    if unknown:
        pl.log("prune: ignoring options it does not take: %s" % " ".join(unknown))
    args.results_dir = os.path.abspath(args.results_dir or os.path.join(args.root, "results"))
    if not os.path.isdir(args.results_dir):
        common.fail("%s is not a folder" % args.results_dir)
    code = pl.trigrasp_version(args)
    verb = "would remove" if args.dry_run else "removed"
    per_experiment = {}
    for experiment, paths in stale_entries(args.results_dir, code):
        size = sum(os.path.getsize(p) for p in paths)
        if not args.dry_run:
            for p in paths:
                os.remove(p)
        count, total = per_experiment.get(experiment, (0, 0))
        per_experiment[experiment] = (count + 1, total + size)
    for experiment, (count, size) in sorted(per_experiment.items()):
        print("[prune] %s: %s %s of other builds, %s"
              % (experiment, verb, entries_text(count), megabytes(size)))
    entries = sum(c for c, _ in per_experiment.values())
    freed = sum(s for _, s in per_experiment.values())
    print("[prune] %s %s, %s, from %s (kept: code %s)"
          % (verb, entries_text(entries), megabytes(freed), args.results_dir, code))


if __name__ == "__main__":
    try:
        main()
    except common.PipelineError as error:
        print("trigrasp: error: prune: %s" % error, file=sys.stderr)
        sys.exit(2)
