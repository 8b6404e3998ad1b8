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
    sr = ob.strain_rates(grains, meta, height="centroid")
    np.testing.assert_allclose(sr["eps_dot_zx"], gd, rtol=1e-10)
    np.testing.assert_allclose(sr["eps_dot_zz"], ed, rtol=1e-10)
    np.testing.assert_allclose(sr["tan_psi"], -ed / gd, rtol=1e-10)
    np.testing.assert_allclose(sr["eps_zx"], gd * sr["t"], rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(sr["eps_zz"], ed * sr["t"], rtol=1e-10, atol=1e-15)
    # the paper's normalisation by H_s (Eq. 1) is the default: same tan psi, rates smaller by
    # z_top / H_s (~8 % for the 4 d top slice of a 25 d bed)
    sr2 = ob.strain_rates(grains, meta)
    np.testing.assert_allclose(sr2["tan_psi"], sr["tan_psi"], rtol=1e-10)
    np.testing.assert_allclose(sr2["eps_dot_zx"], gd * sr["z_top"] / meta["H_s"], rtol=1e-10)
    assert 0.9 < float(np.mean(sr["z_top"] / meta["H_s"])) < 0.94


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
    # all normals at 30 deg below the x axis (downslope and down): theta_c = 30 in the paper's
    # convention (from +x towards -z); the mirror image, 30 deg above, is 150
    th = np.deg2rad(30)
    f = ob.fabric_xz(np.full(5, np.cos(th)), np.full(5, -np.sin(th)))
    assert f["theta_c"] == pytest.approx(30.0) and f["a_c"] == pytest.approx(2.0)
    f = ob.fabric_xz(np.full(5, np.cos(th)), np.full(5, np.sin(th)))
    assert f["theta_c"] == pytest.approx(150.0)


def test_shear_fabric_and_stress_directions_are_the_papers():
    """A bed sheared downslope (v_x growing with z) is compressed along (1, 0, -1): contacts
    gather along that axis and carry the major stress. The paper reports theta_c and
    theta_sigma of 42-45 deg during creep; an angle counted towards +z gives 135 (the mirror
    image, what observables gave before). Normals: 40 % along the compression axis (spread
    0.15), the rest isotropic; compressive forces fn = 1 N along them, branch = 2 r n: both
    directions within 3 deg of 45, far from 135."""
    rng = np.random.default_rng(11)
    n = 4000
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1)[:, None]
    k = rng.random(n) < 0.4
    u = np.array([1.0, 0.0, -1.0]) / np.sqrt(2) + 0.15 * rng.normal(size=(k.sum(), 3))
    u *= np.sign(rng.random(k.sum()) - 0.5)[:, None]
    v[k] = u / np.linalg.norm(u, axis=1)[:, None]
    f = ob.fabric_xz(v[:, 0], v[:, 2])
    assert abs(f["theta_c"] - 45.0) < 3.0 and f["a_c"] > 0.3, f
    c = _contacts([[0.0, i, i + n, *v[i], 1.0, 0, 0, 0, *(1e-3 * v[i])] for i in range(n)])
    p = ob.principal_direction_xz(ob.granular_stress(c, 1e-6))
    assert abs(p["theta"] - 45.0) < 3.0, p


def test_friction_sign_downslope_loading():
    """Grain 2 rests on grain 1 (branch +z) and is pushed downslope: the contact force on 2 by
    1 is fn up and friction upslope (-x), |ft| = 0.3 fn. Compression positive: sigma_zz > 0,
    sigma_xz < 0, and mu = -sigma_xz / sigma_zz = +0.3 (tan theta of the loading)."""
    grains = pd.DataFrame({"t": 0.0, "id": [1, 2], "fixed": [False, False]})
    c = _contacts([[0.0, 1, 2, 0, 0, 1, 2.0, -0.6, 0, 0, 0, 0, 1e-3]])
    meta = {"L_x": 1e-3, "L_y": 1e-3, "z_base": 0.0, "H_s": 1e-2, "d_mean": 1e-3}
    st = ob.stress_series(c, grains, meta)
    assert st["sigma_zz"][0] > 0 and st["sigma_xz"][0] < 0
    assert st["mu"][0] == pytest.approx(0.3)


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
    # rotated from n towards t by atan(ft/f)/2; n is 45 deg above +x, i.e. 135 deg in the
    # paper's convention (from +x towards -z), and t turns it further up: 135 - atan/2
    expected = 135.0 - 0.5 * np.degrees(np.arctan(ft / f))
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
