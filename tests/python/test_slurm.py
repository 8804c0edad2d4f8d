"""`trigrasp label` on a real Slurm cluster: one node, started and stopped by this test.

The test starts munged (on a socket and key of its own), slurmctld and slurmd from Debian's
packages with a minimal slurm.conf in a temporary folder, on ports of their own
(analysis/slurm_node.py), submits datasets/label.sbatch as an array of 3 tasks over the five
paper meshes (`sbatch --wait`), merges the shards, compares the labels with a one-machine run,
and stops the three daemons by the process ids they wrote. It needs root (slurmd runs jobs as
their users), which ./reproduce test has in CI.
"""
import os
import shutil
import subprocess
import sys

import pytest

from conftest import mesh_path
from test_label import OBJECTS, datasets_of, index_lines, label, without_timing

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.append(os.path.join(ROOT, "analysis"))
import slurm_node  # noqa: E402

CLI = os.environ.get("TRIGRASP_CLI", "build/bin/trigrasp")

pytestmark = pytest.mark.skipif(os.geteuid() != 0, reason="a Slurm node needs root")


@pytest.fixture
def cluster(tmp_path):
    """A one-node Slurm (analysis/slurm_node.py): the environment its client commands need; the
    daemons stopped by their pids after."""
    with slurm_node.Cluster(tmp_path / "slurm") as env:
        yield env


def test_a_slurm_array_labels_as_one_machine_does(cluster, tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    for name in OBJECTS:
        shutil.copy(mesh_path(name), data / (name + ".off"))
    options = ["--grasps", "2", "--K", "20", "--restarts", "2"]
    out = tmp_path / "cluster"
    env = dict(cluster, TRIGRASP=os.path.abspath(CLI))
    done = subprocess.run(["sbatch", "--wait", "--array=0-2", "--output=%s/task-%%a.log" % tmp_path,
                           os.path.join(ROOT, "datasets", "label.sbatch"), str(data), str(out),
                           *options], env=env, capture_output=True, text=True, timeout=600)
    logs = "".join(p.read_text() for p in sorted(tmp_path.glob("task-*.log")))
    assert done.returncode == 0, done.stderr + logs
    assert sorted(p.name for p in (out / "shards").iterdir()) == sorted(
        ["index-%d-of-3.jsonl" % k for k in (1, 2, 3)] + ["run-%d-of-3.json" % k for k in (1, 2, 3)])
    label("--merge", out)
    alone = tmp_path / "alone"
    label(data, "--out", alone, *options)
    assert [without_timing(l) for l in index_lines(out)] == \
        [without_timing(l) for l in index_lines(alone)]
    for p in (alone / "objects").iterdir():
        assert datasets_of(out / "objects" / p.name) == datasets_of(p), p.name


def test_the_job_script_finds_the_checkouts_trigrasp_without_path(cluster, tmp_path):
    """As the README submits it, from a checkout whose build/bin is not on PATH: Slurm runs a copy
    of the script, which finds build/bin/trigrasp beside the script the job was submitted with."""
    checkout = tmp_path / "checkout"
    (checkout / "datasets").mkdir(parents=True)
    (checkout / "build").mkdir()
    shutil.copy(os.path.join(ROOT, "datasets", "label.sbatch"), checkout / "datasets")
    os.symlink(os.path.dirname(os.path.abspath(CLI)), checkout / "build" / "bin")
    data = tmp_path / "data"
    data.mkdir()
    shutil.copy(mesh_path("cube"), data / "cube.off")
    env = dict(cluster)
    env.pop("TRIGRASP", None)
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep)
                                  if not os.path.exists(os.path.join(p, "trigrasp")))
    out = tmp_path / "labels"
    done = subprocess.run(["sbatch", "--wait", "--array=0-1", "--output=%s/task-%%a.log" % tmp_path,
                           "datasets/label.sbatch", str(data), str(out), "--grasps", "1",
                           "--K", "10", "--restarts", "1"], cwd=checkout, env=env,
                          capture_output=True, text=True, timeout=600)
    logs = "".join(p.read_text() for p in sorted(tmp_path.glob("task-*.log")))
    assert done.returncode == 0, done.stderr + logs
    label("--merge", out)
    assert [l["status"] for l in index_lines(out)] == ["labelled"]
