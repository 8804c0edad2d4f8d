"""A one-node Slurm cluster of Debian's packages, started and stopped by its process ids.

    with slurm_node.Cluster(folder) as env:   # env: os.environ with SLURM_CONF set
        subprocess.run(["sbatch", "--wait", ...], env=env)

munged (on a socket and key of its own), slurmctld and slurmd run with a minimal slurm.conf in
`folder`, on ports of their own (free ones, so that another cluster of this kind on the machine
does not meet this one), and are stopped by the process ids they wrote. Needs root (slurmd runs
jobs as their users) and the packages slurmd, slurmctld, slurm-client and munge.
"""

import os
import shutil
import signal
import socket
import subprocess
import time


def available():
    """"" when a cluster can be started here, else why not."""
    if os.geteuid() != 0:
        return "a Slurm node needs root"
    missing = [c for c in ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "sinfo")
               if shutil.which(c) is None]
    return "missing %s (Debian's slurmd slurmctld slurm-client munge)" % " ".join(missing) \
        if missing else ""


def free_ports(count):
    """`count` distinct TCP ports that were free a moment ago."""
    sockets = [socket.socket() for _ in range(count)]
    try:
        for s in sockets:
            s.bind(("", 0))
        return [s.getsockname()[1] for s in sockets]
    finally:
        for s in sockets:
            s.close()


def conf(folder, ports):
    host = socket.gethostname().split(".")[0]
    return "\n".join([
        "ClusterName=trigrasp", "SlurmctldHost=%s" % host, "SlurmUser=root",
        "SlurmdUser=root", "AuthType=auth/munge", "CredType=cred/munge",
        "AuthInfo=socket=%s/munge.socket" % folder,
        "SlurmctldPort=%d" % ports[0], "SlurmdPort=%d" % ports[1],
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
    raise RuntimeError("no pid file %s" % path)


def stop(pid):
    """SIGTERM to `pid`, then SIGKILL if it has not ended within 30 s."""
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


class Cluster:
    """The daemons run from __enter__ (which returns the environment of the client commands)
    until __exit__, which stops them by their pids."""

    def __init__(self, folder):
        self.folder = str(folder)
        self.pids = []

    def __enter__(self):
        folder = self.folder
        for sub in ("state", "spool"):
            os.makedirs(os.path.join(folder, sub), exist_ok=True)
        key = os.path.join(folder, "munge.key")
        subprocess.run(["mungekey", "--create", "--keyfile", key, "--force"], check=True,
                       capture_output=True)
        os.chmod(key, 0o600)
        with open(os.path.join(folder, "slurm.conf"), "w") as f:
            f.write(conf(folder, free_ports(2)))
        env = dict(os.environ, SLURM_CONF=os.path.join(folder, "slurm.conf"))
        env.pop("LD_PRELOAD", None)  # the daemons without the sanitizer runtimes of the caller
        try:
            subprocess.run(["munged", "--force", "--socket=%s/munge.socket" % folder,
                            "--key-file=%s" % key, "--pid-file=%s/munged.pid" % folder,
                            "--log-file=%s/munged.log" % folder,
                            "--seed-file=%s/munged.seed" % folder],
                           check=True, env=env, capture_output=True)
            self.pids.append(read_pid(os.path.join(folder, "munged.pid")))
            for daemon in ("slurmctld", "slurmd"):
                subprocess.run([daemon, "-f", env["SLURM_CONF"]], check=True, env=env,
                               capture_output=True)
                self.pids.append(read_pid(os.path.join(folder, daemon + ".pid")))
            deadline, state = time.time() + 60, ""
            while time.time() < deadline:
                state = subprocess.run(["sinfo", "-h", "-o", "%t"], env=env, capture_output=True,
                                       text=True).stdout.strip()
                if state == "idle":
                    break
                time.sleep(0.5)
            if state != "idle":
                raise RuntimeError("the Slurm node is %r, not idle, after 60 s" % state)
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return env

    def __exit__(self, *exc):
        for pid in reversed(self.pids):
            stop(pid)
        self.pids = []
        return False
