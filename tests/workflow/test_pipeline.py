"""Analysis -> model -> figures -> report on SYNTHETIC raw runs (postproc.synthetic)
written into a scratch results tree as if the prepare and run rules had produced
them (outputs newer than inputs): snakemake then runs only the downstream stages.
Then: a second call has nothing to do; touching one bed reruns only what depends on it."""
import json
import os
import time

import pytest

from wf_helpers import config_of, job_counts, make_tree, snakemake, write_synthetic_results

from immersed import wfutil

CFG = "workflow/config/quick.yaml"


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    tree = make_tree(tmp_path_factory.mktemp("wf") / "quick")
    cfg = config_of("quick")
    write_synthetic_results(tree, cfg)
    dry = snakemake(tree, "-n", "--configfile", CFG)
    t0 = time.time()
    # figure_errors=fail: every figure postproc implements must really be made
    p = snakemake(tree, "--cores", "2", "--configfile", CFG, "--config", "figure_errors=fail")
    return {"tree": tree, "cfg": cfg, "dry": dry, "run": p, "wall": time.time() - t0}


def test_only_downstream_stages_are_scheduled(built):
    c = job_counts(built["dry"].stdout)
    assert "prepare" not in c and "run" not in c, c
    assert c["analyse_run"] == 8 and c["model_fit"] == 1 and c["report"] == 1
    assert c["figure"] == len(wfutil.FIGURES)


def test_every_figure_and_the_report_exist(built):
    tree, prof = built["tree"], "quick"
    from postproc.figures import FIGURES as PP
    for fig in wfutil.FIGURES:
        base = os.path.join(tree, "results", prof, "figures", f"fig{fig}")
        for ext in (".pdf", ".png", ".csv", ".json"):
            assert os.path.getsize(base + ext) > 0, base + ext
        info = json.load(open(base + ".json"))
        key = str(int(fig)) if fig.isdigit() else fig
        # S2 (OpenFOAM cross-check) is a placeholder unless openfoam is among the backends, S1
        # (backend comparison) unless a bed is run by two backends
        made = key in PP and not (key == "S2" and "openfoam" not in built["cfg"]["backends"]) \
            and not (key in ("S1", "S2") and not wfutil.figure_runs(built["cfg"], fig))
        assert info["status"] == ("ok" if made else "placeholder"), info
    rep = open(os.path.join(tree, "results", prof, "report.md")).read()
    for fig in wfutil.FIGURES:
        assert f"figures/fig{fig}.png" in rep
    assert "PLACEHOLDER" in rep and "## Fitted constants" in rep and "## Runs" in rep
    for sym in ("| a |", "| nu* |", "| s |", "| theta_r (deg) |", "| <eps_zx^trig> |", "| nu_c |"):
        assert sym in rep, sym
    runs_table = rep.split("## Runs")[1].split("\n## ")[0]
    assert runs_table.count("| yade | 0.") == 8
    assert "## Time scales" in rep and "| 1.1 |" in rep          # the paper's Eq. 30 at R = 1.1, 1.2
    # start angles per bed and the stop angle, reported separately; Eqs. 41/42 use the stop angle
    assert "## Angle of repose" in rep and "| 20 ± 0.5 |" in rep
    rep = open(os.path.join(tree, "results", prof, "report.md")).read()
    assert "## The paper's findings and ours" in rep and "| absolute failure time" in rep
    for log in ("report.log", "analysis/yade/constants.log", "figures/fig13.log"):
        assert os.path.exists(os.path.join(tree, "logs", prof, log))


def test_fitted_constants_recover_the_synthetic_truth(built):
    c = json.load(open(os.path.join(built["tree"], "results", "quick", "analysis", "yade",
                                    "constants.json")))["constants"]
    # synthetic.creep_history: nu* = 0.585; runs at 26 deg: 0.57 (loose), 0.59, 0.61, 0.63
    assert abs(c["nu_star"]["value"] - 0.585) < 0.02
    # 0.57 contracts (loose), 0.61 and 0.63 dilate (dense); 0.59's tan psi+ (0.01) is at the
    # regime's noise threshold, so nu_c lies between 0.57 and 0.61
    assert 0.57 < c["nu_transition"]["value"] < 0.61
    assert c["eps_zx_trig_mean"]["value"] > 0
    # Eq. 35's prefactor needs t_trig and t_c from the analysis JSONs (model_fit passes them)
    assert c["a_eq35"]["value"] is not None and c["a_eq35"]["value"] > 0, c["a_eq35"]
    assert c["s"]["value"] is not None and c["theta_r_deg"]["value"] is not None
    # dense runs creep so that <R> follows Eq. 42 with s = 0.5, theta_r = 20 deg
    # (synthetic.EQ42_TRUTH); mu*(24), mu*(28) from 2-point Eq. 28 lines: no error bar
    assert abs(c["s"]["value"] - 0.5) < 0.1, c["s"]
    assert abs(c["theta_r_deg"]["value"] - 20.0) < 2.0, c["theta_r_deg"]
    f21 = os.path.join(built["tree"], "results", "quick", "figures", "fig21.csv")
    import pandas as pd
    t21 = pd.read_csv(f21)
    assert abs(t21["s"].iloc[0] - 0.5) < 0.1 and abs(t21["theta_r_deg"].iloc[0] - 20.0) < 2.0


def test_second_call_has_nothing_to_do(built):
    p = snakemake(built["tree"], "-n", "--configfile", CFG)
    assert job_counts(p.stdout) == {}, p.stdout[-2000:]
    assert "Nothing to be done" in p.stdout + p.stderr


def test_touching_one_bed_reruns_only_its_dependents(built):
    tree = built["tree"]
    bed = os.path.join(tree, "results", "quick", "beds", "bed_nu0.59.parquet")
    st = os.stat(bed)
    try:
        os.utime(bed)   # now: newer than the run made from it
        p = snakemake(tree, "-n", "--configfile", CFG)
        c = job_counts(p.stdout)
        # 0.59 is run at 26 deg only: its run, its analysis, the fits, the figures that
        # read it (theta_main series + all-run figures, not the dense-bed ones), the report
        assert c["run"] == 1 and c["analyse_run"] == 1 and c["model_fit"] == 1 and c["report"] == 1
        assert "prepare" not in c
        assert "results/quick/yade/nu0.59_th26/run.json" in p.stdout
        uses = [f for f in wfutil.FIGURES
                if ("yade", "0.59", "26") in wfutil.figure_runs(built["cfg"], f)]
        assert c["figure"] == len(uses) and 0 < len(uses) < len(wfutil.FIGURES)
        lc = snakemake(tree, "--list-changes", "input", "--configfile", CFG).stdout
        assert "nu0.63" not in lc
    finally:
        os.utime(bed, ns=(st.st_atime_ns, st.st_mtime_ns))
