"""cases/openfoam/avalanche.py stops a run that diverges (immersed/runaway.py: its watch of
the newest time folders, every 30 s) instead of running it to t_end and writing it as done. The divergence is a real one: the paper-size 0.63 bed as prepared (kn 3e3
N/m) under the campaign law (kn 1e4 N/m, eta 0.0025 Pa s) springs back at t = 0, which DPMFoam
does not survive: the grains run away at ~0.21 ms (4-18 m/s), long before t_end = 1 ms. The driver warns about the
unrelaxed bed first. The blow-up is the packaged solver's (solver=DPMFoam): the spring-back
moves grain centres across cell faces, and its cell-centre void fraction steps; DPMFoamLayered
runs the same bed through the 1 ms (measured). If the driver ever relaxes such a bed itself,
this run no longer diverges and the test must find another blow-up."""
from of_helpers import ROOT, avalanche, error_lines, needs_openfoam

BED = ROOT / "records" / "paper" / "beds_seed1" / "bed_nu0.63.parquet"


def test_a_diverging_run_is_stopped_and_leaves_no_outputs(tmp_path):
    needs_openfoam()
    out = tmp_path / "run"
    p = avalanche("--bed", BED, "--profile", "campaign", "--theta", 26, "--out", out, "--set", "t_end=1e-3",
                  "--set", "cells_per_L=2", "--set", "sample_grains=2.5e-5", "--set", "sample_fluid=2.5e-5",
                  "--set", "sample_contacts=2.5e-5", "--set", "solver=DPMFoam")
    assert "warning: the bed was prepared with kn = 3000 N/m" in p.stderr, p.stderr[-2000:]
    lines = error_lines(p)
    assert p.returncode == 2 and len(lines) == 1 and "DPMFoam diverged" in lines[0], p.stderr[-2000:]
    assert "stopped" in lines[0], lines[0]                  # by the watch, not after t_end
    t = float(lines[0].split(" at t = ")[1].split(" s")[0])
    assert 1.5e-4 < t < 1e-3
    times = [float(d.name) for d in (out / "case").iterdir() if d.is_dir() and d.name[0].isdigit()]
    assert max(times) < 1e-3 - 1e-9
    for f in ("run.json", "grains.parquet", "fluid_profiles.parquet", "contacts.parquet"):
        assert not (out / f).exists(), f
    assert (out / "case").is_dir()
