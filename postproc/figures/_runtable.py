"""Per-run key numbers and the model fits shared by the figures that plot one point
per run (8, 13, 14, 17, 21).

run_table(runs): one row per run, postproc.run_summary.summary (regime, fails, t_trig,
  t_fail, tan_psi_plus, <R>, t_c, ...), computed exactly as the workflow's analyse_run
  computes them.
model_fits(tab): the fitted constants, every one from the data (postproc.model_constants,
  the same sequence of fits as the workflow's model_fit rule): a, nu* (Eq. 13, dense runs),
  mu*(theta) and ab (Eq. 28, dense runs with <R>), s (Eq. 41: theta_r given ->
  mu*(theta_r) = tan theta_r fixed, s fitted; else s and theta_r fitted), the mean failure
  strain (dense runs that fail), the transition nu_c (regimes at theta_main).
Constants the runs cannot support are NaN (with a reason in 'notes')."""
from __future__ import annotations

import numpy as np
import pandas as pd

from .. import run_summary
from ..model_constants import FIG17_NU0_MIN, NU0_TOL, by_angle, fit_constants
from ._common import as_run

COLS = ["nu_0", "theta_deg", "regime", "fails", "tan_psi_plus", "t_trig", "nu_trig", "eps_zx_trig",
        "t_fail", "nu_fail", "eps_zx_fail", "R_mean", "t_c", "nu_start"]


def run_table(runs) -> pd.DataFrame:
    """One row per run (run_summary.summary), sorted by theta then nu_0; COLS first."""
    rows = [run_summary.summary(as_run(r)) for r in runs]
    tab = pd.DataFrame(rows)
    tab = tab[COLS + [c for c in tab.columns if c not in COLS]]
    return tab.sort_values(["theta_deg", "nu_0"], ignore_index=True)


def dense(tab: pd.DataFrame) -> pd.DataFrame:
    """The runs in the dense (dilating) creep regime."""
    return tab[tab["regime"] == "dense"]


def failing(tab: pd.DataFrame) -> pd.DataFrame:
    """Dense runs that fail with a trigger (the runs trigger quantities come from)."""
    return tab[(tab["regime"] == "dense") & (tab["fails"] == 1.0) & np.isfinite(tab["t_trig"].astype(float))]


PAPER_NU0_MIN = FIG17_NU0_MIN   # the paper's Figs. 8 and 17 plot the dense beds nu_0 = 0.60-0.63 only


def paper_range(tab: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(rows with nu_0 >= PAPER_NU0_MIN, the others) of a run table: the points the paper's
    Figs. 8 and 17 plot (and their fits use), and those the project's figures only mark."""
    inside = tab["nu_0"].astype(float) >= PAPER_NU0_MIN - NU0_TOL
    return tab[inside], tab[~inside]


def eq35_prefactor(d: pd.DataFrame, nu_star: float) -> dict:
    """Eq. 35 over the runs d (dense, failing, with t_c): a fitted with nu* fixed
    (fits.fit_trigger_prefactor; NaN error without a degree of freedom) and their mean
    failure strain: {'a': (value, err), 'eps': mean eps_zx^trig, 'n': runs}. NaN without runs.
    Over paper_range's runs it is model_constants' a_eq35."""
    from .. import fits
    d = d[np.isfinite(d["t_c"].astype(float)) & (d["t_c"] > 0) & np.isfinite(d["eps_zx_trig"].astype(float))]
    if d.empty or not np.isfinite(nu_star):
        return {"a": (np.nan, np.nan), "eps": np.nan, "n": 0}
    f = fits.fit_trigger_prefactor(d["nu_0"], d["t_trig"] / d["t_c"], d["eps_zx_trig"], nu_star=nu_star)
    return {"a": (f["a"], f.err("a") if f.dof > 0 else np.nan), "eps": float(d["eps_zx_trig"].mean()), "n": len(d)}


def model_fits(tab: pd.DataFrame, theta_r_deg: float | None = None, theta_main: float | None = None) -> dict:
    """Fitted constants as (value, standard error) pairs, from
    postproc.model_constants.fit_constants (the workflow's model_fit rule runs the same fits).
    Errors are NaN where a fit has no degree of freedom left; a constant the runs cannot
    support is (NaN, NaN) with its reason in 'notes'."""
    C = fit_constants(tab, None if theta_r_deg is None else [theta_r_deg], theta_main)
    nan = np.nan

    def pair(name):
        c = C[name]
        return (nan if c["value"] is None else c["value"], nan if c["err"] is None else c["err"])

    out = {k: pair(k) for k in ("a", "nu_star", "ab", "s", "theta_r_deg", "mu_star_r", "eps_zx_trig_mean", "a_eq35")
           + (("nu_transition",) if theta_main is not None else ())}
    out["mu_star"] = {float(t): pair(f"mu_star_th{t}") for t in by_angle(C, "mu_star")}
    out["ab_theta"] = {th: out["ab"] for th in out["mu_star"]}
    out["eq13_theta"] = {float(t): (pair(f"a_th{t}"), pair(f"nu_star_th{t}"))   # Eq. 13 at each angle alone
                         for t in by_angle(C, "a")}
    out["theta_r_measured"] = theta_r_deg is not None
    out["notes"] = [f"{k}: {C[k]['note']}" for k in ("a", "ab", "s") if C[k]["value"] is None]
    return out


def fmt_pm(v, nd=3) -> str:
    """'1.23 ± 0.04' (no error part when the error is NaN)."""
    x, e = v
    return f"{x:.{nd}g}" + (rf" $\pm$ {e:.2g}" if np.isfinite(e) else "")
