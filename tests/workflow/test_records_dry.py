"""`make paper-figures` with dry control records (immersed.records_tree --dry, rule dry_controls,
the report's "Dry controls" section). Synthetic runs (postproc.synthetic): the grid's immersed
run of a dense bed that creeps, and two dry controls of the same bed, one at the same angle
whose bed accelerates (avalanches) and one at another angle that stops (stands). The report
must give each its verdict with the immersed outcome of the same bed and angle beside it."""
import os
import re
import subprocess
import sys

import numpy as np
import yaml

from wf_helpers import config_of, job_counts, make_tree, snakemake, write_beds_folder

from postproc import records, synthetic

SET_UP = "eta0.0025_c6_rs0.03"


def _record(tmp_path, folder, name, theta, history, dry):
    raw = tmp_path / "raw" / name
    meta = synthetic.base_meta(nu_0=0.62, theta_deg=theta, L=4.0, H=8.0, eta=0.0025, transient_s=0.0)
    if dry:
        meta["parameters"] = dict(meta.get("parameters", {}), fluid="none", kn=1e4, gamma_n=0.057, mu_s=0.4, g=9.81)
    synthetic.make_run(str(raw), meta, t_end=0.6, dt=2e-3, with_contacts=False, with_fluid=not dry, history=history)
    if dry:   # a dry run writes its fluid profiles empty
        import pandas as pd
        pd.DataFrame(columns=["t", "z", "p_f", "ux", "uy", "uz", "solid_fraction"], dtype=float).to_parquet(
            raw / "fluid_profiles.parquet")
    records.reduce_run(str(raw), str(folder / name))
    return meta


def test_dry_controls_in_the_report(tmp_path):
    tree = make_tree(tmp_path / "wf")
    grid, dry, beds = tmp_path / "grid", tmp_path / "dry", tmp_path / "beds"
    meta = _record(tmp_path, grid, f"nu0.62_th26_{SET_UP}", 26.0, None, dry=False)

    def accelerating(t):   # shear rate growing in time: an avalanche
        t = np.asarray(t)
        return 2.0 * (1 + t / 0.2), 0 * t, 0 * t, np.inf

    def stopping(t):       # a slip that dies out within 0.05 s
        t = np.asarray(t)
        return 2.0 * np.exp(-t / 0.02), 0 * t, 0 * t, np.inf
    _record(tmp_path, dry, "nu0.62_th26_dry_kn1e4", 26.0, accelerating, dry=True)
    _record(tmp_path, dry, "nu0.62_th24_dry_kn1e4", 24.0, stopping, dry=True)
    write_beds_folder(beds, meta)
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(config_of("smoke") | {"figures": ["05"]}))
    cmd = [sys.executable, "-m", "immersed.records_tree", "--records", str(grid), "--set-up", SET_UP,
           "--beds", str(beds), "--base", str(tmp_path / "base.yaml"), "--config", "records.yaml", "--dry", str(dry)]
    p = subprocess.run(cmd, cwd=tree, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    cfg = yaml.safe_load(open(os.path.join(tree, "records.yaml")))
    assert cfg["dry_controls"] == ["results/smoke/dry_runs/nu0.62_th24_dry_kn1e4",
                                   "results/smoke/dry_runs/nu0.62_th26_dry_kn1e4"]
    plan = job_counts(snakemake(tree, "-n", "--configfile", "records.yaml").stdout)
    assert plan["dry_controls"] == 1 and plan["report"] == 1 and not {"run", "prepare"} & set(plan), plan
    snakemake(tree, "-c1", "--configfile", "records.yaml")
    report = open(os.path.join(tree, "results", "smoke", "report.md")).read()
    sec = report[report.index("## Dry controls"):report.index("## The paper's findings")]
    rows = {(m.group(1), m.group(2)): m.group(0) for m in re.finditer(r"^\| ([\d.]+) \| (\d+) \| kn .*$", sec, re.M)}
    assert "| stands |" in rows[("0.62", "24")] and "| – | – | – |" in rows[("0.62", "24")]   # no immersed run at 24
    r26 = rows[("0.62", "26")]
    assert "| avalanches |" in r26 and re.search(r"\| (fails|arrests|undecided) \|", r26), r26
    assert re.search(r"^\| 0.62 \| kn .* \| 24 \| 26 \|$", sec, re.M), sec
