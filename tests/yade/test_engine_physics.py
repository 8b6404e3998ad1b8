"""LBMFluidEngine in YADE against the core alone and against momentum conservation."""
import numpy as np


def test_settling_sphere_matches_core(run_yade):
    """A sphere settling in a periodic box reaches the same terminal velocity in YADE (engine,
    10 DEM steps per fluid step, buoyancy added by the engine) as with the core alone
    integrated in Python. Tolerance 2% (issue 4): the two differ only by the sub-cycling
    (force held over 10 DEM steps) and the integration scheme, both O(dt) effects on the
    transient, not on the steady state."""
    r = run_yade("yade_settling.py", 400)
    assert r["fluidSteps"] == 400
    vt_y, vt_c = r["vt_yade"], r["vt_core"]
    assert vt_c < 0 and vt_y < 0
    # terminal: the last fifth is steady to 0.5% (it is a plateau, not still accelerating)
    vz = np.array(r["vz_core"])
    assert abs(vz[-1] - vz[-80]) < 5e-3 * abs(vt_c)
    assert abs(vt_y - vt_c) <= 0.02 * abs(vt_c), (vt_y, vt_c)
    # sanity against Stokes: the periodic images (solid fraction 0.066) slow it, never speed it up
    stokes = 2 / 9 * 1600 * 9.81 * (4e-4) ** 2 / 0.025
    assert 0.2 * stokes < abs(vt_c) < stokes


def test_fixed_bed_momentum_balance(run_yade):
    """Fully periodic fluid driven by a body force through fixed grains: in steady state
    the hydrodynamic force on the grains equals fluid mass x acceleration. Tolerance 1%
    (issue 4); after 3000 steps (~12 viscous times of the 16-node box) the transient is
    below 1e-3 and the residual is the compressibility of the fluid mass (density varies
    by < 1e-3)."""
    r = run_yade("yade_fixed_bed.py", 3000)
    drive = r["rho"] * r["fluid_volume"] * r["accel"]
    fx, fy, fz = r["F_grains"]
    assert abs(fx - drive) <= 0.01 * drive, (fx, drive)
    assert abs(fy) <= 0.01 * drive and abs(fz) <= 0.01 * drive
    assert r["mean_ux"] > 0


def test_fluid_threads(run_yade):
    """LBMFluidEngine.threads sets the fluid's OpenMP threads (YADE itself runs 1 without -j):
    the startup log names 2 threads for threads = 2; an engine with threads = 0 built after it
    gets YADE's count again (the setting is scoped to the fluid calls); the forces of 1 and 2
    threads agree to round-off (the per-thread sums are added in another order: tolerance
    1e-12 relative, the sums being of O(1e4) link terms of similar size); threads < 0 is an
    error naming the parameter; the attribute is not written into saved scenes."""
    r = run_yade("yade_threads.py", 100)
    assert (r["threads1"], r["threads2"], r["threads0"]) == (1, 2, 1), r
    F1, F2, F0 = (np.array(r[k]) for k in ("F1", "F2", "F0"))
    assert F1[0] > 0
    np.testing.assert_allclose(F2, F1, rtol=1e-12, atol=1e-12 * abs(F1[0]))
    np.testing.assert_array_equal(F0, F1)
    assert "threads = -1 must be >= 0" in r["bad"], r["bad"]
    # not saved with the scene: adding a saved attribute shifts YADE's serialization, and a
    # checkpoint written before it then fails to load (measured: O.load of an older
    # checkpoint scene raised "basic_string::_M_replace_aux")
    assert r["saved_machWarn"] and not r["saved_threads"], r
    # linksPerNode: not saved either (same reason), and it reaches the fluid
    assert not r["saved_linksPerNode"], r
    assert "half-way bounce-back per node" in r["log_lpn1"] and "per node" not in r["log_lpn0"], r["log_lpn1"]
    Fs, Fp = np.array(r["F_lpn0"]), np.array(r["F_lpn1"])
    assert Fs[0] > 0
    np.testing.assert_allclose(Fp, Fs, rtol=0, atol=1e-9 * abs(Fs[0]))   # fixed spheres: round-off
