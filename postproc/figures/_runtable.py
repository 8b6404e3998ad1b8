"""Per-run key numbers and the model fits shared by the figures that plot one point
per run (8, 14, 17, 21).

run_table(runs): one row per run (nu_0, theta_deg, dilating, tan_psi_plus, t_trig,
  nu_trig, eps_zx_trig, R_mean = creep average of R (Eq. 26), t_c (Eq. 30)), with
  the numbers computed exactly as the other figures and the workflow's analyse_run
  compute them (_common.analyse, fig15_16.creep_tc).
model_fits(tab): the fitted constants, every one from the data (postproc.model_constants,
  the same sequence of fits as the workflow's model_fit rule):
  a, nu*      Eq. 13 on the dilating runs of every angle (tan psi+ does not depend on
              theta in the model), as fig13 does at one angle;
  mu*(theta), ab   Eq. 28, tan theta/<R> = mu*(theta) + ab (nu_0 - nu*), one fit over
              every angle with one mu* per angle and ONE slope ab (a and b are material
              constants; fits.fit_R_lines): an angle with a single dilating run with a finite
              <R> gets its mu* as soon as one angle has two (ab_theta[th] = ab, kept for
              the per-angle lines of fig 14);
  s, theta_r  Eq. 41 over the angles: theta_r given (dry tilting test) -> s and
              mu*(theta_r) fitted; else mu*(theta_r) = tan theta_r and s, theta_r fitted;
  eps_zx_trig_mean  mean failure strain of the dilating runs.
Constants the runs cannot support are NaN (with a reason in 'notes')."""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..model_constants import fit_constants
from ._common import analyse, as_run

COLS = ["nu_0", "theta_deg", "dilating", "tan_psi_plus", "t_trig", "nu_trig", "eps_zx_trig",
        "R_mean", "t_c", "nu_start", "flows_after_trigger"]


def run_table(runs) -> pd.DataFrame:
    from .fig15_16 import creep_tc
    rows = []
    for r in runs:
        r = as_run(r)
        ts, trig = analyse(r)
        dil = bool(np.isfinite(trig["t_trig"]))
        tc = creep_tc(r) if dil else {"t_c": np.nan, "R_mean": np.nan}
        rows.append((r.nu_0, r.theta_deg, dil, trig["tan_psi_max"], trig["t_trig"],
                     trig.get("nu_trig", np.nan), trig.get("eps_zx_trig", np.nan),
                     tc["R_mean"], tc["t_c"], float(ts["nu"].iloc[0]), trig.get("flows_after", np.nan)))
    return pd.DataFrame(rows, columns=COLS).sort_values(["theta_deg", "nu_0"], ignore_index=True)


def model_fits(tab: pd.DataFrame, theta_r_deg: float | None = None) -> dict:
    """Fitted constants as (value, standard error) pairs, from
    postproc.model_constants.fit_constants (the workflow's model_fit rule runs the same fits).
    Errors are NaN where a fit has no degree of freedom left; a constant the runs cannot
    support is (NaN, NaN) with its reason in 'notes'."""
    C = fit_constants(tab, None if theta_r_deg is None else [theta_r_deg])
    nan = np.nan

    def pair(name):
        c = C[name]
        return (nan if c["value"] is None else c["value"], nan if c["err"] is None else c["err"])

    out = {k: pair(k) for k in ("a", "nu_star", "ab", "s", "theta_r_deg", "mu_star_r", "eps_zx_trig_mean")}
    out["mu_star"] = {float(k[len("mu_star_th"):]): pair(k) for k, c in C.items()
                      if k.startswith("mu_star_th") and c["value"] is not None}
    out["ab_theta"] = {th: out["ab"] for th in out["mu_star"]}
    out["theta_r_measured"] = theta_r_deg is not None
    out["notes"] = [f"{k}: {C[k]['note']}" for k in ("a", "ab", "s") if C[k]["value"] is None]
    return out


def fmt_pm(v, nd=3) -> str:
    """'1.23 ± 0.04' (no error part when the error is NaN)."""
    x, e = v
    return f"{x:.{nd}g}" + (rf" $\pm$ {e:.2g}" if np.isfinite(e) else "")
