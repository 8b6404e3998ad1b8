"""The fitted constants of the continuum model (docs/physics.md section 7) from a table of runs: one place for
the sequence of fits, used by the workflow's model_fit rule (report constants) and by the
figures that draw the model (postproc/figures/_runtable.model_fits). Fits: postproc.fits.

Input table, one row per run (postproc.run_summary.summary): nu_0, theta_deg, regime
('dense', 'loose', 'neutral', 'rest': postproc.failure), fails (1/0/NaN), tan_psi_plus
(peak dilatancy at the start of the creep), R_mean (creep average of R, Eq. 26),
eps_zx_trig (strain at the trigger).

  a, nu_star   Eq. 13, tan psi+ = a (nu_0 - nu*), the dense runs of every angle
               (tan psi+ does not depend on theta in the model)
  a_th<theta>, nu_star_th<theta>   the same fit at each angle alone (angles with dense runs at
               >= 3 packing fractions): whether the runs bear out the model's angle independence
  mu_star_th<theta>, ab   Eq. 28, tan theta/<R> = mu*(theta) + ab (nu_0 - nu*), one fit over
               every angle with one mu* per angle and a common slope ab (fits.fit_R_lines),
               dense runs with <R>
  s, mu_star_r, theta_r_deg   Eq. 41 over the angles with mu*(theta_r) = tan theta_r; theta_r
               given (the material's stop angle, dry tilting tests: mean when several) -> only
               s fitted; else s and theta_r fitted
  theta_r_fit_deg  always the fit of s and theta_r (the check of Eq. 41 against the measured angle)
  theta_r_R1_deg  the angle where <R> = 1 (Eqs. 41-42's meaning of theta_r: the slope the bed
               holds without suction), from every dense run's <R>: Eq. 42 with the dilatancy
               term dropped (b = 0), tan theta/<R> = tan theta_r + s' (tan theta - tan theta_r),
               fitted to the runs' points (tan theta, tan theta/<R>) of every nu_0 together;
               it meets tan theta/<R> = tan theta (<R> = 1) at theta_r. theta_r_fit_deg is
               the same angle at nu_0 = nu* (after Eq. 28's a b (nu_0 - nu*) is taken out)
  eps_zx_trig_mean  mean failure strain (mean +- standard error) over the dense runs that
               fail with a trigger (arrested and undecided runs are left out)
  a_eq35       Eq. 35, t_trig/t_c = a (nu_0 - nu*) eps_zx^trig, with nu* of Eq. 13 fixed:
               the prefactor fitted to the dense runs with nu_0 >= FIG17_NU0_MIN (0.60: the
               range of the paper's Fig. 17, whose dotted line it is) that fail with a
               trigger and a t_c (Eq. 30, <R> > 1) (fits.fit_trigger_prefactor); Eq. 35 holds
               when it equals a
  nu_transition  (with theta_main) loose/dense transition from the regimes at theta_main:
               midway between the densest loose (or neutral) and the loosest dense bed
               (err = half the gap); neutral beds between them give their mean

Every constant is {value, err, n, method, note}; value None where the runs cannot support
it (the note says why), err None where the fit has no degree of freedom left.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from . import fits

__all__ = ["fit_constants", "by_angle", "FIG17_NU0_MIN", "NU0_TOL"]

FIG17_NU0_MIN = 0.60    # the paper's Figs. 8 and 17 plot the dense beds nu_0 = 0.60-0.63 only
NU0_TOL = 5e-3          # a bed's nu_0 (measured) may fall short of its nominal value by this


def by_angle(C: dict, name: str) -> dict[str, dict]:
    """The per-angle constants <name>_th<theta> of C that have a value: {theta tag: constant},
    in increasing theta (e.g. by_angle(C, "mu_star"), by_angle(C, "a"))."""
    pre = f"{name}_th"
    out = {k[len(pre):]: c for k, c in C.items() if k.startswith(pre) and c.get("value") is not None}
    return dict(sorted(out.items(), key=lambda kv: float(kv[0])))


def fit_constants(tab: pd.DataFrame, theta_r_deg=None, theta_main: float | None = None,
                  theta_r_method: str = "stop angle of the dry tilting tests (repose.py), mean over beds") -> dict:
    """See the module docstring. theta_r_deg: measured angles of repose (list, may be empty);
    theta_r_method: what they are (the report shows it)."""
    with np.errstate(divide="ignore", invalid="ignore"):   # 2-point fits: rss/0 in fits.fit_linear
        return _fit(tab, list(theta_r_deg or []), theta_main, theta_r_method)


def _fit(tab, rep, theta_main, theta_r_method):
    C = {}

    def const(name, value=None, err=None, n=0, method="", note=""):
        C[name] = {"value": None if value is None else float(value),
                   "err": None if err is None or not np.isfinite(err) else float(err),
                   "n": int(n), "method": method, "note": note}

    dil = tab[(tab["regime"] == "dense") & np.isfinite(tab["tan_psi_plus"].astype(float))]
    fail = tab[(tab["regime"] == "dense") & (tab["fails"].astype(float) == 1.0)]

    # a, nu* (Eq. 13)
    if dil["nu_0"].nunique() >= 2:
        f = fits.fit_peak_dilatancy(dil["nu_0"], dil["tan_psi_plus"])
        ok = f.dof > 0
        note = "" if ok else "2 points: exact line, no error"
        for k in ("a", "nu_star"):
            const(k, f[k], f.err(k) if ok else None, len(dil), "Eq. 13 fit, every angle", note)
    else:
        for k in ("a", "nu_star"):
            const(k, n=len(dil), method="Eq. 13 fit",
                  note=f"needs dense runs at >= 2 packing fractions (has {len(dil)} runs)")

    # Eq. 13 at each angle alone (the model's tan psi+ has no theta: a check of that)
    for th in sorted(dil["theta_deg"].astype(float).unique()):
        sub = dil[dil["theta_deg"].astype(float) == th]
        if sub["nu_0"].nunique() >= 3:      # a line through 2 close points extrapolates nu* anywhere
            f = fits.fit_peak_dilatancy(sub["nu_0"], sub["tan_psi_plus"])
            for k in ("a", "nu_star"):
                const(f"{k}_th{th:g}", f[k], f.err(k), len(sub), f"Eq. 13 fit, theta = {th:g} deg only")

    # mu*(theta) per angle and the common slope ab (Eq. 28), needs nu*
    mu = {}
    nu_star = C["nu_star"]["value"]
    rs = dil[np.isfinite(dil["R_mean"].astype(float)) & (dil["R_mean"] > 0)]
    angles = sorted({float(t) for t in tab["theta_deg"]})
    f = None
    why = "needs nu* and dense runs with <R>"
    if nu_star is not None and len(rs):
        try:
            f = fits.fit_R_lines(rs["theta_deg"], rs["nu_0"], np.tan(np.deg2rad(rs["theta_deg"])) / rs["R_mean"],
                                 nu_star)
        except ValueError as e:
            why = str(e)
            f = None
    if f is not None:
        ok = f.dof > 0
        const("ab", f["ab"], f.err("ab") if ok else None, len(rs), "Eq. 28 fit over every angle (common slope)",
              "" if ok else "no dof left: no error")
        for th in f.extra_angles:
            key = f"mu_star_th{th:g}"
            mu[float(th)] = f[key]
            n = int(np.sum(np.abs(rs["theta_deg"] - th) < 1e-6))
            const(key, f[key], f.err(key) if ok else None, n, "Eq. 28 fit (common slope ab)")
    else:
        const("ab", n=len(rs), method="Eq. 28 fit over every angle", note=why)
    for th in angles:
        if th not in mu:
            const(f"mu_star_th{th:g}", n=0, method="Eq. 28 fit (common slope ab)",
                  note="no dense run with <R> at this angle" if f is not None else why)

    # theta_r, s (Eq. 41)
    theta_r = float(np.mean(rep)) if rep else None
    if rep:
        const("theta_r_deg", theta_r, float(np.std(rep, ddof=1) / np.sqrt(len(rep))) if len(rep) > 1 else None,
              len(rep), theta_r_method)
    ths = sorted(mu)
    if len(ths) >= (1 if rep else 2):      # theta_r given: one free parameter (s)
        f = fits.fit_mu_star_theta(ths, [mu[t] for t in ths], theta_r)
        ok = f.dof > 0
        const("s", f["s"], f.err("s") if ok else None, len(ths), "Eq. 41 fit",
              "" if ok else "exact (no dof): no error")
        const("mu_star_r", f["mu_star_r"], (f.err("mu_star_r") if ok else None) if not rep else None, len(ths),
              "tan theta_r (repose condition)" if rep else "Eq. 41 fit, = tan theta_r")
        if not rep:
            const("theta_r_deg", f["theta_r_deg"], f.err("theta_r_deg") if ok else None, len(ths),
                  "Eq. 41 fit with mu*(theta_r) = tan theta_r")
    if len(ths) >= 2:
        ff = fits.fit_mu_star_theta(ths, [mu[t] for t in ths], None)
        okf = ff.dof > 0
        const("theta_r_fit_deg", ff["theta_r_deg"], ff.err("theta_r_deg") if okf else None, len(ths),
              "Eq. 41 fit with mu*(theta_r) = tan theta_r", "" if okf else "exact (no dof): no error")
    else:
        note = f"needs mu* (Eq. 28) at >= 2 angles (has {len(ths)})"
        const("theta_r_fit_deg", n=len(ths), method="Eq. 41 fit", note=note)
        if "s" not in C:
            const("s", n=len(ths), method="Eq. 41 fit", note=note if not rep else "needs mu* (Eq. 28) at one angle")
            const("mu_star_r", n=len(ths), method="Eq. 41 fit", note=note)
        if not rep:
            const("theta_r_deg", n=len(ths), method="Eq. 41 fit", note=note + "; or enable repose")

    # theta_r as the angle where <R> = 1 (Eq. 42 with b = 0, every dense run's <R>)
    if rs["theta_deg"].nunique() >= 2:
        th_, R_ = rs["theta_deg"].astype(float).to_numpy(), rs["R_mean"].astype(float).to_numpy()
        f1 = fits.fit_mu_star_theta(th_, np.tan(np.deg2rad(th_)) / R_, None)
        ok1 = f1.dof > 0
        const("theta_r_R1_deg", f1["theta_r_deg"], f1.err("theta_r_deg") if ok1 else None, len(rs),
              "angle where <R> = 1: Eq. 42 with b = 0 fitted to every dense run's <R>",
              "" if ok1 else "exact (no dof): no error")
    else:
        const("theta_r_R1_deg", n=len(rs), method="angle where <R> = 1 (Eq. 42 with b = 0)",
              note=f"needs dense runs with <R> at >= 2 angles (has {rs['theta_deg'].nunique()})")

    # mean failure strain
    e = fail["eps_zx_trig"].astype(float)
    e = e[np.isfinite(e)]
    if len(e):
        const("eps_zx_trig_mean", float(e.mean()), float(e.std(ddof=1) / np.sqrt(len(e))) if len(e) > 1 else None,
              len(e), "mean over dense runs that fail (all angles)")
    else:
        const("eps_zx_trig_mean", method="mean over dense runs that fail", note="no dense run fails with a trigger")

    # the prefactor of Eq. 35 with nu* fixed (Fig. 17's fitted line)
    tt = fail[np.isfinite(fail["eps_zx_trig"].astype(float)) & np.isfinite(fail["t_c"].astype(float))
              & (fail["t_c"].astype(float) > 0)
              & (fail["nu_0"].astype(float) >= FIG17_NU0_MIN - NU0_TOL)] if "t_c" in fail else fail.iloc[:0]
    if nu_star is not None and len(tt):
        f = fits.fit_trigger_prefactor(tt["nu_0"], tt["t_trig"] / tt["t_c"], tt["eps_zx_trig"], nu_star=nu_star)
        const("a_eq35", f["a"], f.err("a") if f.dof > 0 else None, len(tt),
              f"Eq. 35 fit with nu* of Eq. 13, dense runs with nu_0 >= {FIG17_NU0_MIN:g} that fail with t_c",
              "" if f.dof > 0 else "1 point: no error")
    else:
        const("a_eq35", n=len(tt), method="Eq. 35 fit with nu* of Eq. 13",
              note=f"needs nu* and a dense run with nu_0 >= {FIG17_NU0_MIN:g} that fails with a trigger and t_c (<R> > 1)")

    # loose/dense transition packing fraction, from the regimes at theta_main
    if theta_main is not None:
        main = tab[np.abs(tab["theta_deg"].astype(float) - theta_main) < 1e-6]
        reg = dict(zip(main["nu_0"].astype(float), main["regime"]))
        lo = [v for v, r in reg.items() if r == "loose"]
        hi = [v for v, r in reg.items() if r == "dense"]
        mid = [v for v, r in reg.items() if r == "neutral" and (not lo or v > max(lo)) and (not hi or v < min(hi))]
        if lo and hi and max(lo) < min(hi):
            v = float(np.mean(mid)) if mid else 0.5 * (max(lo) + min(hi))
            const("nu_transition", v, 0.5 * (min(hi) - max(lo)), len(main),
                  "regimes at theta_main: between the densest loose and the loosest dense bed")
        else:
            const("nu_transition", n=len(main), method="regimes at theta_main",
                  note="needs both loose and dense beds at theta_main" if not (lo and hi)
                  else "loose and dense beds overlap in nu_0")
    return C
