"""Dry runs: the full paper grid, the SLURM profile, config validation."""
import os
import re

import pytest
import yaml

from wf_helpers import ROOT, config_of, job_counts, make_tree, snakemake

from immersed import wfutil


@pytest.fixture
def tree(tmp_path):
    return make_tree(tmp_path / "wf")


def run_outputs(text):
    return sorted(set(re.findall(r"results/\w+/(\w+)/nu(0\.\d+)_th([\d.]+)/run\.json", text)))


def test_paper_grid_lists_16_runs_per_backend(tree):
    p = snakemake(tree, "-n", "--configfile", "workflow/config/paper.yaml")
    c = job_counts(p.stdout)
    assert c["run"] == 16 and c["analyse_run"] == 16 and c["prepare"] == 1
    assert c["figure"] == len(wfutil.FIGURES) and c["report"] == 1 and c["model_fit"] == 1
    runs = run_outputs(p.stdout)
    want = [("yade", f"0.{k}", "26") for k in range(56, 64)] + \
           [("yade", f"0.{k}", th) for th in ("24", "28") for k in range(60, 64)]
    assert runs == sorted(want)
    # beds of the paper's preparation, runs with the campaign's run profile (config run_profile)
    p = snakemake(tree, "-n", "-p", "--configfile", "workflow/config/paper.yaml")
    assert "prepare.py --profile paper" in p.stdout
    shells = [l for l in p.stdout.splitlines() if "immersed.run_backend" in l]
    assert len(shells) == 16 and all("--profile campaign" in l for l in shells)


def test_smoke_and_quick_dry_runs(tree):
    for name, n in (("smoke", 6), ("quick", 8)):   # smoke: 3 (bed, angle) x 2 backends (yade, liggghts)
        p = snakemake(tree, "-n", "--configfile", f"workflow/config/{name}.yaml")
        assert job_counts(p.stdout)["run"] == n, name


@pytest.mark.parametrize("profile", ["slurm", "slurm-native"])
def test_slurm_profile_dry_run(tree, profile):
    p = snakemake(tree, "-n", "--profile", f"workflow/profiles/{profile}", "--configfile",
                  "workflow/config/smoke.yaml")
    assert f"Using profile workflow/profiles/{profile}" in p.stdout + p.stderr
    c = job_counts(p.stdout)
    assert c["run"] == 6 and c["report"] == 1


def test_slurm_profile_settings():
    with open(os.path.join(ROOT, "workflow", "profiles", "slurm", "config.yaml")) as fh:
        prof = yaml.safe_load(fh)
    assert prof["executor"] == "slurm"
    assert prof["software-deployment-method"] == "apptainer"
    assert prof["rerun-incomplete"] is True
    with open(os.path.join(ROOT, "workflow", "profiles", "slurm-native", "config.yaml")) as fh:
        native = yaml.safe_load(fh)
    assert "software-deployment-method" not in native and native["executor"] == "slurm"
    # the same settings otherwise (jobs, retries, resumable runs), plus the analysis group
    for k in ("jobs", "retries", "rerun-incomplete", "keep-going", "default-resources"):
        assert native[k] == prof[k], k
    assert "report=analysis" in native["groups"]


def bad(cfg_base, **changes):
    c = config_of(cfg_base)
    for k, v in changes.items():
        if k == "nu0":
            c["grid"][0]["nu0"] = v
        elif k == "theta":
            c["grid"][0]["theta"] = v
        else:
            c[k] = v
    return c


@pytest.mark.parametrize("change, message", [
    ({"nu0": [0.57, 0.8]}, r"config\.grid\[0\]\.nu0\[1\] = 0\.8: packing fraction nu0 must be in \[0\.5, 0\.7\]"),
    ({"theta": 50}, r"config\.grid\[0\]\.theta = 50: slope angle theta \(degrees\) must be in \(0, 45\)"),
    ({"profile": "huge"}, r"config\.profile = 'huge': profile must be one of smoke, quick, paper"),
    ({"backends": ["yade", "fluent"]}, r"config\.backends\[1\] = 'fluent': backend must be one of yade, liggghts, openfoam"),
    ({"theta_main": 30}, r"config\.theta_main = 30: must be one of the grid angles"),
])
def test_bad_config_is_refused_with_a_clear_message(tree, tmp_path, change, message):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(yaml.safe_dump(bad("smoke", **change)))
    p = snakemake(tree, "-n", "--configfile", str(cfg), check=False)
    assert p.returncode != 0
    assert re.search(message, p.stdout + p.stderr), (p.stdout + p.stderr)[-3000:]


def test_validate_config_lists_every_error():
    c = bad("smoke", nu0=[0.3, 0.9])
    c["resources"] = {"run": {"threads": 0}}
    with pytest.raises(wfutil.ConfigError) as e:
        wfutil.validate_config(c, os.path.join(ROOT, "workflow", "schemas", "config.schema.yaml"))
    msg = str(e.value)
    assert "nu0[0] = 0.3" in msg and "nu0[1] = 0.9" in msg and "threads must be an integer >= 1" in msg


def test_names():
    assert wfutil.nu_tag(0.56) == "0.56" and wfutil.nu_tag(0.625) == "0.625" and wfutil.nu_tag(0.6) == "0.60"
    assert wfutil.theta_tag(26) == "26" and wfutil.theta_tag(26.5) == "26.5"
    assert wfutil.run_dir("paper", "yade", "0.63", "26") == "results/paper/yade/nu0.63_th26"


@pytest.mark.parametrize("change, message", [
    ({"theta": float("nan")}, r"config\.grid\[0\]\.theta = nan: a finite angle with at most 2 decimals"),
    ({"theta": 26.001}, r"config\.grid\[0\]\.theta = 26\.001: a finite angle with at most 2 decimals"),
    ({"nu0": [0.57, float("nan")]}, r"config\.grid\[0\]\.nu0\[1\] = nan: a finite packing fraction"),
    ({"nu0": [0.57, 0.5700000001]}, r"config\.grid\[0\]\.nu0\[1\] = 0\.5700000001: the same bed name nu0\.57 as nu0\[0\]"),
    ({"theta_main": float("inf")}, r"config\.theta_main = inf: a finite angle"),
])
def test_names_that_would_collide_or_lie_are_refused(change, message):
    # a NaN passes the schema's bounds (every comparison with NaN is false), 26.001 would run
    # as th26.001 but 26.0000001 as th26 next to a real th26; two nu0 within 1e-9 share a bed
    c = bad("smoke", **change)
    if "theta" in change:
        c["theta_main"] = change["theta"]
    with pytest.raises(wfutil.ConfigError, match=message):
        wfutil.check_config(c)
