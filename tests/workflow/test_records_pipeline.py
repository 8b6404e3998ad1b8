"""`make paper-figures`: the workflow over reduced records (config inputs: records, set up by
immersed.records_tree) makes the figures and the report from the records alone: no prepare,
run or repose job is planned or run, and the figures are made (Fig. 3 from the snapshot a
record keeps)."""
import json
import os
import subprocess
import sys

import yaml

from wf_helpers import config_of, job_counts, make_tree, snakemake

from immersed import wfutil
from postproc import records, synthetic

SET_UP = "eta0.0025_c6_rs0.03"


def test_figures_and_report_from_records_only(tmp_path):
    tree = make_tree(tmp_path / "wf")
    # records of a synthetic 2-angle grid, named as the campaign's, and their beds
    raw = synthetic.make_grid(str(tmp_path / "raw"), [26.0, 28.0], [0.57, 0.62])
    rec_dir, beds = tmp_path / "records", tmp_path / "beds"
    beds.mkdir()
    for r in raw:
        nu, th = os.path.basename(r)[2:].split("_th")
        tag = wfutil.nu_tag(float(nu))
        records.reduce_run(r, str(rec_dir / f"nu{tag}_th{float(th):g}_{SET_UP}"))
        meta = json.load(open(os.path.join(r, "run.json")))
        synthetic.make_bed(meta)[["id", "x", "y", "z", "r", "fixed"]].to_parquet(beds / f"bed_nu{tag}.parquet")
        (beds / f"bed_nu{tag}.json").write_text(json.dumps({k: meta[k] for k in ("L_x", "L_y", "z_base", "H_s",
                                                                              "nu_0", "d_mean")}))
    synthetic.make_prep_history(n_steps=60).to_csv(beds / "removal_curve.csv", index=False)
    base = config_of("smoke") | {"figures": ["02", "03", "05", "06", "18"]}
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(base))

    p = subprocess.run([sys.executable, "-m", "immersed.records_tree", "--records", str(rec_dir), "--set-up", SET_UP,
                        "--beds", str(beds), "--base", str(tmp_path / "base.yaml"), "--config", "records.yaml"],
                       cwd=tree, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    cfg = yaml.safe_load(open(os.path.join(tree, "records.yaml")))
    assert cfg["inputs"] == "records" and cfg["backends"] == ["yade"]
    assert cfg["grid"] == [{"theta": 26.0, "nu0": [0.57, 0.62]}, {"theta": 28.0, "nu0": [0.62]}] or \
        cfg["grid"] == [{"theta": 26.0, "nu0": [0.57, 0.62]}, {"theta": 28.0, "nu0": [0.57, 0.62]}]

    plan = job_counts(snakemake(tree, "-n", "--configfile", "records.yaml").stdout)
    assert not {"prepare", "run", "repose"} & set(plan), plan
    assert plan["analyse_run"] == 4 and plan["figure"] == 5 and plan["report"] == 1

    snakemake(tree, "-c1", "--configfile", "records.yaml")
    figs = os.path.join(tree, "results", "smoke", "figures")
    status = {f: json.load(open(os.path.join(figs, f"fig{f}.json")))["status"] for f in base["figures"]}
    assert status == {"02": "ok", "03": "ok", "05": "ok", "06": "ok", "18": "ok"}, status
    assert os.path.getsize(os.path.join(tree, "results", "smoke", "report.md")) > 1000


def test_results_that_are_not_links_are_never_replaced(tmp_path):
    tree = make_tree(tmp_path / "wf")
    raw = synthetic.make_grid(str(tmp_path / "raw"), [26.0], [0.57])
    rec_dir = tmp_path / "records"
    records.reduce_run(raw[0], str(rec_dir / f"nu0.57_th26_{SET_UP}"))
    os.makedirs(os.path.join(tree, "results", "smoke", "yade", "nu0.57_th26"))   # raw outputs would live here
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(config_of("smoke")))
    p = subprocess.run([sys.executable, "-m", "immersed.records_tree", "--records", str(rec_dir), "--set-up", SET_UP,
                        "--beds", str(tmp_path), "--base", str(tmp_path / "base.yaml"), "--config", "r.yaml"],
                       cwd=tree, capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.startswith("records_tree.py: error:") and "not a link" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def _records(raw, rec_dir):
    for r in raw:
        nu, th = os.path.basename(r)[2:].split("_th")
        records.reduce_run(r, str(rec_dir / f"nu{wfutil.nu_tag(float(nu))}_th{float(th):g}_{SET_UP}"))


def test_second_backend_records_make_figure_s1(tmp_path):
    """A cross-check backend's records on part of the grid: its runs are analysed and fitted
    (its own constants), figure S1 compares it with the reference on exactly the shared bed,
    and a record with no reference counterpart is refused."""
    tree = make_tree(tmp_path / "wf")
    rec, rec2, beds = tmp_path / "records", tmp_path / "records_liggghts", tmp_path / "beds"
    raw = synthetic.make_grid(str(tmp_path / "raw"), [26.0], [0.57, 0.62])
    _records(raw, rec)
    _records(synthetic.make_grid(str(tmp_path / "raw2"), [26.0], [0.62]), rec2)   # another noise realisation
    beds.mkdir()
    for r in raw:
        meta = json.load(open(os.path.join(r, "run.json")))
        tag = wfutil.nu_tag(meta["nu_0"])
        synthetic.make_bed(meta)[["id", "x", "y", "z", "r", "fixed"]].to_parquet(beds / f"bed_nu{tag}.parquet")
        (beds / f"bed_nu{tag}.json").write_text(json.dumps({k: meta[k] for k in ("L_x", "L_y", "z_base", "H_s",
                                                                              "nu_0", "d_mean")}))
    synthetic.make_prep_history(n_steps=60).to_csv(beds / "removal_curve.csv", index=False)
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(config_of("smoke") | {"figures": ["05", "S1"]}))
    cmd = [sys.executable, "-m", "immersed.records_tree", "--records", str(rec), "--set-up", SET_UP,
           "--beds", str(beds), "--base", str(tmp_path / "base.yaml"), "--config", "records.yaml",
           "--backend-records", f"liggghts={rec2}"]
    p = subprocess.run(cmd, cwd=tree, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    cfg = yaml.safe_load(open(os.path.join(tree, "records.yaml")))
    assert cfg["backends"] == ["yade", "liggghts"] and cfg["reference_backend"] == "yade"
    assert cfg["backend_grids"] == {"liggghts": [{"theta": 26.0, "nu0": [0.62]}]}
    assert wfutil.figure_runs(cfg, "S1") == [("yade", "0.62", "26"), ("liggghts", "0.62", "26")]
    assert [b for b, _, _ in wfutil.figure_runs(cfg, "05")] == ["yade", "yade"]

    plan = job_counts(snakemake(tree, "-n", "--configfile", "records.yaml").stdout)
    assert plan["analyse_run"] == 3 and plan["model_fit"] == 2 and plan["figure"] == 2, plan
    snakemake(tree, "-c1", "--configfile", "records.yaml")
    figs = os.path.join(tree, "results", "smoke", "figures")
    s1 = json.load(open(os.path.join(figs, "figS1.json")))
    assert s1["status"] == "ok" and sorted(s1["inputs"]) == sorted(
        [wfutil.run_dir("smoke", b, "0.62", "26") for b in ("yade", "liggghts")]), s1
    assert "| liggghts | 0.62 | 26 |" in open(os.path.join(tree, "results", "smoke", "report.md")).read()

    # a liggghts record on a bed the reference does not have: one line, exit 2
    _records(synthetic.make_grid(str(tmp_path / "raw3"), [28.0], [0.62]), rec2)
    p = subprocess.run(cmd, cwd=tree, capture_output=True, text=True)
    assert p.returncode == 2 and "no yade record on the same bed and angle" in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_backend_grids_shared_points_and_validation(tmp_path):
    cfg = config_of("smoke")                    # both backends on the whole grid
    assert wfutil.shared_grid(cfg) == wfutil.grid(cfg) and len(wfutil.figure_runs(cfg, "S1")) == 6
    one = cfg | {"backends": ["yade"]}
    assert wfutil.shared_grid(one) == [] and wfutil.figure_runs(one, "S1") == []
    part = cfg | {"backend_grids": {"liggghts": [{"theta": 28.0, "nu0": [0.62]}]}}
    wfutil.check_config(part)
    assert wfutil.grid(part, "liggghts") == [("0.62", "28")] and wfutil.grid(part, "yade") == wfutil.grid(cfg)
    assert wfutil.figure_runs(part, "S1") == [("yade", "0.62", "28"), ("liggghts", "0.62", "28")]
    assert wfutil.figure_runs(part, "S2") == []            # no openfoam: S2 a placeholder
    # three backends: S1 compares the DEM backends, S2 the reference with OpenFOAM on OpenFOAM's beds
    three = part | {"backends": ["yade", "liggghts", "openfoam"],
                    "backend_grids": {**part["backend_grids"], "openfoam": [{"theta": 26.0, "nu0": [0.57]}]}}
    wfutil.check_config(three)
    assert wfutil.figure_runs(three, "S1") == [("yade", "0.62", "28"), ("liggghts", "0.62", "28")]
    assert wfutil.figure_runs(three, "S2") == [("yade", "0.57", "26"), ("openfoam", "0.57", "26")]
    bad = cfg | {"backends": ["yade", "liggghts"], "backend_grids": {"liggghts": [{"theta": 40.0, "nu0": [0.62]}]}}
    try:
        wfutil.check_config(bad)
    except wfutil.ConfigError as e:
        assert "backend_grids.liggghts: nu0 0.62 at theta 40 not in the grid" in str(e)
    else:
        raise AssertionError("a backend_grids point outside the grid was accepted")
