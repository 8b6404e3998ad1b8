"""The smoke case in the runtime: a real DPMFoam run on a smoke bed made by the project's
preparation, converted into the raw schema (postproc reads it unchanged); the quiescent
check (untilted bed at rest, excess pressure ~0); and the hydrostatic balance of the
tilted fluid across the periodic x faces.

The last two check the case's set-up (hydrostatic pressure, the fixed jump across the
cyclic x faces), which both solvers share, with the packaged DPMFoam: its void fraction does
not change while no grain centre crosses a face, so a bed at rest gives the fluid no
continuity source and the clear fluid must be at rest to round-off. DPMFoamLayered's void
fraction follows every grain's motion; the pressure-velocity coupling of DPMFoam (collocated
PISO at dt ~ 1e-7 s) answers that source with a layer-to-layer (odd-even) oscillation of the
clear fluid's pressure of ~1 Pa (cases/openfoam/README.md), so the clear-fluid checks run the
set-up with solver=DPMFoam; the tilted check also runs DPMFoamLayered for the velocity
balance along x."""
import json

import numpy as np
import pandas as pd
import pytest

from of_helpers import D, avalanche, load, needs_openfoam, sigma_zz_base, write_bed

T_QUIET = 3e-3     # [s] 12000 steps of 2.5e-7 s (~1-2 min on one core)


@pytest.fixture(scope="module")
def quiet(smoke_bed, tmp_path_factory):
    needs_openfoam()
    out = tmp_path_factory.mktemp("ofrun") / "nu0.60_th0"
    p = avalanche("--bed", smoke_bed, "--profile", "smoke", "--theta", 0, "--out", out, "--set", f"t_end={T_QUIET}",
                  "--set", "sample_grains=5e-4", "--set", "sample_fluid=5e-4", "--set", "solver=DPMFoam")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return out


def test_schema_postproc_reads_it(quiet):
    from postproc import schema
    run = schema.load_run(str(quiet), require_contacts=True, require_fluid=True)
    meta = run.meta
    assert meta["status"] == "done" and meta["backend"] == "openfoam"
    assert meta["t_end"] == pytest.approx(T_QUIET)
    g, f, c = run.grains, run.fluid, run.contacts
    times = np.sort(g.t.unique())
    assert np.allclose(times, np.arange(0, T_QUIET + 1e-12, 5e-4))
    assert (g.groupby("t").size() == meta["N_mobile"] + meta["N_fixed"]).all()
    assert len(c) == 0 and list(c.columns) == list(schema.CONTACTS) and "not exposed" in meta["contacts"]
    nz = meta["derived"]["mesh_cells"][2]
    assert (f.groupby("t").size() == nz).all() and np.allclose(np.sort(f.t.unique()), times)
    # t = 0 is the bed itself
    bed = pd.read_parquet(meta["bed"]).set_index("id")
    g0 = g[g.t == 0].set_index("id").loc[bed.index]
    assert np.allclose(g0[["x", "y", "z", "r"]].to_numpy(), bed[["x", "y", "z", "r"]].to_numpy(), rtol=0, atol=1e-12)
    assert (g0.fixed == bed.fixed).all()
    d = meta["derived"]["contact_model"]
    assert d["kt_over_kn_at_delta_ref"] == pytest.approx(meta["parameters"]["kt_over_kn"])
    assert meta["derived"]["kappa"] > 1e4


def test_quiescent_bed_stays_at_rest(quiet):
    run, g, f = load(quiet)
    sig = sigma_zz_base(run)
    mob = g[~g.fixed]
    t_end = g.t.max()
    b, e = mob[mob.t == 0].set_index("id"), mob[mob.t == t_end].set_index("id")
    disp = np.sqrt(((e[["x", "y", "z"]] - b[["x", "y", "z"]]) ** 2).sum(axis=1))
    # at rest: grains move by < 1 % of d (the contacts rebalance from the dry preparation's
    # stiffness and weight to the run's), no mean drift
    assert disp.max() < 0.01 * D, disp.max() / D
    assert abs(e.vx.mean()) < 1e-4 and abs(e.vy.mean()) < 1e-4 and abs(e.vz.mean()) < 1e-4
    # excess pressure: exactly hydrostatic in the clear fluid above the bed (the
    # hydrostatic part is subtracted consistently) and relaxing to ~0 in the bed
    top = f[f.z > run["z_base"] + run["H_s"] + D]
    assert np.abs(top.p_f).max() < 1e-4 * sig
    p0 = f[f.z == f.z.min()].set_index("t").p_f
    assert abs(p0[t_end]) < 0.1 * sig, (p0.to_dict(), sig)
    assert abs(p0[t_end]) < 0.5 * np.abs(p0).max()     # decaying transient, not growing


@pytest.mark.parametrize("settle,solver", [(0.0, "DPMFoam"), (1e-4, "DPMFoam"), (0.0, "DPMFoamLayered")])
def test_tilted_fluid_is_hydrostatic_along_periodic_x(tmp_path, settle, solver):
    """At theta = 26 deg the fluid's body force along x is carried by the fixed pressure
    jump across the cyclic x faces: the clear fluid above a bed stays at rest (without the
    jump it would accelerate at g sin(theta): 8.6e-4 m/s after 0.2 ms). With a settle
    stage (untilted, then tilt.py rewrites p for the tilted gravity) likewise."""
    needs_openfoam()
    L, r = 4 * D, D / 2
    rows = [(x * D, y * D, r, r, 1) for x in (0.5, 1.5, 2.5, 3.5) for y in (0.5, 1.5, 2.5, 3.5)]
    rows += [(x * D, y * D, 1.6 * D, r, 0) for x in (1, 3) for y in (1, 3)]   # 4 grains resting on the base
    bed = write_bed(tmp_path, "bed_tilt", rows, L, z_base=D, H_s=1.5 * D)
    out = tmp_path / "run"
    p = avalanche("--bed", bed, "--profile", "smoke", "--theta", 26, "--out", out, "--set", "t_end=2e-4",
                  "--set", "sample_grains=1e-4", "--set", "sample_fluid=1e-4", "--set", f"settle_time={settle}", "--set", f"solver={solver}")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    run, g, f = load(out)
    assert run["settle_time"] == settle
    if settle:          # t = 0 is the settled bed, not the bed file
        assert (out / "case" / "log.tilt").exists()
    clear = f[(f.t == f.t.max()) & (f.z > 4 * D)]
    assert np.abs(clear.ux).max() < 1e-5, clear.ux.abs().max()
    if solver == "DPMFoam":
        assert np.abs(clear.p_f).max() < 1e-3
