"""Fits of the model constants (docs/physics.md section 7) with uncertainties, numpy only.

All fits are least squares. Uncertainties are standard errors from the covariance
matrix: with ``sigma`` given (per-point standard deviations) cov = (J^T W J)^-1
(absolute errors); without it, the residual variance is used,
cov = s^2 (J^T J)^-1 with s^2 = RSS / (n - p) (the scatter of the data sets the
error bar). J is the Jacobian at the optimum (exact for linear models, central
differences otherwise). Fitted constants are outputs, never typed-in inputs.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import model

__all__ = ["FitResult", "fit_curve", "fit_linear", "fit_peak_dilatancy", "fit_R_line", "fit_R_lines",
           "fit_tc", "fit_tc_eps", "fit_mu_star_theta", "fit_trigger_scaling",
           "fit_trigger_prefactor", "fit_R_theta"]


@dataclass
class FitResult:
    names: list[str]
    values: np.ndarray
    cov: np.ndarray
    rss: float
    dof: int
    extra: dict = field(default_factory=dict)

    @property
    def errors(self) -> np.ndarray:
        return np.sqrt(np.clip(np.diag(self.cov), 0, None))

    def __getitem__(self, name):
        if name in self.extra:
            return self.extra[name][0]
        return float(self.values[self.names.index(name)])

    def err(self, name) -> float:
        if name in self.extra:
            return self.extra[name][1]
        return float(self.errors[self.names.index(name)])

    def as_dict(self) -> dict:
        d = {n: float(v) for n, v in zip(self.names, self.values)}
        d |= {n + "_err": float(e) for n, e in zip(self.names, self.errors)}
        for k, (v, e) in self.extra.items():
            d[k], d[k + "_err"] = float(v), float(e)
        d["rss"], d["dof"] = self.rss, self.dof
        return d


def _jacobian(f, x, p, eps=1e-6):
    p = np.asarray(p, float)
    J = np.empty((len(np.atleast_1d(f(x, *p))), len(p)))
    for k in range(len(p)):
        h = eps * max(abs(p[k]), 1e-8)
        pp, pm = p.copy(), p.copy()
        pp[k] += h
        pm[k] -= h
        J[:, k] = (f(x, *pp) - f(x, *pm)) / (2 * h)
    return J


def fit_curve(f, x, y, p0, sigma=None, names=None, max_iter=200, tol=1e-12) -> FitResult:
    """Levenberg-Marquardt least squares of y ~ f(x, *p). ``sigma``: per-point
    standard deviations (absolute), or None (errors scaled by the residuals)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    w = np.ones_like(y) if sigma is None else 1.0 / np.asarray(sigma, float) ** 2
    sw = np.sqrt(w)
    p = np.asarray(p0, float).copy()
    lam = 1e-3

    def cost(q):
        r = (y - f(x, *q)) * sw
        return float(r @ r)

    c = cost(p)
    for _ in range(max_iter):
        J = _jacobian(f, x, p) * sw[:, None]
        r = (y - f(x, *p)) * sw
        A = J.T @ J
        g = J.T @ r
        improved = False
        for _ in range(30):
            dp = np.linalg.solve(A + lam * np.diag(np.diag(A) + 1e-300), g)
            pn = p + dp
            cn = cost(pn)
            if np.isfinite(cn) and cn <= c:
                improved = True
                break
            lam *= 10.0
        if not improved:
            break
        lam = max(lam / 10.0, 1e-12)
        done = abs(c - cn) <= tol * max(c, 1e-300) or np.all(np.abs(dp) <= 1e-12 * (np.abs(p) + 1e-300))
        p, c = pn, cn
        if done:
            break
    J = _jacobian(f, x, p) * sw[:, None]
    dof = len(y) - len(p)
    cov = np.linalg.pinv(J.T @ J)
    if sigma is None:
        cov = cov * (c / dof if dof > 0 else np.inf)
    names = list(names) if names is not None else [f"p{i}" for i in range(len(p))]
    return FitResult(names, p, cov, c, dof)


def fit_linear(x, y, sigma=None) -> FitResult:
    """y = slope x + intercept, exact linear least squares (names slope, intercept)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    w = np.ones_like(y) if sigma is None else 1.0 / np.asarray(sigma, float) ** 2
    X = np.column_stack([x, np.ones_like(x)])
    A = X.T @ (X * w[:, None])
    p = np.linalg.solve(A, X.T @ (w * y))
    res = y - X @ p
    rss = float(np.sum(w * res ** 2))
    dof = len(y) - 2
    cov = np.linalg.inv(A)
    if sigma is None:
        cov = cov * rss / dof
    return FitResult(["slope", "intercept"], p, cov, rss, dof)


def fit_peak_dilatancy(nu0, tan_psi_plus, sigma=None) -> FitResult:
    """Eq. 13: tan psi+ = a (nu_0 - nu*). Returns a, nu_star."""
    lin = fit_linear(nu0, tan_psi_plus, sigma)
    a0 = lin.values[0]
    p0 = [a0, -lin.values[1] / a0]
    return fit_curve(lambda x, a, ns: model.tan_psi_peak(x, a, ns), nu0, tan_psi_plus,
                     p0, sigma, ["a", "nu_star"])


def fit_R_line(nu0, tan_theta_over_R, nu_star, sigma=None) -> FitResult:
    """Eq. 28 rearranged: tan(theta)/<R> = mu* + (a b)(nu_0 - nu*), with nu* from
    fit_peak_dilatancy. Returns mu_star, ab (slope)."""
    x = np.asarray(nu0, float) - nu_star
    lin = fit_linear(x, tan_theta_over_R, sigma)
    return FitResult(["ab", "mu_star"], lin.values, lin.cov, lin.rss, lin.dof)


def fit_R_lines(theta_deg, nu0, tan_theta_over_R, nu_star, sigma=None) -> FitResult:
    """Eq. 28 over several angles at once: tan(theta)/<R> = mu*(theta) + (a b)(nu_0 - nu*),
    one mu* per angle and ONE slope a b (a and b are material constants, only mu* depends on
    theta), exact linear least squares. An angle with a single run still gets its mu* as
    long as some angle has two packing fractions (the slope is shared). Names: "ab", then
    "mu_star_th<theta:g>" per angle in increasing theta (FitResult.extra["angles"] lists them).
    Raises ValueError if the slope is not determined (no angle with two distinct nu_0)."""
    th = np.asarray(theta_deg, float)
    x = np.asarray(nu0, float) - nu_star
    y = np.asarray(tan_theta_over_R, float)
    angles = sorted(set(th.tolist()))
    X = np.zeros((len(y), 1 + len(angles)))
    X[:, 0] = x
    for k, a in enumerate(angles):
        X[th == a, 1 + k] = 1.0
    if np.linalg.matrix_rank(X) < X.shape[1]:
        raise ValueError("Eq. 28: the common slope a b needs two packing fractions at one angle at least")
    w = np.ones_like(y) if sigma is None else 1.0 / np.asarray(sigma, float) ** 2
    A = X.T @ (X * w[:, None])
    p = np.linalg.solve(A, X.T @ (w * y))
    rss = float(np.sum(w * (y - X @ p) ** 2))
    dof = len(y) - X.shape[1]
    cov = np.linalg.inv(A)
    if sigma is None:
        cov = cov * (rss / dof if dof > 0 else np.nan)
    names = ["ab"] + [f"mu_star_th{a:g}" for a in angles]
    r = FitResult(names, p, cov, rss, dof)
    r.extra_angles = angles
    return r


def fit_tc(t, nu, nu0, law: str = "linear", sigma=None) -> FitResult:
    """t_c (s) from the creep of nu(t). law='linear': Eq. 32, nu/nu_0 = 1 - t/t_c
    (fit of the slope through (0, 1)); law='exact': Eq. 31. Pass only the creep
    window (t from the tilt to the trigger)."""
    t = np.asarray(t, float)
    nu = np.asarray(nu, float)
    if law == "linear":
        y = nu / nu0
        k0 = max(np.sum(t * (1 - y)) / np.sum(t * t), 1e-12)
        s = None if sigma is None else np.asarray(sigma, float) / nu0
        return fit_curve(lambda x, tc: model.nu_creep_linear(x, 1.0, tc), t, y, [1.0 / k0], s,
                         ["t_c"])
    if law == "exact":
        k0 = max(np.sum(t * (nu0 - nu)) / (nu0 * np.sum(t * t)), 1e-12)
        return fit_curve(lambda x, tc: model.nu_creep(x, nu0, tc), t, nu, [1.0 / k0], sigma,
                         ["t_c"])
    raise ValueError("law must be 'linear' or 'exact'")


def fit_tc_eps(t, eps_zz, sigma=None) -> FitResult:
    """Eq. 34: eps_zz = -t / t_c over the creep window."""
    t = np.asarray(t, float)
    e = np.asarray(eps_zz, float)
    k0 = max(-np.sum(t * e) / np.sum(t * t), 1e-12)
    return fit_curve(lambda x, tc: model.eps_zz_creep_linear(x, tc), t, e, [1.0 / k0], sigma,
                     ["t_c"])


def fit_mu_star_theta(theta_deg, mu_star, theta_r_deg=None, sigma=None) -> FitResult:
    """Eq. 41: mu*(theta) = mu*(theta_r) + s (tan theta - tan theta_r), with the repose
    condition mu*(theta_r) = tan theta_r (at the angle of repose the material holds the slope
    without suction).
    theta_r_deg given (the material's stop angle, dry tilting test): mu*(theta_r) is fixed
    and only s is fitted (a line through (tan theta_r, tan theta_r)).
    theta_r_deg None: s and theta_r are fitted (theta_r reported in degrees, 'theta_r_deg',
    error propagated). Both carry extra 'mu_star_r' (= tan theta_r) and 'theta_r_deg'."""
    T = np.tan(np.deg2rad(np.asarray(theta_deg, float)))
    m = np.asarray(mu_star, float)
    if theta_r_deg is not None:
        Tr = float(np.tan(np.deg2rad(theta_r_deg)))
        x = T - Tr
        s0 = float(np.sum(x * (m - Tr)) / np.sum(x * x))
        res = fit_curve(lambda v, s: Tr + s * (v - Tr), T, m, [s0], sigma, ["s"])
        res.extra["mu_star_r"] = (Tr, 0.0)
        res.extra["theta_r_deg"] = (float(theta_r_deg), 0.0)
        return res
    lin = fit_linear(T, m, sigma)   # slope s, intercept (1 - s) T_r
    s0 = lin.values[0]
    Tr0 = lin.values[1] / (1 - s0) if s0 != 1 else 0.5
    res = fit_curve(lambda x, s, Tr: Tr + s * (x - Tr), T, m, [s0, Tr0], sigma,
                    ["s", "tan_theta_r"])
    Tr, eTr = res["tan_theta_r"], res.err("tan_theta_r")
    th = np.degrees(np.arctan(Tr))
    eth = np.degrees(eTr / (1 + Tr * Tr))
    res.extra["theta_r_deg"] = (th, eth)
    res.extra["mu_star_r"] = (Tr, eTr)
    return res


def fit_trigger_scaling(nu0, t_trig, nu_star, sigma=None) -> FitResult:
    """Eq. 36: t_trig = K nu_0^2 (nu_0 - nu*) / (1 - nu_0)^3; fits K (s)."""
    x = model.t_trig_scaling(nu0, nu_star, 1.0)
    y = np.asarray(t_trig, float)
    K0 = np.sum(x * y) / np.sum(x * x)
    return fit_curve(lambda v, K: model.t_trig_scaling(v, nu_star, K), nu0, t_trig, [K0],
                     sigma, ["K"])


def fit_trigger_prefactor(nu0, t_trig_over_tc, eps_zx_trig, nu_star=None, sigma=None) -> FitResult:
    """Eq. 35: t_trig/t_c = a (nu_0 - nu*) eps_zx^trig. Fits a (and nu* unless given)."""
    nu0 = np.asarray(nu0, float)
    e = np.asarray(eps_zx_trig, float)
    y = np.asarray(t_trig_over_tc, float)
    idx = np.arange(len(nu0), dtype=float)
    if nu_star is not None:
        x = (nu0 - nu_star) * e
        a0 = np.sum(x * y) / np.sum(x * x)
        return fit_curve(lambda i, a: a * x[i.astype(int)], idx, y, [a0], sigma, ["a"])
    lin = fit_linear(nu0, y / e)
    p0 = [lin.values[0], -lin.values[1] / lin.values[0]]
    return fit_curve(lambda i, a, ns: a * (nu0[i.astype(int)] - ns) * e[i.astype(int)],
                     idx, y, p0, sigma, ["a", "nu_star"])


def fit_R_theta(theta_deg, R, theta_r_deg, a, b, nu0, nu_star, mu_star_r=None,
                sigma=None) -> FitResult:
    """Eq. 42 fitted to <R>(theta) at one nu_0: fits s (and mu*(theta_r) unless
    given; default mu*(theta_r) = tan theta_r is NOT assumed — pass it)."""
    th = np.asarray(theta_deg, float)
    if mu_star_r is not None:
        return fit_curve(lambda x, s: model.R_theta(x, mu_star_r, s, theta_r_deg, a, b, nu0,
                                                    nu_star), th, R, [0.5], sigma, ["s"])
    return fit_curve(lambda x, s, m: model.R_theta(x, m, s, theta_r_deg, a, b, nu0, nu_star),
                     th, R, [0.5, np.tan(np.deg2rad(theta_r_deg))], sigma, ["s", "mu_star_r"])
