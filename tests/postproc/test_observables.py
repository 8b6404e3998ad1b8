import numpy as np
import pandas as pd
import pytest

from postproc import observables as ob
from postproc import synthetic


@pytest.fixture(scope="module")
def affine_run(tmp_path_factory):
    """Affine motion v_x = gamma_dot h, v_z = -eps_dot h with constant rates."""
    meta = synthetic.base_meta(nu_0=0.6)
    gd, ed = 0.8, 0.02

    def hist(t):
        return np.full_like(t, gd), np.full_like(t, ed), np.full_like(t, -ed / gd), 0.0

    folder = tmp_path_factory.mktemp("affine")
    m = synthetic.make_run(str(folder), meta, t_end=0.05, dt=5e-3, history=hist,
                           with_contacts=False, with_fluid=False)
    grains = pd.read_parquet(folder / "grains.parquet")
    return m, grains, gd, ed


def test_affine_strain_rates_and_dilatancy(affine_run):
    meta, grains, gd, ed = affine_run
    sr = ob.strain_rates(grains, meta)
    np.testing.assert_allclose(sr["eps_dot_zx"], gd, rtol=1e-10)
    np.testing.assert_allclose(sr["eps_dot_zz"], ed, rtol=1e-10)
    np.testing.assert_allclose(sr["tan_psi"], -ed / gd, rtol=1e-10)
    np.testing.assert_allclose(sr["eps_zx"], gd * sr["t"], rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(sr["eps_zz"], ed * sr["t"], rtol=1e-10, atol=1e-15)
    # the paper's literal normalisation by H_s: same tan psi, rates smaller by z_top/H_s
    sr2 = ob.strain_rates(grains, meta, height="H_s")
    np.testing.assert_allclose(sr2["tan_psi"], sr["tan_psi"], rtol=1e-10)
    np.testing.assert_allclose(sr2["eps_dot_zx"], gd * sr["z_top"] / meta["H_s"], rtol=1e-10)


def test_affine_profiles_and_cm(affine_run):
    meta, grains, gd, ed = affine_run
    pr = ob.profiles(grains, meta, step=meta["d_mean"])
    ok = pr["nu"] > 0
    np.testing.assert_allclose(pr.loc[ok, "vx"], gd * pr.loc[ok, "z_mean"], rtol=1e-10)
    np.testing.assert_allclose(pr.loc[ok, "vz"], -ed * pr.loc[ok, "z_mean"], rtol=1e-10)
    cm = ob.centre_of_mass_velocity(grains, meta)
    m = grains[(~grains.fixed) & (grains.t == 0)]
    h = m.z - meta["z_base"]
    expected = gd * np.sum(m.r ** 3 * h) / np.sum(m.r ** 3)
    assert cm["vx_cm"][0] == pytest.approx(expected, rel=1e-10)
    assert cm["vx_mid"][0] == pytest.approx(gd * meta["H_s"] / 2, rel=0.05)


def test_global_packing_fraction_follows_compaction(affine_run):
    meta, grains, gd, ed = affine_run
    nu = ob.global_packing_fraction(grains, meta)
    # bed built with exactly nu_0 of solid inside [0, H_s]
    assert nu["nu"][0] == pytest.approx(meta["nu_0"], rel=2e-3)
    # compaction at eps_dot: nu(t) = nu_0 exp(eps_dot t) (all solid stays in the bed)
    np.testing.assert_allclose(nu["nu"], nu["nu"][0] * np.exp(ed * nu["t"]), rtol=2e-3)


def test_trigger_time_with_noise():
    """tan psi = A sin(pi t / t0) until 1.25 t0 (crosses 0 at t0 with a finite slope,
    as after a trigger), then relaxes to 0, plus white noise sigma = 0.1 A,
    sampled every 1 ms. Median-of-9 noise ~ 1.25 sigma / 3 = 0.042 A; the crossing
    slope is pi A / t0, so one noise sigma shifts the crossing by
    0.042 t0 / pi = 5 ms (t0 = 0.4 s). Tolerance: 4 such sigmas = 20 ms."""
    t0, A = 0.4, 0.1
    t = np.arange(0, 1.0, 1e-3)
    t1 = 1.25 * t0
    clean = np.where(t < t1, A * np.sin(np.pi * t / t0),
                     A * np.sin(np.pi * t1 / t0) * np.exp(-(t - t1) / 0.05))
    errs = []
    for seed in range(20):
        rng = np.random.default_rng(seed)
        res = ob.trigger_time(t, clean + 0.1 * A * rng.normal(size=len(t)))
        errs.append(res["t_trig"] - t0)
        assert res["t_onset"] < t0 / 2
    errs = np.asarray(errs)
    assert np.all(np.abs(errs) < 0.020), errs
    # loose bed: never dilates -> no trigger
    assert np.isnan(ob.trigger_time(t, -0.05 + 0.001 * np.sin(t))["t_trig"])


def test_trigger_failure_vs_arrest():
    """The same tan psi history (dilation, psi back through zero at t0 = 0.1 s, noise as in
    test_trigger_time_with_noise) with two shear-rate histories: a failure, where the shear
    rate grows after t0 (as the synthetic creep_history), and an arrest, where the slip stops
    (shear rate decaying with a 5 ms time constant after t0, as the dense quick bed's first
    slip). The first must be reported as flowing on, the second as arrested; with no shear
    rate the check is not made (NaN). The decision compares the median over the creep phase
    (onset to t_trig: g0) with the median over 9 samples from 4 after it, against flow_ratio 0.5: the
    failure's ratio is >= 1, the arrest's at most exp(-(4 + 4 - 3) ms / 5 ms) = 0.37 even when
    the noisy t_trig leads t0 by 3 ms (the filter's spread here: -3.0 .. +2.0 ms over these
    seeds), so 10 % noise flips neither."""
    t0, A = 0.1, 0.1
    t = np.arange(0, 0.4, 1e-3)
    t1 = 1.25 * t0
    psi = np.where(t < t1, A * np.sin(np.pi * t / t0), A * np.sin(np.pi * t1 / t0) * np.exp(-(t - t1) / 0.05))
    g0 = 0.5  # 1/s during the slip
    fail = np.where(t < t0, g0, g0 + 40.0 * (t - t0))
    arrest = np.where(t < t0, g0, g0 * np.exp(-(t - t0) / 0.005))
    for seed in range(10):
        rng = np.random.default_rng(seed)
        noisy = psi + 0.1 * A * rng.normal(size=len(t))
        n = 1.0 + 0.1 * rng.normal(size=len(t))
        rf = ob.trigger_time(t, noisy, shear_rate=fail * n)
        ra = ob.trigger_time(t, noisy, shear_rate=arrest * n)
        assert abs(rf["t_trig"] - t0) < 0.02 and rf["flows_after"] == 1.0
        assert ra["t_trig"] == rf["t_trig"] and ra["flows_after"] == 0.0
    assert np.isnan(ob.trigger_time(t, psi)["flows_after"])
    # a slip that stops dead at 60 ms (the thick dense bed at 35 deg): afterwards the rates are
    # ~1e-3 of the slip's and tan psi, their ratio, is noise (0.5 A) around a mean that decays
    # over 20 ms, so psi crosses zero 10-40 ms after the stop, when the 9 samples before the
    # crossing are all from after the stop: the bed must still be judged arrested (against
    # the creep phase, not against those samples)
    for seed in range(10):
        rng = np.random.default_rng(100 + seed)
        stop = t >= 0.06
        psi2 = np.where(stop, A * (np.exp(-(t - 0.06) / 0.02) - 0.3) + 0.5 * A * rng.normal(size=len(t)), A)
        g2 = np.where(stop, 1e-3 * g0 * (1 + 0.3 * rng.normal(size=len(t))), g0)
        r2 = ob.trigger_time(t, psi2, shear_rate=g2)
        assert r2["t_trig"] > 0.06 + 0.009 and r2["flows_after"] == 0.0, r2
    # no trigger (loose bed): no decision either
    assert np.isnan(ob.trigger_time(t, -0.05 + 0.001 * np.sin(t), shear_rate=fail)["flows_after"])


def test_trigger_ignores_tan_psi_at_rest():
    """A dense bed's slip (dilation to 0.1 s, then the slip stops and psi decays through zero
    as in test_trigger_failure_vs_arrest) followed from 0.2 s by a long rest, where the shear
    rate is 1e-5 of the slip's and tan psi, their noise ratio, swings by +-20 A (the thick dense
    bed at 26 deg between slips: filtered tan psi 6 at rest against a creep peak of 0.75): the
    trigger must still be the slip's end (between the stop and the rest), judged an arrest,
    with tan_psi_max the slip's (within 30 %). Without the shear rate the rest's noise takes
    the maximum (the reason for the restriction)."""
    A, g0 = 0.1, 0.5
    t = np.arange(0, 0.6, 1e-3)
    for seed in range(10):
        rng = np.random.default_rng(200 + seed)
        n = rng.normal(size=len(t))
        psi = np.where(t < 0.1, A * np.sin(0.5 * np.pi * t / 0.1),
                       A * (np.exp(-(t - 0.1) / 0.02) - 0.3)) + 0.1 * A * n
        rest = t >= 0.2
        psi[rest] = 20 * A * rng.standard_cauchy(size=rest.sum()).clip(-50, 50)
        g = np.where(t < 0.1, g0, np.where(rest, 1e-5 * g0, 1e-3 * g0)) * (1 + 0.1 * rng.normal(size=len(t)))
        r = ob.trigger_time(t, psi, shear_rate=g)
        assert 0.1 < r["t_trig"] < 0.2 and r["flows_after"] == 0.0, r
        assert r["tan_psi_max"] == pytest.approx(A, rel=0.3), r
    r0 = ob.trigger_time(t, psi)
    assert r0["tan_psi_max"] > 2 * A, r0


def test_trigger_skips_a_crossing_followed_by_a_stop():
    """Step 5 of trigger_time: a dense bed dilates and flows (psi = A), psi crosses zero at
    0.3 s while it still flows, the bed nearly stops at 0.45-0.5 s (shear rate 0.04 of its
    creep rate: the 6 d 0.62 bed at 26 deg, eta/10, at 0.56-0.58 s), dilates again and crosses
    zero for good at 0.8 s, flowing to the end. The trigger is the second crossing (within the
    9-sample filter's 5 ms), judged a failure; with a slowdown to 0.3 of the creep rate instead
    of a stop (above arrest_ratio = 0.1) it stays the first; arrest_ratio = 0 gives the first."""
    A, g0 = 0.1, 0.5
    t = np.arange(0, 1.0, 1e-3)
    psi = np.select([t < 0.3, t < 0.5, t < 0.8], [A, -A, A], -0.3 * A)
    for seed in range(10):
        rng = np.random.default_rng(300 + seed)
        noisy = psi + 0.1 * A * rng.normal(size=len(t))
        n = 1.0 + 0.1 * rng.normal(size=len(t))
        dip = (t >= 0.45) & (t < 0.5)
        stop = np.where(dip, 0.04 * g0, g0) * n
        slow = np.where(dip, 0.3 * g0, g0) * n
        r = ob.trigger_time(t, noisy, shear_rate=stop)
        assert abs(r["t_trig"] - 0.8) < 0.005 and r["flows_after"] == 1.0, r
        for kw, g in (({}, slow), ({"arrest_ratio": 0.0}, stop)):
            r1 = ob.trigger_time(t, noisy, shear_rate=g, **kw)
            assert abs(r1["t_trig"] - 0.3) < 0.005 and r1["flows_after"] == 1.0, (kw, r1)
        # the same record with the bed stopping for good at 0.9 s: no crossing is followed by
        # flow to the end, so the first is returned, judged an arrest (it stopped later)
        ends = np.where(t >= 0.9, 1e-4 * g0, stop)
        r2 = ob.trigger_time(t, noisy, shear_rate=ends)
        assert abs(r2["t_trig"] - 0.3) < 0.005 and r2["flows_after"] == 0.0, r2


def test_values_at():
    v = ob.values_at([0, 1, 2], {"nu": [0.6, 0.59, 0.58]}, 1.5)
    assert v["nu"] == pytest.approx(0.585)


def test_fabric_isotropic_and_vertical():
    """Isotropic unit normals: (F_xx - F_zz) and 2 F_xz have variance 4/(15 N) each
    and F_xx + F_zz ~ 2/3, so a_c ~ 3 sqrt(D1^2 + D2^2) is Rayleigh distributed with
    scale sqrt(12 / (5 N)). P(a_c > 5 scale) = exp(-12.5) ~ 4e-6: tolerance 5 scale."""
    N = 20000
    rng = np.random.default_rng(3)
    v = rng.normal(size=(N, 3))
    v /= np.linalg.norm(v, axis=1)[:, None]
    f = ob.fabric_xz(v[:, 0], v[:, 2])
    assert f["a_c"] < 5 * np.sqrt(12 / (5 * N))
    # mean a_c over trials matches the Rayleigh mean scale sqrt(pi/2)
    N2 = 500
    acs = []
    for k in range(200):
        w = rng.normal(size=(N2, 3))
        w /= np.linalg.norm(w, axis=1)[:, None]
        acs.append(ob.fabric_xz(w[:, 0], w[:, 2])["a_c"])
    assert np.mean(acs) == pytest.approx(np.sqrt(12 / (5 * N2)) * np.sqrt(np.pi / 2), rel=0.1)
    f = ob.fabric_xz(np.zeros(10), np.where(np.arange(10) % 2, 1.0, -1.0))
    assert f["a_c"] == pytest.approx(2.0) and f["theta_c"] == pytest.approx(90.0)
    # all normals at 30 deg in the xz plane
    th = np.deg2rad(30)
    f = ob.fabric_xz(np.full(5, np.cos(th)), np.full(5, np.sin(th)))
    assert f["theta_c"] == pytest.approx(30.0) and f["a_c"] == pytest.approx(2.0)


def _contacts(rows):
    cols = ["t", "id1", "id2", "nx", "ny", "nz", "fn", "ftx", "fty", "ftz", "lx", "ly", "lz"]
    return pd.DataFrame(rows, columns=cols)


def test_stress_two_grains_pressed():
    """Two grains of radius r along z pressed by f: sigma = f (x) l / V, only
    sigma_zz = 2 r f / V, major direction 90 deg."""
    r, f, V = 0.5e-3, 2.0, 1e-8
    c = _contacts([[0.0, 1, 2, 0, 0, 1, f, 0, 0, 0, 0, 0, 2 * r]])
    S = ob.granular_stress(c, V)
    expected = np.zeros((3, 3))
    expected[2, 2] = f * 2 * r / V
    np.testing.assert_allclose(S, expected)
    assert ob.principal_direction_xz(S)["theta"] == pytest.approx(90.0)
    # oblique contact at 45 deg in xz with a tangential force
    n = np.array([1, 0, 1]) / np.sqrt(2)
    tdir = np.array([-1, 0, 1]) / np.sqrt(2)
    ft = 0.5
    lv = 2 * r * n
    c = _contacts([[0.0, 1, 2, *n, f, *(ft * tdir), *lv]])
    S = ob.granular_stress(c, V)
    np.testing.assert_allclose(S, np.outer(f * n + ft * tdir, lv) / V, atol=1e-12)
    # symmetric part in the (n, t) basis: 2r [[f, ft/2], [ft/2, 0]] -> major axis
    # rotated from n towards t by atan(ft/f)/2
    expected = 45.0 + 0.5 * np.degrees(np.arctan(ft / f))
    assert ob.principal_direction_xz(S)["theta"] == pytest.approx(expected)


def test_coordination_and_series():
    grains = pd.DataFrame({"t": 0.0, "id": [0, 1, 2, 3], "fixed": [True, False, False, False]})
    c = _contacts([[0.0, 1, 2, 0, 0, 1, 1.0, 0, 0, 0, 0, 0, 1e-3],   # mobile-mobile: 2
                   [0.0, 0, 1, 0, 0, 1, 1.0, 0, 0, 0, 0, 0, 1e-3],   # base-mobile: 1
                   [0.0, 2, 3, 0, 0, 1, 0.0, 0, 0, 0, 0, 0, 1e-3]])  # fn = 0: not counted
    z = ob.coordination_number(c, grains)
    assert z["Z"][0] == pytest.approx(3 / 3)
    meta = {"L_x": 1e-3, "L_y": 1e-3, "z_base": 0.0, "H_s": 1e-2, "d_mean": 1e-3}
    st = ob.stress_series(c, grains, meta)
    assert st["sigma_zz"][0] == pytest.approx(2 * 1e-3 / 1e-8)
    fs = ob.fabric_series(c, grains)
    assert fs["a_c"][0] == pytest.approx(2.0)


def test_inertial_number():
    assert ob.inertial_number(2.0, 100.0, 1e-6, 1e-3) == pytest.approx(2.0 * np.sqrt(1e-6 / 0.1))
