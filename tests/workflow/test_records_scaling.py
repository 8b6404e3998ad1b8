"""`make paper-figures` with viscosity-scaling records (immersed.records_tree --scaling, rule
scaling, the report's "Viscosity scaling" section). Synthetic dense beds (postproc.synthetic):
the grid's run of a bed and the same creep run twice as fast in a fluid half as viscous (the
scaling the model predicts: the same suction, <R> and t_trig/t_c, half the t_c), and the same
motion at a quarter of the viscosity (a creep that does not scale: a quarter of the suction).
The report must say the first pair collapses with a t_c ratio of 2 and the second does not; a
scaling record of a bed the grid lacks, and a config scaling point off the grid, are refused."""
import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml

from wf_helpers import config_of, job_counts, make_tree, snakemake, write_beds_folder

from immersed import wfutil
from postproc import records, synthetic

SET_UP = "eta0.0025_c6_rs0.03"


def scaled_history(k, nu_0):
    def h(t):
        gd, ezz, tp, tt = synthetic.creep_history(np.asarray(t) * k, nu_0, gdot_creep=0.5, t_trig0=0.3,
                                                  t_peak=np.inf)
        return gd * k, ezz * k, tp, tt / k
    return h


def _record(tmp_path, folder, name, eta, k, nu_0=0.62, theta=26.0):
    raw = tmp_path / "raw" / name
    meta = synthetic.base_meta(nu_0=nu_0, theta_deg=theta, L=4.0, H=8.0, eta=eta, transient_s=0.0)
    synthetic.make_run(str(raw), meta, t_end=0.6 / k, dt=2e-3 / k, with_contacts=False,
                       history=scaled_history(k, nu_0))
    records.reduce_run(str(raw), str(folder / name))
    return meta


def test_scaling_records_make_the_reports_scaling_section(tmp_path):
    tree = make_tree(tmp_path / "wf")
    grid, scal, beds = tmp_path / "grid", tmp_path / "scaling", tmp_path / "beds"
    meta = _record(tmp_path, grid, f"nu0.62_th26_{SET_UP}", 0.0025, 1.0)
    _record(tmp_path, scal, "nu0.62_th26_eta0.00125_c6_rs0.03", 0.00125, 2.0)      # scaled
    _record(tmp_path, scal, "nu0.62_th26_eta0.000625_c6_rs0.03", 0.000625, 1.0)    # not scaled
    write_beds_folder(beds, meta)
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(config_of("smoke") | {"figures": ["05"]}))
    cmd = [sys.executable, "-m", "immersed.records_tree", "--records", str(grid), "--set-up", SET_UP,
           "--beds", str(beds), "--base", str(tmp_path / "base.yaml"), "--config", "records.yaml",
           "--scaling", str(scal)]
    p = subprocess.run(cmd, cwd=tree, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    cfg = yaml.safe_load(open(os.path.join(tree, "records.yaml")))
    assert cfg["scaling"] == [{"nu0": 0.62, "theta": 26.0, "runs": [
        "results/smoke/scaling_runs/nu0.62_th26_eta0.000625_c6_rs0.03",
        "results/smoke/scaling_runs/nu0.62_th26_eta0.00125_c6_rs0.03"]}], cfg["scaling"]

    plan = job_counts(snakemake(tree, "-n", "--configfile", "records.yaml").stdout)
    assert plan["scaling"] == 1 and plan["report"] == 1 and not {"run", "prepare"} & set(plan), plan
    snakemake(tree, "-c1", "--configfile", "records.yaml")
    info = json.load(open(os.path.join(tree, "results", "smoke", "scaling", "nu0.62_th26.json")))
    assert [r["eta"] for r in info["runs"]] == [0.0025, 0.000625, 0.00125]
    report = open(os.path.join(tree, "results", "smoke", "report.md")).read()
    sec = report[report.index("## Viscosity scaling"):report.index("## The paper's findings")]
    rows = {m.group(1): m.group(0) for m in re.finditer(r"^\| (eta=[\d.e-]+ vs eta=[\d.e-]+) \|.*$", sec, re.M)}
    assert set(rows) == {"eta=0.0025 vs eta=0.000625", "eta=0.0025 vs eta=0.00125", "eta=0.000625 vs eta=0.00125"}
    ok = rows["eta=0.0025 vs eta=0.00125"].split(" | ")
    assert float(ok[2]) == pytest.approx(2.0) and float(ok[3].split(" ±")[0]) == pytest.approx(2.0, rel=0.05)
    assert ok[3].endswith("(scales)") and ok[4].startswith("same") and ok[5].startswith("collapses"), ok
    bad = rows["eta=0.0025 vs eta=0.000625"].split(" | ")
    assert float(bad[3].split(" ±")[0]) == pytest.approx(1.0, rel=0.05) and bad[3].endswith("(does not scale)")
    assert bad[4].startswith("differs"), bad
    assert "![nu0.62_th26](scaling/nu0.62_th26.png)" in sec
    assert os.path.exists(os.path.join(tree, "results", "smoke", "scaling", "nu0.62_th26.png"))

    # a scaling record of a bed and angle the grid lacks: one line, exit 2
    _record(tmp_path, scal, "nu0.62_th28_eta0.00125_c6_rs0.03", 0.00125, 2.0, theta=28.0)
    p = subprocess.run(cmd, cwd=tree, capture_output=True, text=True)
    assert p.returncode == 2 and "--scaling:" in p.stderr and "no yade record on the same bed" in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_config_scaling_off_the_grid_is_refused():
    cfg = config_of("smoke")
    wfutil.check_config(cfg | {"scaling": [{"nu0": 0.62, "theta": 26.0, "runs": ["x"]}]})
    for bad, msg in (({"nu0": 0.62, "theta": 40.0, "runs": ["x"]}, "is not a run of the reference backend"),
                     ({"nu0": 0.64, "theta": 26.0, "runs": ["x"]}, "is not a run of the reference backend")):
        with pytest.raises(wfutil.ConfigError, match=msg):
            wfutil.check_config(cfg | {"scaling": [bad]})
    twice = [{"nu0": 0.62, "theta": 26.0, "runs": ["x"]}, {"nu0": 0.62, "theta": 26.0, "runs": ["y"]}]
    with pytest.raises(wfutil.ConfigError, match="listed twice"):
        wfutil.check_config(cfg | {"scaling": twice})
