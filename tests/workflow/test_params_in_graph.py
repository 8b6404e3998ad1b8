"""The physics parameters are in the workflow's dependency graph: after the runs of a
profile have finished, editing a value in its run profile reruns exactly those runs (and
not the bed preparation); editing a key that cannot change a run's outputs, another
profile, or another backend's parameters reruns nothing; editing the preparation profile
re-prepares the beds and so reruns every run. YADE is a stand-in here (a script given as
IMMERSED_YADE: for prepare.py it copies synthetic beds, for avalanche.py it writes the
four raw files with status "done"), so that snakemake runs the jobs and records their
params as with the real backend."""
import os
import re
import shutil
import sys

import pytest

from wf_helpers import ROOT, config_of, job_counts, snakemake, write_synthetic_results

from immersed import wfutil

FAKE_YADE = r'''
import json, os, shutil, sys
out = sys.argv[sys.argv.index("--out") + 1]
os.makedirs(out, exist_ok=True)
if any(a.endswith("prepare.py") for a in sys.argv):
    stash = os.path.join(os.path.dirname(os.path.abspath(__file__)), "stash", "results", "smoke", "beds")
    for f in os.listdir(stash):
        shutil.copy(os.path.join(stash, f), os.path.join(out, f))
    sys.exit(0)
for f in ("grains.parquet", "contacts.parquet", "fluid_profiles.parquet"):
    open(os.path.join(out, f), "w").close()
with open(os.path.join(out, "run.json"), "w") as fh:
    json.dump({"status": "done"}, fh)
'''


@pytest.fixture
def tree(tmp_path):
    """A scratch checkout whose profiles are copies (edited by the tests); the Snakefile is
    copied so that workflow.basedir is the scratch checkout."""
    t = tmp_path / "wf"
    t.mkdir()
    shutil.copy(os.path.join(ROOT, "Snakefile"), t / "Snakefile")
    for name in ("workflow", "postproc", "cases"):
        os.symlink(os.path.join(ROOT, name), t / name)
    (t / "immersed").mkdir()
    for entry in os.listdir(os.path.join(ROOT, "immersed")):
        src = os.path.join(ROOT, "immersed", entry)
        if entry == "profiles":
            shutil.copytree(src, t / "immersed" / "profiles")
        elif entry != "__pycache__":
            os.symlink(src, t / "immersed" / entry)
    return t


def edit(path, key, value):
    s = path.read_text()
    s2, n = re.subn(rf"^{key}:[^#\n]*", f"{key}: {value}   ", s, count=1, flags=re.M)
    assert n == 1, f"{key} not in {path}"
    path.write_text(s2)


def test_a_physics_change_reruns_exactly_the_runs_it_affects(tree):
    config = config_of("smoke") | {"backends": ["yade"]}
    import yaml
    (tree / "config.yaml").write_text(yaml.safe_dump(config))
    write_synthetic_results(str(tree / "stash"), config)    # the beds the stand-in prepare.py copies
    runs = [f"{wfutil.run_dir('smoke', 'yade', n, t)}/run.json" for n, t in wfutil.grid(config)]
    assert len(runs) == 3
    (tree / "fake_yade.py").write_text(FAKE_YADE)
    env = {"IMMERSED_YADE": f"{sys.executable} {tree / 'fake_yade.py'}"}

    def planned():
        p = snakemake(str(tree), *runs, "-n", "--configfile", "config.yaml", env=env)
        return job_counts(p.stdout), p.stdout

    assert planned()[0] == {"prepare": 1, "run": 3}
    snakemake(str(tree), *runs, "-c1", "--configfile", "config.yaml", env=env)
    assert planned()[0] == {}                                # finished: nothing to do
    prof = tree / "immersed" / "profiles"

    edit(prof / "run" / "smoke.yaml", "progress_wall_s", 20)  # output-neutral keys
    edit(prof / "run" / "smoke.yaml", "threads", 2)
    edit(prof / "run" / "smoke.yaml", "checkpoint_every", 0.01)
    assert planned()[0] == {}
    edit(prof / "run" / "quick.yaml", "eta", 0.02)            # another profile
    edit(prof / "openfoam" / "smoke.yaml", "tile", 2)         # another backend's parameters
    assert planned()[0] == {}

    edit(prof / "run" / "smoke.yaml", "eta", 0.02)            # physics of these runs
    counts, text = planned()
    assert counts == {"run": 3}, text[-3000:]
    assert "Params have changed" in text or "params" in text.lower()
    edit(prof / "run" / "smoke.yaml", "eta", 0.025)           # back to the value they ran with
    assert planned()[0] == {}

    edit(prof / "prepare" / "smoke.yaml", "mu_s", 0.3)        # the beds' preparation
    assert planned()[0] == {"prepare": 1, "run": 3}
