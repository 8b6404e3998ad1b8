"""A single-node SLURM cluster on localhost for the tests (imported as slurm_cluster):
slurmctld and slurmd of Debian's slurm-wlm, run as root (as in the project runtime) with
auth/slurm (a shared key file, no munge) and no accounting database. State, spool and logs
go to a scratch folder; slurm.conf and the key go to /etc/slurm, SLURM's default place, since
the job steps' srun is started without SLURM_CONF (snakemake-executor-plugin-slurm-jobstep
drops SLURM_* variables). containers/run makes /etc/slurm a private tmpfs for each call, so
nothing is left behind; where /etc/slurm already holds a slurm.conf (a real cluster's), the
cluster is not started. Jobs run on this machine, in this environment.

    with slurm_cluster.local_cluster(tmp_path / "slurm", cpus=2) as env:
        subprocess.run(["sbatch", ...], env=env)      # env: os.environ + SLURM_CONF

Completed jobs stay visible to squeue (MinJobAge) so that a status query by squeue
(snakemake-executor-plugin-slurm's --slurm-status-command squeue) sees how they ended.
"""
import contextlib
import os
import shutil
import signal
import socket
import subprocess
import time

DAEMONS = ("slurmctld", "slurmd", "sbatch", "srun", "squeue", "sinfo", "scancel")
CONF_DIR = "/etc/slurm"


def available(conf_dir: str = CONF_DIR) -> str | None:
    """None when a local cluster can start here, else why not."""
    for c in DAEMONS:
        if shutil.which(c) is None:
            return f"{c} is not installed"
    if os.path.exists(os.path.join(conf_dir, "slurm.conf")):
        return f"{conf_dir}/slurm.conf exists (a real cluster's configuration): not overwritten"
    if not os.access(conf_dir if os.path.isdir(conf_dir) else os.path.dirname(conf_dir), os.W_OK):
        return f"{conf_dir} is not writable (containers/run makes it a private tmpfs)"
    try:
        devices = [l.split(":")[0].strip() for l in open("/proc/net/dev").read().splitlines()[2:]]
    except OSError:
        devices = []
    if devices == ["lo"]:
        # glibc's AI_ADDRCONFIG ignores the loopback: slurmctld and slurmd find no address to listen on
        return ("this network namespace has only a loopback device, where the SLURM daemons cannot listen: "
                "run with IMMERSED_NETWORK=1 containers/run ...")
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def write_config(folder, cpus: int, mem_mb: int = 8000, conf_dir: str = CONF_DIR) -> str:
    """slurm.conf and the auth key in conf_dir, state/spool/log under folder; returns the
    slurm.conf path."""
    folder = os.path.abspath(folder)
    os.makedirs(conf_dir, exist_ok=True)
    for sub in ("state", "spool", "log"):
        os.makedirs(os.path.join(folder, sub), exist_ok=True)
    host = socket.gethostname().split(".")[0]
    conf = f"""ClusterName=immersedtest
SlurmctldHost={host}(127.0.0.1)
SlurmUser=root
AuthType=auth/slurm
CredType=cred/slurm
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
StateSaveLocation={folder}/state
SlurmdSpoolDir={folder}/spool
SlurmctldPidFile={folder}/slurmctld.pid
SlurmdPidFile={folder}/slurmd.pid
SlurmctldLogFile={folder}/log/slurmctld.log
SlurmdLogFile={folder}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MinJobAge=86400
NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={mem_mb} State=UNKNOWN
PartitionName=local Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""
    path = os.path.join(conf_dir, "slurm.conf")
    with open(path, "w") as fh:
        fh.write(conf)
    key = os.path.join(conf_dir, "slurm.key")
    with open(key, "wb") as fh:
        fh.write(os.urandom(1024))
    os.chmod(key, 0o600)
    return path


def _pid(folder, name):
    try:
        with open(os.path.join(folder, f"{name}.pid")) as fh:
            return int(fh.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def _log_tail(folder, name, n=20):
    try:
        with open(os.path.join(folder, "log", f"{name}.log")) as fh:
            return "".join(fh.readlines()[-n:])
    except OSError:
        return "(no log)"


@contextlib.contextmanager
def local_cluster(folder, cpus: int = 2, mem_mb: int = 8000, timeout_s: float = 60.0, conf_dir: str = CONF_DIR):
    """Start slurmctld + slurmd (see the module docstring), wait until the node is idle, yield
    the environment to run SLURM commands with, then cancel what is left, stop both daemons
    and remove the configuration from conf_dir."""
    why = available(conf_dir)
    if why:
        raise RuntimeError(f"cannot start a local SLURM: {why}")
    folder = os.path.abspath(folder)
    conf = write_config(folder, cpus, mem_mb, conf_dir)
    env = dict(os.environ, SLURM_CONF=conf)
    try:
        for d in ("slurmctld", "slurmd"):
            subprocess.run([d, "-f", conf], env=env, check=True, capture_output=True, text=True, timeout=30)
        t0 = time.time()
        while True:
            p = subprocess.run(["sinfo", "-h", "-o", "%T"], env=env, capture_output=True, text=True, timeout=30)
            if p.returncode == 0 and p.stdout.strip() in ("idle", "mixed", "allocated"):
                break
            if time.time() - t0 > timeout_s:
                raise RuntimeError(f"the local SLURM node did not come up in {timeout_s:g} s (sinfo: "
                                   f"{p.stdout.strip() or p.stderr.strip()});\nslurmctld:\n"
                                   f"{_log_tail(folder, 'slurmctld')}\nslurmd:\n{_log_tail(folder, 'slurmd')}")
            time.sleep(0.5)
        yield env
    finally:
        subprocess.run(["scancel", "--full", "--user", str(os.getuid())], env=env, capture_output=True, timeout=30)
        for d in ("slurmd", "slurmctld"):
            pid = _pid(folder, d)
            if pid is None:
                continue
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGTERM)
            for _ in range(100):
                try:
                    os.kill(pid, 0)
                except ProcessLookupError:
                    break
                time.sleep(0.1)
        for f in ("slurm.conf", "slurm.key"):
            with contextlib.suppress(OSError):
                os.remove(os.path.join(conf_dir, f))
