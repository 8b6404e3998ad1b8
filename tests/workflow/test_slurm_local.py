"""The cluster path for real: a single-node SLURM on localhost (slurm_cluster.local_cluster:
slurmctld + slurmd of Debian's slurm-wlm, started and stopped here) runs the smoke config
through the project's SLURM profile without Apptainer (workflow/profiles/slurm-native),
snakemake-executor-plugin-slurm submitting every job with sbatch. Slow (~15-25 min on 2 cores):

    IMMERSED_NETWORK=1 containers/run python -m pytest -m slow tests/workflow/test_slurm_local.py

Checks: snakemake ends with 0; the report and every figure of the smoke config exist; every
job went through SLURM (the plugin names its jobs after the run's id: squeue lists them with
their end state) and none failed.
"""
import json
import os
import subprocess

import pytest

import slurm_cluster
import wf_helpers

pytestmark = pytest.mark.slow

PROFILE = os.path.join(wf_helpers.ROOT, "workflow", "profiles", "slurm-native")


def _tails(tree, n=15):
    """The last lines of every rule log and SLURM job log under the tree (for a failure message)."""
    out = []
    for sub in ("logs", "slurm-logs"):
        for d, _, files in os.walk(os.path.join(tree, sub)):
            for f in sorted(files):
                with open(os.path.join(d, f), errors="replace") as fh:
                    out.append(f"--- {os.path.relpath(os.path.join(d, f), tree)}:\n" + "".join(fh.readlines()[-n:]))
    return "\n" + "\n".join(out)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    why = slurm_cluster.available()
    if why:
        pytest.skip(f"no local SLURM: {why} (the project runtime has slurm-wlm: containers/run)")
    if os.getuid() != 0:
        pytest.skip("the local SLURM runs slurmd as root (the project runtime runs as root)")
    with slurm_cluster.local_cluster(tmp_path_factory.mktemp("slurm"), cpus=os.cpu_count() or 2) as env:   # the node
        yield env


def test_smoke_config_runs_through_the_slurm_profile(cluster, tmp_path):
    tree = wf_helpers.make_tree(tmp_path / "tree")
    p = wf_helpers.snakemake(
        tree, "--profile", PROFILE, "--configfile", "workflow/config/smoke.yaml",
        "--cores", str(os.cpu_count() or 2), "--slurm-no-account", "--slurm-status-command", "squeue",
        "--slurm-init-seconds-before-status-checks", "5", "--slurm-logdir", os.path.join(tree, "slurm-logs"),
        "--latency-wait", "5", env=cluster, check=False, timeout=3600)
    log = p.stdout[-4000:] + "\n" + p.stderr[-6000:] + _tails(tree)
    assert p.returncode == 0, log
    res = os.path.join(tree, "results", "smoke")
    assert os.path.exists(os.path.join(res, "report.md")), log
    figs = [json.load(open(os.path.join(res, "figures", f))) for f in os.listdir(os.path.join(res, "figures"))
            if f.endswith(".json")]
    cfg = wf_helpers.config_of("smoke")
    assert len(figs) >= 20 and all(f["status"] in ("ok", "placeholder") for f in figs), figs
    # every job was a SLURM job, and each one completed
    q = subprocess.run(["squeue", "--states=all", "--noheader", "--format=%i|%j|%T"], env=cluster,
                       capture_output=True, text=True, timeout=60, check=True)
    jobs = [ln.split("|") for ln in q.stdout.split("\n") if ln.strip()]
    states = [s for _, _, s in jobs]
    n_runs = sum(len(g["nu0"]) for g in cfg["grid"]) * len(cfg["backends"])
    # prepare, one job per run, and the analysis group (analyse_run, model_fit, figures, report) as one
    assert len(jobs) == 1 + n_runs + 1, q.stdout
    assert set(states) == {"COMPLETED"}, q.stdout
