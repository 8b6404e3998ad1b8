"""Build-and-load path of the LIGGGHTS fix: a plain input script using `fix lbm/fluid`
runs in liggghts-lbm, Debian's own liggghts does not know the style (so the style really
comes from our build), bad keywords stop with an error naming the keyword, and more than
one MPI rank stops at start."""
import re
import shutil
import subprocess

from pathlib import Path

import pytest
from liggghts_box import one_grain_box

BIN = Path(__file__).resolve().parents[2] / "build" / "bin" / "liggghts-lbm"

INPUT = one_grain_box(0.001).replace("{", "{{").replace("}", "}}") + """
fix integr all nve/sphere
fix grav all gravity 9.81 vector 0 0 -1
fix fl all lbm/fluid {fixargs}
thermo_style custom step f_fl[3] f_fl[7] f_fl[11]
thermo 100
timestep 1e-5
run 200
variable vz equal vz[1]
print "VZ ${{vz}}"
"""
GOOD = "dx 1e-4 z_bottom 0 z_top 0.003 rho 1000 eta 0.025"


def test_fix_runs_and_buoyancy_acts(run_liggghts):
    """Buoyancy only (fluid at rest for the first steps): the grain starts to fall with
    (1 - rho_f/rho_s) g, and the fix did fluid steps every `substeps`."""
    p = run_liggghts(INPUT.format(fixargs=GOOD + " substeps 4"))
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-2000:]
    rows = re.findall(r"^\s+200\s+(\S+)\s+(\S+)\s+(\S+)", p.stdout, re.M)
    fz, nfluid, sub = map(float, rows[-1])
    assert sub == 4 and nfluid == 1 + 200 / 4
    assert fz > 0          # the fluid resists the fall
    vz = float(re.search(r"^VZ (\S+)", p.stdout, re.M).group(1))
    free = -(1 - 1000 / 2600) * 9.81 * 200 * 1e-5
    assert free < vz < 0   # falling, slower than the buoyant free fall


def test_links_per_node_keyword_reaches_the_fluid(run_liggghts):
    """links_per_node yes: the fluid's startup log names the per-node half-way links; with
    interpolated yes the BFL separate pass is kept and the log says why; a value other than
    yes/no is refused naming the keyword."""
    p = run_liggghts(INPUT.format(fixargs=GOOD + " substeps 4 interpolated no links_per_node yes"))
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-2000:]
    assert "half-way bounce-back per node" in p.stdout, p.stdout[-3000:]
    p = run_liggghts(INPUT.format(fixargs=GOOD + " substeps 4 interpolated yes links_per_node yes"))
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-2000:]
    assert "per-node links are half-way only: not used with BFL" in p.stdout, p.stdout[-3000:]
    p = run_liggghts(INPUT.format(fixargs=GOOD + " links_per_node maybe"))
    assert p.returncode != 0 and "links_per_node" in p.stdout + p.stderr


def test_unknown_keyword_is_named(run_liggghts):
    p = run_liggghts(INPUT.format(fixargs=GOOD + " velocity 3"))
    out = p.stdout + p.stderr
    assert p.returncode != 0 or "ERROR" in out
    assert "unknown keyword 'velocity'" in out


@pytest.mark.parametrize("args,msg", [
    ("dx -1 z_top 0.003", "keyword 'dx' = -1 must be in (0, inf)"),
    ("dx 1e-4 z_top 0.003 eta abc", "keyword 'eta' needs a number, got 'abc'"),
    ("dx 1e-4", "keyword 'z_top'"),
    ("dx 1e-4 z_top 0.003 top open", "keyword 'top' must be 'pressure', 'noslip' or 'periodic'"),
    ("dx 1e-4 z_top 0.003 fixed nosuchgroup", "keyword 'fixed': no group 'nosuchgroup'"),
    ("dx 1e-4 z_top 0.003 fluid_accel 0 0", "keyword 'fluid_accel' needs 3 values"),
    ("dx 3e-4 z_top 0.003", "whole number"),                      # 0.002 / 3e-4 is not whole
])
def test_bad_values_are_named(run_liggghts, args, msg):
    p = run_liggghts(INPUT.format(fixargs=args))
    out = p.stdout + p.stderr
    assert "ERROR" in out and msg in out, out[-2000:]


def test_old_keyword_spellings_still_run_with_a_deprecation_warning(run_liggghts):
    """zBottom, zTop (the YADE attribute spellings of the first version) run as z_bottom,
    z_top, each with one warning naming its replacement."""
    p = run_liggghts(INPUT.format(fixargs="dx 1e-4 zBottom 0 zTop 0.003 rho 1000 eta 0.025 averageForces yes"))
    out = p.stdout + p.stderr
    assert p.returncode == 0 and "ERROR" not in out, out[-2000:]
    for old, new in (("zBottom", "z_bottom"), ("zTop", "z_top"), ("averageForces", "average_forces")):
        assert f"keyword '{old}' is deprecated, use '{new}'" in out


def test_debian_liggghts_lacks_the_style(run_liggghts):
    p = run_liggghts(INPUT.format(fixargs=GOOD), exe="/usr/bin/liggghts")
    assert "lbm/fluid" in p.stdout + p.stderr and "Invalid fix style" in p.stdout + p.stderr


@pytest.mark.skipif(shutil.which("mpirun") is None, reason="no mpirun")
def test_two_ranks_stop_at_start(run_liggghts, tmp_path):
    (tmp_path / "in.mpi").write_text(INPUT.format(fixargs=GOOD))
    p = subprocess.run(["mpirun", "--oversubscribe", "-np", "2", str(BIN), "-in", "in.mpi"], cwd=tmp_path,
                       capture_output=True, text=True, errors="replace", timeout=120)
    out = p.stdout + p.stderr
    assert "runs on 1 MPI rank only (this run has 2)" in out, out[-2000:]
    assert "Step" not in p.stdout
