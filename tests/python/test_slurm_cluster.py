# SPDX-License-Identifier: GPL-2.0-only
"""The cluster path on a real Slurm (issue 16, item 10): this test starts a single-node Slurm of its
own (munged, slurmctld, slurmd; a generated slurm.conf in a temporary folder: one node of 2 CPUs,
select/cons_tres, its own ports), submits bench/cluster/study.slurm with `sbatch --wait` for a tiny
study (50 beads, 1 sample of A, pmax 1e5, short stages), and checks that it completes with 1 rank and
with 2 ranks per sample, through `srun --mpi=pmix` and through mpirun inside the allocation, that
RANKS above the allocation's tasks still runs one sample at a time, and that a plain srun (Debian's
Open MPI has no Slurm PMI) fails with the launcher's own words in the message.

Opt-in, since it starts daemons as root and takes a few minutes: ISOPACK_SLURM_TEST=1 (doc/testing.md,
"The cluster path on Slurm"). Skipped, saying why, without it, without the Debian packages
slurmctld, slurmd, slurm-client and munge, when not root, or without ISOPACK_LMP."""
import os
import re
import shutil
import signal
import socket
import subprocess
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join("bench", "cluster", "study.slurm")
PROGRAMS = ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "srun", "sinfo")
# A tiny study whose stages are short: the test is of the launch path, not of the physics
STUDY = ["--n", "50", "--samples", "1", "--series", "A", "--pmax", "1e5",
         "--var", "phi_gas", "0.3", "--var", "imax_gas", "5e-2", "--var", "imax", "1e-2", "--var", "maxsteps", "100000",
         "--var", "dtfrac", "0.1", "--var", "tol_force", "1e-3", "--var", "tol_stress", "1e-3",
         "--var", "tol_energy", "1e-6"]


def program(name):
    return shutil.which(name) or shutil.which(name, path="/usr/sbin:/sbin:/usr/bin")


def why_skipped():
    if os.environ.get("ISOPACK_SLURM_TEST") != "1":
        return ("the real-Slurm test is opt-in (it starts munged, slurmctld and slurmd as root, a few minutes): "
                "ISOPACK_SLURM_TEST=1 /usr/bin/python3 -m pytest tests/python/test_slurm_cluster.py, after "
                "eval \"$(./isopack env)\" (doc/testing.md, 'The cluster path on Slurm')")
    missing = [name for name in PROGRAMS if not program(name)]
    if missing:
        return (f"Slurm packages absent ({', '.join(missing)} not found): "
                "apt-get install slurmctld slurmd slurm-client munge")
    if os.geteuid() != 0:
        return "the test's own Slurm runs its daemons as root: run it as root"
    if not os.environ.get("ISOPACK_LMP"):
        return "ISOPACK_LMP is not set: eval \"$(./isopack env)\" first"
    return None


pytestmark = pytest.mark.skipif(why_skipped() is not None, reason=why_skipped() or "")


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


SLURM_CONF = """ClusterName=isopacktest
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={dir}/munge.socket
CredType=cred/munge
StateSaveLocation={dir}/state
SlurmdSpoolDir={dir}/spool
SlurmctldPidFile={dir}/slurmctld.pid
SlurmdPidFile={dir}/slurmd.pid
SlurmctldLogFile={dir}/slurmctld.log
SlurmdLogFile={dir}/slurmd.log
SlurmdParameters=config_overrides
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName={host} NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""


class Slurm:
    """A single-node Slurm in `folder`; stopped (its daemons, by their process) by stop()."""

    def __init__(self, folder):
        self.dir = folder
        os.chmod(folder, 0o755)    # munged wants its socket's folder searchable by all
        for sub in ("state", "spool"):
            os.makedirs(os.path.join(folder, sub))
        self.host = socket.gethostname().split(".")[0]
        self.conf = os.path.join(folder, "slurm.conf")
        with open(self.conf, "w") as handle:
            handle.write(SLURM_CONF.format(host=self.host, dir=folder, ctld_port=free_port(), d_port=free_port()))
        self.env = dict(os.environ, SLURM_CONF=self.conf)
        self.daemons = []
        subprocess.run([program("mungekey"), "-c", "-k", os.path.join(folder, "munge.key")], check=True,
                       capture_output=True)
        self.start("munged", "-F", "-f", f"--socket={folder}/munge.socket", f"--key-file={folder}/munge.key",
                   f"--log-file={folder}/munged.log", f"--pid-file={folder}/munged.pid",
                   f"--seed-file={folder}/munged.seed")
        self.wait_for(lambda: os.path.exists(os.path.join(folder, "munge.socket")), "munged's socket")
        self.start("slurmctld", "-D", "-f", self.conf)
        self.start("slurmd", "-D", "-f", self.conf)
        self.wait_for(self.idle, "the node to be idle (sinfo)")

    def start(self, name, *args):
        log = open(os.path.join(self.dir, name + ".out"), "w")
        self.daemons.append(subprocess.Popen([program(name), *args], stdout=log, stderr=subprocess.STDOUT,
                                             env=self.env, cwd=self.dir))
        log.close()

    def idle(self):
        state = subprocess.run([program("sinfo"), "-h", "-o", "%T"], env=self.env, capture_output=True, text=True)
        return state.stdout.strip() == "idle"

    def wait_for(self, ready, what, timeout=60):
        deadline = time.time() + timeout
        while time.time() < deadline:
            for daemon in self.daemons:
                if daemon.poll() is not None:
                    raise RuntimeError(f"{daemon.args[0]} stopped: {self.logs()}")
            if ready():
                return
            time.sleep(0.5)
        raise RuntimeError(f"no {what} after {timeout} s: {self.logs()}")

    def logs(self):
        text = []
        for name in ("munged.out", "slurmctld.out", "slurmd.out", "slurmctld.log", "slurmd.log"):
            path = os.path.join(self.dir, name)
            if os.path.exists(path):
                with open(path) as handle:
                    text.append(f"--- {name}\n" + "".join(handle.readlines()[-15:]))
        return "\n".join(text)

    def stop(self):
        for daemon in reversed(self.daemons):
            if daemon.poll() is None:
                daemon.send_signal(signal.SIGTERM)
                try:
                    daemon.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    daemon.kill()
                    daemon.wait()

    def sbatch(self, arguments, ntasks=2, **environment):
        """sbatch --wait of study.slurm from the checkout; (exit status, the job's output)."""
        env = dict(self.env, **environment)
        command = [program("sbatch"), "--nodes=1", f"--ntasks={ntasks}", "--wait",
                   f"--output={self.dir}/job-%j.out", SCRIPT, *arguments]
        result = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=1200)
        job = re.search(r"Submitted batch job (\d+)", result.stdout)
        assert job, f"sbatch: {result.stdout}{result.stderr}\n{self.logs()}"
        with open(os.path.join(self.dir, f"job-{job[1]}.out")) as handle:
            return result.returncode, handle.read()


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    cluster = Slurm(str(tmp_path_factory.mktemp("slurm")))
    yield cluster
    cluster.stop()


def summary_rows(run_dir):
    with open(os.path.join(run_dir, "summary.tsv")) as handle:
        return handle.read().splitlines()[1:]


def assemble_log(run_dir):
    logs = [name for name in os.listdir(os.path.join(run_dir, "logs")) if name.startswith("A-1-assemble-")]
    with open(os.path.join(run_dir, "logs", sorted(logs)[-1])) as handle:
        return handle.read()


def test_one_rank_per_sample(slurm, tmp_path):
    status, output = slurm.sbatch(STUDY + ["--out", str(tmp_path)], RANKS="1")
    assert status == 0, output
    assert "A-1: finished" in output and "failed" not in output, output
    assert len(summary_rows(str(tmp_path))) == 5, output
    assert "on 1 procs" in assemble_log(str(tmp_path))


@pytest.mark.parametrize("launch, launcher", [("srun", "srun --mpi=pmix"), ("mpirun", "mpirun (the runner)")])
def test_two_ranks_per_sample(slurm, tmp_path, launch, launcher):
    status, output = slurm.sbatch(STUDY + ["--out", str(tmp_path)], RANKS="2", LAUNCH=launch)
    assert status == 0, output
    assert f"1 sample(s) at once on 2 ranks each, through {launcher}" in output, output
    assert "A-1: finished" in output and "failed" not in output, output
    assert len(summary_rows(str(tmp_path))) == 5, output
    assert "on 2 procs" in assemble_log(str(tmp_path)), "LAMMPS did not run on 2 ranks"


def test_more_ranks_than_tasks_runs_one_sample_on_the_tasks(slurm, tmp_path):
    status, output = slurm.sbatch(STUDY + ["--out", str(tmp_path), "--dry-run"], RANKS="4")
    assert status == 0, output
    assert "RANKS=4 ranks per sample, but this allocation has 2 tasks: each sample runs on 2 rank(s)" in output
    assert "1 sample(s) at once on 2 ranks each" in output, output


def test_a_plain_srun_fails_with_the_launchers_words(slurm, tmp_path):
    status, output = slurm.sbatch(STUDY + ["--out", str(tmp_path)], RANKS="2", MPI_LAUNCHER="srun --exclusive --ntasks")
    assert status != 0, output
    failure = [line for line in output.splitlines() if "A-1 failed" in line]
    assert failure, output
    assert "OMPI was not built with SLURM's PMI support" in failure[0], failure[0]
