"""`trigrasp label` on a real Slurm cluster: one node, started and stopped by this test.

The test starts munged (on a socket and key of its own), slurmctld and slurmd from Debian's
packages with a minimal slurm.conf in a temporary folder, submits datasets/label.sbatch as an
array of 3 tasks over the five paper meshes (`sbatch --wait`), merges the shards, compares the
labels with a one-machine run, and stops the three daemons by the process ids they wrote. It
needs root (slurmd runs jobs as their users), which ./reproduce test has in CI.
"""
import json
import os
import shutil
import signal
import socket
import subprocess
import time

import pytest

from conftest import mesh_path
from test_label import OBJECTS, datasets_of, index_lines, label, without_timing

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("TRIGRASP_CLI", "build/bin/trigrasp")

pytestmark = pytest.mark.skipif(os.geteuid() != 0, reason="a Slurm node needs root")


def conf(folder):
    host = socket.gethostname().split(".")[0]
    return "\n".join([
        "ClusterName=trigrasp-test", "SlurmctldHost=%s" % host, "SlurmUser=root",
        "SlurmdUser=root", "AuthType=auth/munge", "CredType=cred/munge",
        "AuthInfo=socket=%s/munge.socket" % folder,
        "StateSaveLocation=%s/state" % folder, "SlurmdSpoolDir=%s/spool" % folder,
        "SlurmctldPidFile=%s/slurmctld.pid" % folder, "SlurmdPidFile=%s/slurmd.pid" % folder,
        "SlurmctldLogFile=%s/slurmctld.log" % folder, "SlurmdLogFile=%s/slurmd.log" % folder,
        "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none",
        "SchedulerType=sched/backfill", "SelectType=select/cons_tres",
        "SelectTypeParameters=CR_Core", "ReturnToService=2",
        "NodeName=%s CPUs=%d State=UNKNOWN" % (host, os.cpu_count() or 1),
        "PartitionName=debug Nodes=%s Default=YES MaxTime=INFINITE State=UP" % host, ""])


def read_pid(path, timeout=30):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if os.path.isfile(path) and open(path).read().strip():
            return int(open(path).read().strip())
        time.sleep(0.1)
    raise AssertionError("no pid file %s" % path)


def stop(pid):
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    deadline = time.time() + 30
    while time.time() < deadline:
        try:
            os.kill(pid, 0)
            with open("/proc/%d/stat" % pid) as stat:
                if stat.read().split()[2] == "Z":  # ended; its parent has not reaped it
                    return
        except (ProcessLookupError, FileNotFoundError):
            return
        time.sleep(0.1)
    os.kill(pid, signal.SIGKILL)


@pytest.fixture
def cluster(tmp_path):
    """A one-node Slurm: the environment its client commands need; the daemons stopped after."""
    folder = tmp_path / "slurm"
    for sub in ("state", "spool"):
        (folder / sub).mkdir(parents=True)
    key = folder / "munge.key"
    subprocess.run(["mungekey", "--create", "--keyfile", str(key), "--force"], check=True,
                   capture_output=True)
    key.chmod(0o600)
    (folder / "slurm.conf").write_text(conf(folder))
    env = dict(os.environ, SLURM_CONF=str(folder / "slurm.conf"))
    env.pop("LD_PRELOAD", None)  # the daemons without the sanitizer runtimes of the interpreter
    pids = []
    try:
        subprocess.run(["munged", "--force", "--socket=%s/munge.socket" % folder,
                        "--key-file=%s" % key, "--pid-file=%s/munged.pid" % folder,
                        "--log-file=%s/munged.log" % folder, "--seed-file=%s/munged.seed" % folder],
                       check=True, env=env, capture_output=True)
        pids.append(read_pid(folder / "munged.pid"))
        subprocess.run(["slurmctld", "-f", str(folder / "slurm.conf")], check=True, env=env,
                       capture_output=True)
        pids.append(read_pid(folder / "slurmctld.pid"))
        subprocess.run(["slurmd", "-f", str(folder / "slurm.conf")], check=True, env=env,
                       capture_output=True)
        pids.append(read_pid(folder / "slurmd.pid"))
        deadline = time.time() + 60
        while time.time() < deadline:
            state = subprocess.run(["sinfo", "-h", "-o", "%t"], env=env, capture_output=True,
                                   text=True).stdout.strip()
            if state == "idle":
                break
            time.sleep(0.5)
        assert state == "idle", (state, (folder / "slurmctld.log").read_text()[-2000:])
        yield env
    finally:
        for pid in reversed(pids):
            stop(pid)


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
