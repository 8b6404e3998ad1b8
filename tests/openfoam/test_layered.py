"""DPMFoamLayered (plugins/openfoam/DPMFoamLayered): the void fraction averaged over the cell
layers, each grain split between the layers by its exact sphere-slab volumes.

Checked on real runs, from the raw outputs (fluid_profiles.parquet: solid fraction of each
cell layer, 1 - the layer's mean alpha.air as the solver wrote it; grains.parquet: the
grains at the same times):
- the solid volume the fluid sees equals the grains' volume to the precision of the written
  fields, at every sample, while grains cross layer faces;
- each layer's solid fraction is the exact sphere-slab sum of the grains at that time, and
  the same in every cell of the layer;
- a grain crossing a face changes the two layers' fractions continuously (no more than the
  slab volume its displacement sweeps), where the packaged DPMFoam steps them by
  V_grain / V_layer at once;
- where no grain is near a layer face (cells much larger than a grain) the two solvers
  have the same void fraction and give the same run to round-off; on a prepared smoke bed
  with cells of 4 d x 4 d x 4 d they give the same bed response within tolerances set by the
  difference of their void fractions."""
import math

import numpy as np
import pandas as pd
import pytest

from immersed import bedio
from of_helpers import D, DRIVER, avalanche, error_lines, load, needs_openfoam, write_bed

R = D / 2
L = 4 * D
FACE = 2 * D                  # a layer face (dz_d = 1: faces at whole d)
T_FALL = 1e-3                 # [s]
# heights of the 4 falling grains' centres above FACE: falling from rest at ~(1 - rho_f/rho_s) g
# they cross it at ~0.35, 0.48, 0.6, 0.68 ms, one grain per sampling interval of 0.1 ms
DZ0 = (0.5e-3 * D, 1e-3 * D, 1.5e-3 * D, 2e-3 * D)


def falling_bed(folder):
    """16 base grains on the floor and 4 grains with centres DZ0 above the face z = 2 d, which
    fall (from rest, in the smoke profile's fluid) across it."""
    rows = [(x * D, y * D, R, R, 1) for x in (0.5, 1.5, 2.5, 3.5) for y in (0.5, 1.5, 2.5, 3.5)]
    rows += [(x * D, y * D, FACE + dz0, R, 0) for (x, y), dz0 in zip(((1, 1), (3, 1), (1, 3), (3, 3)), DZ0)]
    return write_bed(folder, "bed_fall", rows, L, z_base=D, H_s=2 * D)


def run_case(bed, out, solver, t_end, *sets):
    p = avalanche("--bed", bed, "--profile", "smoke", "--theta", 0, "--out", out, "--set", f"solver={solver}",
                  "--set", f"t_end={t_end}", "--set", "sample_grains=1e-4", "--set", "sample_fluid=1e-4",
                  "--set", "sample_contacts=1e-4", *sets)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return load(out)


def layer_fractions(g, mesh):
    """Exact slab solid fraction of each cell layer from the grains g (z, r), the lowest and
    highest layers taking what lies below z = 0 and above z_top (as the solver does)."""
    nz, dz = mesh["nz"], mesh["dz"]
    faces = np.arange(nz + 1) * dz
    faces[0], faces[-1] = -np.inf, np.inf
    z, r = g.z.to_numpy(), g.r.to_numpy()
    return np.array([bedio.volume_below(z, r, faces[k + 1]).sum() - bedio.volume_below(z, r, faces[k]).sum()
                     for k in range(nz)]) / (mesh["L_x"] * mesh["L_y"] * dz)


def mesh_of(run):
    nx, ny, nz = run["derived"]["mesh_cells"]
    return {"nz": nz, "dz": run["derived"]["cell_size"][2], "L_x": run["L_x"], "L_y": run["L_y"]}


@pytest.fixture(scope="module")
def falling(tmp_path_factory):
    """The falling bed with DPMFoamLayered (a complete run) and with the packaged DPMFoam (its
    CompletedProcess: it diverges, see test_stock_dpmfoam_diverges_at_the_first_crossing)."""
    needs_openfoam()
    tmp = tmp_path_factory.mktemp("oflayered")
    bed = falling_bed(tmp)
    stock = avalanche("--bed", bed, "--profile", "smoke", "--theta", 0, "--out", tmp / "DPMFoam", "--set",
                      "solver=DPMFoam", "--set", f"t_end={T_FALL}", "--set", "sample_grains=1e-4", "--set",
                      "sample_fluid=1e-4", "--set", "sample_contacts=1e-4")
    return {"DPMFoamLayered": run_case(bed, tmp / "DPMFoamLayered", "DPMFoamLayered", T_FALL), "DPMFoam": stock}


def test_grains_cross_the_face(falling):
    run, g, f = falling["DPMFoamLayered"]
    mob = g[~g.fixed]
    above = mob.groupby("t").z.apply(lambda z: int((z > FACE).sum()))
    assert above.iloc[0] == 4 and above.iloc[-1] == 0, above.to_dict()   # all four crossed within T_FALL
    assert above.diff().min() == -1                                     # one grain per sampling interval
    assert run["versions"]["solver"] == "DPMFoamLayered"


def test_solid_volume_conserved(falling):
    """sum over layers of (solid fraction x layer volume) = the grains' volume at every sample
    (t > 0: written by the solver) while the grains cross the face. Tolerance: alpha.air is
    written with 12 significant digits, an error <= 5e-12 per cell, summed over the mesh."""
    run, g, f = falling["DPMFoamLayered"]
    mesh = mesh_of(run)
    v_layer = mesh["L_x"] * mesh["L_y"] * mesh["dz"]
    v_grains = (4 / 3 * math.pi * g[g.t == 0].r ** 3).sum()
    tol = 5e-12 * v_layer * mesh["nz"]
    for t, ft in f[f.t > 0].groupby("t"):
        assert abs(ft.solid_fraction.sum() * v_layer - v_grains) < tol, (t, ft.solid_fraction.sum() * v_layer / v_grains - 1)


def test_layer_fraction_is_the_slab_sum(falling):
    """Each layer's written fraction is the exact sphere-slab sum of the grains at that time
    (tolerance: the 12 digits of alpha.air and of the positions)."""
    run, g, f = falling["DPMFoamLayered"]
    mesh = mesh_of(run)
    for t, ft in f[f.t > 0].groupby("t"):
        want = layer_fractions(g[np.isclose(g.t, t)], mesh)
        assert np.abs(ft.sort_values("z").solid_fraction.to_numpy() - want).max() < 1e-11, t


def test_alpha_continuous_across_a_face(falling):
    """Between two samples a layer's fraction changes by at most the slab volume the grains'
    displacements sweep, sum_i pi r_i^2 |dz_i| / V_layer. The cell-centre definition of the
    packaged DPMFoam, evaluated on the same grains, steps the layers at the face by
    V_grain / V_layer when a centre crosses, >100x that bound: the check tells them apart."""
    from importlib import util
    spec = util.spec_from_file_location("of_avalanche", DRIVER)
    drv = util.module_from_spec(spec)
    spec.loader.exec_module(drv)
    run, g, f = falling["DPMFoamLayered"]
    mesh = mesh_of(run)
    v_layer = mesh["L_x"] * mesh["L_y"] * mesh["dz"]
    times = np.sort(f[f.t > 0].t.unique())
    sf = np.array([f[f.t == t].sort_values("z").solid_fraction.to_numpy() for t in times])
    gs = [g[np.isclose(g.t, t)].sort_values("id") for t in times]
    zs = np.array([x.z.to_numpy() for x in gs])
    r = gs[0].r.to_numpy()
    bound = (math.pi * r ** 2 * np.abs(np.diff(zs, axis=0))).sum(axis=1) / v_layer + 1e-11
    jump = np.abs(np.diff(sf, axis=0)).max(axis=1)
    crossed = np.diff((zs > FACE).sum(axis=1)) != 0
    assert crossed.sum() >= 3
    assert (jump <= bound).all(), (jump / bound).max()
    centre = np.array([drv.solid_fraction_layers("DPMFoam", x.z.to_numpy(), r, {**mesh, "L_x": run["L_x"],
                                                                                   "L_y": run["L_y"]}) for x in gs])
    cjump = np.abs(np.diff(centre, axis=0)).max(axis=1)
    v_grain = 4 / 3 * math.pi * R ** 3
    assert np.allclose(cjump[crossed], v_grain / v_layer, rtol=1e-9)
    assert (cjump[crossed] > 100 * bound[crossed]).all()


def test_stock_dpmfoam_diverges_at_the_first_crossing(falling):
    """The same bed with the packaged DPMFoam: the step of the void fraction when the first
    centre crosses the face (between 0.3 and 0.4 ms) blows the grains apart; the driver stops
    the run. DPMFoamLayered runs the bed through all four crossings (the tests above)."""
    p = falling["DPMFoam"]
    lines = error_lines(p)
    assert p.returncode == 2 and len(lines) == 1 and "DPMFoam diverged" in lines[0], p.stderr[-2000:]
    t_div = float(lines[0].split(" at t = ")[1].split(" s")[0])
    run, g, f = falling["DPMFoamLayered"]
    below = g[~g.fixed & (g.z < FACE)]
    t_cross = below.t.min()                          # first sample after the first crossing
    assert t_div == pytest.approx(t_cross, abs=1e-9), (t_div, t_cross)
    assert np.sqrt(g.vx ** 2 + g.vy ** 2 + g.vz ** 2).max() < 0.01   # layered: all grains below 1 cm/s


def test_same_run_when_no_grain_is_near_a_face(tmp_path):
    """Cells 4 d tall and every grain at least 0.4 d from a layer face for the whole run: both
    definitions give the same void fraction (to round-off: the sums run in another order), so
    the runs agree to round-off (1e-9 of the grains' speeds; they fall from rest at ~mm/s)."""
    needs_openfoam()
    rows = [(x * D, y * D, R, R, 1) for x in (0.5, 1.5, 2.5, 3.5) for y in (0.5, 1.5, 2.5, 3.5)]
    rows += [(x * D, y * D, 2 * D, R, 0) for x in (1, 3) for y in (1, 3)]     # layer 0 is [0, 4 d]
    bed = write_bed(tmp_path, "bed_mid", rows, L, z_base=D, H_s=1.5 * D)
    runs = {s: run_case(bed, tmp_path / s, s, 5e-4, "--set", "dz_d=4") for s in ("DPMFoamLayered", "DPMFoam")}
    (_, ga, fa), (_, gb, fb) = runs["DPMFoamLayered"], runs["DPMFoam"]
    assert np.allclose(fa.solid_fraction[fa.t > 0], fb.solid_fraction[fb.t > 0], rtol=0, atol=1e-12)
    va, vb = ga.sort_values(["t", "id"]), gb.sort_values(["t", "id"])
    vmax = np.abs(vb.vz).max()
    assert vmax > 1e-4                                  # the grains did move
    for c in ("vx", "vy", "vz"):
        assert np.abs(va[c].to_numpy() - vb[c].to_numpy()).max() < 1e-9 * vmax + 1e-15, c
    assert np.abs(fa.p_f.to_numpy() - fb.p_f.to_numpy()).max() < 1e-9 * np.abs(fb.p_f).max() + 1e-12


def test_agree_at_cells_much_larger_than_a_grain(smoke_bed, tmp_path):
    """The smoke bed (prepared by cases/yade/prepare.py) tilted by 26 deg, with cells of
    4 d x 4 d x 4 d (~120 grain volumes): the two definitions differ only by the grains that
    straddle the layer face inside the bed, by less than 1 % in a layer's solid fraction, and
    the two runs give the same bed response over its first millisecond. Tolerances: that
    difference changes the Ergun drag by ~7x as much (d ln beta / d alpha ~ -(1/(1 - alpha) +
    2/alpha) ~ -7 at alpha ~ 0.4), a few per cent, and the sliding bed's response to a change of
    its forces is not smooth (contacts open and close; a last-bit change spreads to the scale of
    the motion within ~7 ms, cases/openfoam/README.md): v_x^cm within 20 % of its largest
    value, the change of nu within 25 % of its largest value. The excess pressure is not
    compared: in the packaged solver d(alpha)/dt is zero between centre crossings and a spike
    at each, so a dilating bed's continuity source is missing most of the time (its base
    layer's suction at 0.25 ms was half the layered solver's, cases/openfoam/README.md)."""
    needs_openfoam()
    from postproc import observables
    runs = {}
    for s in ("DPMFoamLayered", "DPMFoam"):
        p = avalanche("--bed", smoke_bed, "--profile", "smoke", "--theta", 26, "--out", tmp_path / s,
                      "--set", f"solver={s}", "--set", "t_end=1e-3", "--set", "dz_d=4", "--set", "sample_grains=2.5e-4",
                      "--set", "sample_fluid=2.5e-4", "--set", "sample_contacts=2.5e-4")
        assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
        runs[s] = load(tmp_path / s)
    (ra, ga, fa), (rb, gb, fb) = runs["DPMFoamLayered"], runs["DPMFoam"]
    assert ra["derived"]["cell_size"][2] == pytest.approx(4 * ra["d_mean"])
    sfa = fa[fa.t > 0].sort_values(["t", "z"]).solid_fraction.to_numpy()
    sfb = fb[fb.t > 0].sort_values(["t", "z"]).solid_fraction.to_numpy()
    assert 0 < np.abs(sfa - sfb).max() < 0.01          # the definitions differ, by little
    ta, tb = observables.time_series(ga, ra), observables.time_series(gb, rb)
    vmax = max(ta.vx_cm.abs().max(), tb.vx_cm.abs().max())
    assert vmax > 1e-3                                  # the bed slides (mm/s)
    assert np.abs(ta.vx_cm - tb.vx_cm).max() < 0.2 * vmax, (ta.vx_cm.tolist(), tb.vx_cm.tolist())
    dnu = max((ta.nu - ta.nu.iloc[0]).abs().max(), (tb.nu - tb.nu.iloc[0]).abs().max())
    assert np.abs(ta.nu - tb.nu).max() < 0.25 * dnu, (ta.nu.tolist(), tb.nu.tolist())
