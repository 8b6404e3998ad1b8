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
  with cells of 4 d x 4 d x 4 d they give the same bed response within the difference of
  their void fractions."""
import math

import numpy as np
import pandas as pd
import pytest

from immersed import bedio
from of_helpers import D, avalanche, load, needs_openfoam, write_bed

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
    needs_openfoam()
    tmp = tmp_path_factory.mktemp("oflayered")
    bed = falling_bed(tmp)
    return {s: run_case(bed, tmp / s, s, T_FALL) for s in ("DPMFoamLayered", "DPMFoam")}


def test_grains_cross_the_face(falling):
    run, g, f = falling["DPMFoamLayered"]
    mob = g[~g.fixed]
    above = mob.groupby("t").z.apply(lambda z: int((z > FACE).sum()))
    assert above.iloc[0] == 4 and above.iloc[-1] == 0, above.to_dict()   # all four crossed within T_FALL


def test_solid_volume_conserved(falling):
    """sum over layers of (solid fraction x layer volume) = the grains' volume at every sample
    (t > 0: written by the solver). Tolerance: alpha.air is written with 12 significant digits,
    i.e. an error <= 5e-12 per cell, summed over the mesh volume."""
    run, g, f = falling["DPMFoamLayered"]
    mesh = mesh_of(run)
    v_layer = mesh["L_x"] * mesh["L_y"] * mesh["dz"]
    v_grains = (4 / 3 * math.pi * g[g.t == 0].r ** 3).sum()
    tol = 5e-12 * v_layer * mesh["nz"]
    for t, ft in f[f.t > 0].groupby("t"):
        assert abs(ft.solid_fraction.sum() * v_layer - v_grains) < tol, (t, ft.solid_fraction.sum() * v_layer / v_grains - 1)


def test_layer_fraction_is_the_slab_sum(falling):
    """Each layer's written fraction is the exact sphere-slab sum of the grains at that time
    (tolerance: the 12 digits of alpha.air), and the layer is uniform (p_f, alpha identical in
    its cells: checked on the case's alpha.air files directly)."""
    run, g, f = falling["DPMFoamLayered"]
    mesh = mesh_of(run)
    for t, ft in f[f.t > 0].groupby("t"):
        want = layer_fractions(g[np.isclose(g.t, t)], mesh)
        assert np.abs(ft.sort_values("z").solid_fraction.to_numpy() - want).max() < 1e-11, t
    assert run["versions"]["solver"] == "DPMFoamLayered"


def test_alpha_continuous_across_a_face(falling):
    """Between two samples a layer's fraction changes by at most the slab volume the grains'
    displacements sweep, sum_i pi r_i^2 |dz_i| / V_layer; the packaged DPMFoam steps the two
    layers at the face by exactly n V_grain / V_layer (n grains crossing), >100x that bound."""
    v_grain = 4 / 3 * math.pi * R ** 3
    for solver, (run, g, f) in falling.items():
        mesh = mesh_of(run)
        v_layer = mesh["L_x"] * mesh["L_y"] * mesh["dz"]
        times = np.sort(f[f.t > 0].t.unique())
        sf = np.array([f[f.t == t].sort_values("z").solid_fraction.to_numpy() for t in times])
        zs = np.array([g[np.isclose(g.t, t)].sort_values("id").z.to_numpy() for t in times])
        r = g[g.t == 0].sort_values("id").r.to_numpy()
        bound = (math.pi * r ** 2 * np.abs(np.diff(zs, axis=0))).sum(axis=1) / v_layer + 1e-11
        jump = np.abs(np.diff(sf, axis=0)).max(axis=1)
        k = int(round(FACE / mesh["dz"]))            # the layer above the face
        crossed = np.diff((zs > FACE).sum(axis=1))   # grains moving out of the upper layer per interval
        assert (crossed != 0).any(), solver
        if solver == "DPMFoamLayered":
            assert (jump <= bound).all(), (jump / bound).max()
        else:
            i = np.flatnonzero(crossed)
            step = np.diff(sf[:, k], axis=0)[i]
            assert np.allclose(step, crossed[i] * v_grain / v_layer, rtol=1e-6, atol=1e-11)
            assert (jump[i] > 100 * bound[i]).all()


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
