import math

import numpy as np
import pytest

from postproc import fits, model

COS26 = 0.8987940462991670   # cos(26 deg)
TAN26 = 0.4877325885658614   # tan(26 deg)


def test_eq16_hand_value():
    # 0.6 * 9.81 * 1600 * (0.02 - 0.01) * cos 26
    assert model.sigma_zz_hydrostatic(0.01, 0.6, 0.02, 26.0, 2600, 1000, 9.81) == \
        pytest.approx(0.6 * 9.81 * 1600 * 0.01 * COS26, rel=1e-12)
    assert model.sigma_zz_hydrostatic(0.01, 0.6, 0.02, 26.0, 2600, 1000) == pytest.approx(84.6450, rel=1e-5)


def test_eq20_eq23_hand_values_and_darcy_consistency():
    assert model.kozeny_carman_permeability(0.6, 1e-3) == pytest.approx(6.4e-8 / 54.0, rel=1e-12)
    d, H, eta, nu, ed = 6.9e-4, 25 * 6.9e-4, 0.025, 0.6, -0.01
    # p(0) = 150 * 0.025 * 0.36 * H^2 * (-0.01) / (2 * d^2 * 0.064)
    p0 = 150 * 0.025 * 0.36 * H * H * (-0.01) / (2 * d * d * 0.064)
    assert model.pf_profile(0.0, nu, H, ed, d, eta) == pytest.approx(p0, rel=1e-12)
    assert p0 == pytest.approx(-65.918, rel=1e-4)
    assert model.pf_profile(H, nu, H, ed, d, eta) == 0.0
    # Eq. 23 integrates Darcy (Eq. 19) for the relative flux of an affine dilation:
    # grains v_s = -eps_dot z, zero mixture flux -> q = (1-nu)(u_f - v_s) = eps_dot z
    z = np.linspace(0.1 * H, 0.9 * H, 5)
    h = 1e-7
    dpdz = (model.pf_profile(z + h, nu, H, ed, d, eta) - model.pf_profile(z - h, nu, H, ed, d, eta)) / (2 * h)
    np.testing.assert_allclose(dpdz, model.darcy_pressure_gradient(ed * z, nu, d, eta), rtol=1e-6)


def test_eq26_eq28_eq13_eq35_eq37_hand_values():
    assert model.R_from_pressure(-20.0, 100.0) == pytest.approx(1.2)
    # tan 26 / (0.4 + 2 * 0.3 * (0.62 - 0.58))
    assert model.R_model(26.0, 0.4, 2.0, 0.3, 0.62, 0.58) == pytest.approx(TAN26 / 0.424, rel=1e-12)
    assert model.tan_psi_peak(0.62, 2.0, 0.58) == pytest.approx(0.08)
    assert model.t_trig_over_tc(0.62, 2.0, 0.58, 0.05) == pytest.approx(0.004)
    assert model.nu_trig_over_nu0(0.62, 2.0, 0.58, 0.05) == pytest.approx(0.996)
    assert model.t_trig_scaling(0.62, 0.58, 2.0) == pytest.approx(2 * 0.3844 * 0.04 / 0.054872, rel=1e-12)


def test_eq30_hand_value_and_creep_law():
    c, eta, nu0, H, R, d = 150.0, 0.025, 0.62, 0.01725, 1.1, 6.9e-4
    # t_c = c eta nu0 H / (2 d^2 (1-nu0)^3 (rho_s-rho_f) g cos theta)
    tc_hand = 150 * 0.025 * 0.62 * 0.01725 / (2 * 0.1 * 6.9e-4 ** 2 * 0.38 ** 3 * 1600 * 9.81 * COS26)
    tc = model.t_c(nu0, R, H, d, eta, 26.0, 2600, 1000)
    assert tc == pytest.approx(tc_hand, rel=1e-10)
    assert tc == pytest.approx(544.106, rel=1e-5)
    # eps_dot_zz(nu_0) = -1/t_c
    assert model.eps_dot_zz_creep(nu0, R, H, d, eta, 26.0, 2600, 1000) == pytest.approx(-1 / tc, rel=1e-10)
    # Eq. 31 solves d nu/dt = nu eps_dot_zz(nu)
    t = np.linspace(0.0, 0.3 * tc, 7)
    h = 1e-6 * tc
    dnu = (model.nu_creep(t + h, nu0, tc) - model.nu_creep(t - h, nu0, tc)) / (2 * h)
    nu = model.nu_creep(t, nu0, tc)
    np.testing.assert_allclose(dnu, nu * model.eps_dot_zz_creep(nu, R, H, d, eta, 26.0, 2600, 1000), rtol=1e-6)
    assert model.nu_creep(0.0, nu0, tc) == pytest.approx(nu0)
    # small t: Eqs. 32 and 34
    ts = 1e-4 * tc
    assert model.nu_creep(ts, nu0, tc) / nu0 == pytest.approx(1 - ts / tc, abs=10 * (ts / tc) ** 2)
    assert model.eps_zz_creep(ts, nu0, tc) == pytest.approx(model.eps_zz_creep_linear(ts, tc), rel=1e-3)
    assert np.isnan(model.nu_creep(10 * tc, nu0, tc))


def test_eq41_eq42_and_linear_approximation():
    tr = 22.0
    Tr = math.tan(math.radians(tr))
    assert model.mu_star_theta(26.0, 0.4, 0.5, tr) == pytest.approx(0.4 + 0.5 * (TAN26 - Tr), rel=1e-12)
    R = model.R_theta(26.0, 0.4, 0.5, tr, 2.0, 0.3, 0.62, 0.58)
    assert R == pytest.approx(TAN26 / (0.4 + 0.5 * (TAN26 - Tr) + 0.024), rel=1e-12)
    # the paper's linear approximation (Fig. 21): <R> = tan theta / tan theta_r, i.e. Eq. 42
    # with s = 0, mu*(theta_r) = tan theta_r and no dilatancy term (ab = 0)
    assert model.R_theta_linear(26.0, tr) == pytest.approx(TAN26 / Tr, rel=1e-12)
    assert model.R_theta_linear(26.0, tr) == pytest.approx(model.R_theta(26.0, Tr, 0.0, tr, 0.0, 0.3, 0.62, 0.58))
    assert model.R_theta_linear(tr, tr) == pytest.approx(1.0)


def _within(res, name, true, k=3.0):
    assert abs(res[name] - true) < k * res.err(name), (name, res[name], res.err(name), true)
    assert res.err(name) > 0


def test_fit_linear_uncertainty_coverage():
    """The reported 1-sigma error covers the true slope in ~68 % of noisy trials."""
    rng = np.random.default_rng(0)
    x = np.linspace(0, 1, 12)
    hits = 0
    n = 400
    for _ in range(n):
        y = 2.0 * x + 0.5 + 0.1 * rng.normal(size=x.size)
        r = fits.fit_linear(x, y)
        hits += abs(r["slope"] - 2.0) < r.err("slope")
    assert 0.60 < hits / n < 0.76


def test_fit_peak_dilatancy():
    rng = np.random.default_rng(1)
    nu0 = np.linspace(0.59, 0.63, 9)
    y = model.tan_psi_peak(nu0, 2.2, 0.578) + 0.004 * rng.normal(size=nu0.size)
    r = fits.fit_peak_dilatancy(nu0, y)
    _within(r, "a", 2.2)
    _within(r, "nu_star", 0.578)
    # with known per-point errors
    r2 = fits.fit_peak_dilatancy(nu0, y, sigma=np.full(nu0.size, 0.004))
    _within(r2, "a", 2.2)


def test_fit_R_line():
    rng = np.random.default_rng(2)
    nu0 = np.linspace(0.58, 0.63, 6)
    y = 0.42 + 0.6 * (nu0 - 0.575) + 0.003 * rng.normal(size=nu0.size)
    r = fits.fit_R_line(nu0, y, 0.575)
    _within(r, "mu_star", 0.42)
    _within(r, "ab", 0.6)


def test_fit_R_lines_common_slope():
    # three angles with their own mu*, one slope ab; the 24 and 28 deg angles have ONE run
    # each (as in the quick grid) and still get their mu* from the shared slope
    rng = np.random.default_rng(5)
    mu = {24.0: 0.38, 26.0: 0.42, 28.0: 0.47}
    th = np.array([26.0] * 5 + [24.0, 28.0])
    nu0 = np.array([0.58, 0.59, 0.60, 0.61, 0.63, 0.63, 0.63])
    y = np.array([mu[t] for t in th]) + 0.6 * (nu0 - 0.575) + 0.002 * rng.normal(size=th.size)
    r = fits.fit_R_lines(th, nu0, y, 0.575, sigma=np.full(th.size, 0.002))  # absolute errors (3 dof only)
    assert r.extra_angles == [24.0, 26.0, 28.0] and r.dof == 3
    _within(r, "ab", 0.6)
    for t, m in mu.items():
        _within(r, f"mu_star_th{t:g}", m)
    # exact data: exact constants
    y0 = np.array([mu[t] for t in th]) + 0.6 * (nu0 - 0.575)
    r0 = fits.fit_R_lines(th, nu0, y0, 0.575)
    assert r0["ab"] == pytest.approx(0.6, rel=1e-10) and r0["mu_star_th28"] == pytest.approx(0.47, rel=1e-10)
    # no angle with two packing fractions: the slope is not determined
    with pytest.raises(ValueError, match="two packing fractions"):
        fits.fit_R_lines([24.0, 28.0], [0.61, 0.63], [0.5, 0.6], 0.575)


@pytest.mark.parametrize("law", ["linear", "exact"])
def test_fit_tc(law):
    rng = np.random.default_rng(3)
    nu0, tc = 0.62, 5.0
    t = np.linspace(0, 0.5, 200)
    nu = (model.nu_creep_linear if law == "linear" else model.nu_creep)(t, nu0, tc)
    nu = nu + 2e-4 * rng.normal(size=t.size)
    r = fits.fit_tc(t, nu, nu0, law=law)
    _within(r, "t_c", tc)
    e = model.eps_zz_creep_linear(t, tc) + 2e-4 * rng.normal(size=t.size)
    _within(fits.fit_tc_eps(t, e), "t_c", tc)


def test_fit_mu_star_theta():
    rng = np.random.default_rng(4)
    th = np.array([22.0, 24.0, 26.0, 28.0, 30.0])
    tr, s = 21.0, 0.45
    Tr = math.tan(math.radians(tr))
    mu = model.mu_star_theta(th, Tr, s, tr) + 0.002 * rng.normal(size=th.size)
    r = fits.fit_mu_star_theta(th, mu, theta_r_deg=tr)   # theta_r given: only s is free
    assert r.names == ["s"] and r.dof == th.size - 1
    _within(r, "s", s)
    assert r["mu_star_r"] == Tr
    # a line through (tan theta_r, tan theta_r): data generated with another mu*(theta_r)
    # are fitted with the repose value, not with their own intercept
    r2 = fits.fit_mu_star_theta(th, model.mu_star_theta(th, Tr + 0.05, s, tr), theta_r_deg=tr)
    assert r2["mu_star_r"] == Tr and r2["s"] != pytest.approx(s, abs=0.01)
    r = fits.fit_mu_star_theta(th, mu)   # theta_r fitted with mu*(theta_r) = tan theta_r
    _within(r, "s", s)
    _within(r, "theta_r_deg", tr)


def test_fit_trigger_scaling_and_prefactor():
    rng = np.random.default_rng(5)
    nu0 = np.array([0.60, 0.605, 0.61, 0.615, 0.62, 0.625, 0.63])
    tt = model.t_trig_scaling(nu0, 0.58, 0.02) * (1 + 0.03 * rng.normal(size=nu0.size))
    _within(fits.fit_trigger_scaling(nu0, tt, 0.58), "K", 0.02)
    eps = 0.05 + 0.01 * rng.random(nu0.size)
    y = model.t_trig_over_tc(nu0, 2.0, 0.58, eps) + 2e-4 * rng.normal(size=nu0.size)
    r = fits.fit_trigger_prefactor(nu0, y, eps)
    _within(r, "a", 2.0)
    _within(r, "nu_star", 0.58)
    _within(fits.fit_trigger_prefactor(nu0, y, eps, nu_star=0.58), "a", 2.0)


def test_fit_R_theta():
    rng = np.random.default_rng(6)
    th = np.array([22.0, 24.0, 26.0, 28.0, 30.0, 32.0])
    args = dict(theta_r_deg=21.0, a=2.0, b=0.3, nu0=0.62, nu_star=0.58)
    R = model.R_theta(th, 0.38, 0.5, **{k: v for k, v in args.items()})
    R = R + 0.002 * rng.normal(size=th.size)
    r = fits.fit_R_theta(th, R, mu_star_r=0.38, **args)
    _within(r, "s", 0.5)
    r = fits.fit_R_theta(th, R, **args)
    _within(r, "s", 0.5)
    _within(r, "mu_star_r", 0.38)


def test_creep_time_weakening_reduces_to_eq31_and_is_faster():
    # ab = 0: R constant, so the time to reach nu_1 is Eq. 31 inverted,
    # t = (1 - nu_0) t_c / (2 nu_0) (1 - ((1 - nu_0) / (1 - nu_1))^2)
    kw = dict(H_s=25 * 6.9e-4, d=6.9e-4, eta=0.025, rho_s=2600.0, rho_f=1000.0)
    nu0, nu1, th, mu = 0.629, 0.60, 26.0, np.tan(np.deg2rad(24.5))
    R = np.tan(np.deg2rad(th)) / mu
    tc = model.t_c(nu0, R, theta_deg=th, **kw)
    exact = (1 - nu0) * tc / (2 * nu0) * (1 - ((1 - nu0) / (1 - nu1)) ** 2)
    t = model.creep_time_weakening(nu0, nu1, th, mu, 0.0, 0.57, **kw)
    assert t == pytest.approx(exact, rel=1e-8)
    assert model.nu_creep(t, nu0, tc) == pytest.approx(nu1, abs=1e-9)
    # a strength falling towards nu* means more suction, faster creep: shorter than R fixed at nu_0
    ab = (mu - np.tan(np.deg2rad(16.0))) / (nu0 - 0.57)
    t_w = model.creep_time_weakening(nu0, nu1, th, mu - ab * (nu0 - 0.57), ab, 0.57, **kw)
    assert 0.2 * exact < t_w < exact
    # a packing that holds the slope dry is refused (no drainage-limited creep)
    with pytest.raises(ValueError, match="R"):
        model.creep_time_weakening(nu0, nu1, 20.0, mu, 0.0, 0.57, **kw)
