"""Per-run key numbers and the model fits shared by the figures that plot one point
per run (8, 14, 17, 21).

run_table(runs): one row per run (nu_0, theta_deg, dilating, tan_psi_plus, t_trig,
  nu_trig, eps_zx_trig, R_mean = creep average of R (Eq. 26), t_c (Eq. 30)), with
  the numbers computed exactly as the other figures and the workflow's analyse_run
  compute them (_common.analyse, fig15_16.creep_tc).
model_fits(tab): the fitted constants, every one from the data:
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

from .. import fits
from ._common import analyse, as_run

COLS = ["nu_0", "theta_deg", "dilating", "tan_psi_plus", "t_trig", "nu_trig", "eps_zx_trig",
        "R_mean", "t_c", "nu_start"]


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
                     tc["R_mean"], tc["t_c"], float(ts["nu"].iloc[0])))
    return pd.DataFrame(rows, columns=COLS).sort_values(["theta_deg", "nu_0"], ignore_index=True)


def _val(f, name):
    return (f[name], f.err(name) if f.dof > 0 else np.nan)


def model_fits(tab: pd.DataFrame, theta_r_deg: float | None = None) -> dict:
    """Fitted constants (value, standard error) as described in the module docstring.
    Errors are NaN where a fit has no degree of freedom left."""
    with np.errstate(divide="ignore", invalid="ignore"):   # 2-point fits: rss/0 in fits.fit_linear
        return _model_fits(tab, theta_r_deg)


def _model_fits(tab, theta_r_deg):
    nan = (np.nan, np.nan)
    out = {"a": nan, "nu_star": nan, "ab": nan, "s": nan, "theta_r_deg": nan,
           "mu_star_r": nan, "eps_zx_trig_mean": nan, "mu_star": {}, "ab_theta": {},
           "theta_r_measured": theta_r_deg is not None, "notes": []}
    dil = tab[tab["dilating"] & np.isfinite(tab["tan_psi_plus"])]
    if dil["nu_0"].nunique() >= 2:
        f = fits.fit_peak_dilatancy(dil["nu_0"], dil["tan_psi_plus"])
        out["a"], out["nu_star"] = _val(f, "a"), _val(f, "nu_star")
    else:
        out["notes"].append("Eq. 13 needs >= 2 dilating beds")
    e = dil["eps_zx_trig"][np.isfinite(dil["eps_zx_trig"])]
    if len(e):
        out["eps_zx_trig_mean"] = (float(e.mean()),
                                   float(e.std(ddof=1) / np.sqrt(len(e))) if len(e) > 1 else np.nan)
    nu_star = out["nu_star"][0]
    if np.isfinite(nu_star):
        # Eq. 28 over every angle with one common slope a b (fits.fit_R_lines)
        g = dil[np.isfinite(dil["R_mean"]) & (dil["R_mean"] > 0)]
        try:
            f = fits.fit_R_lines(g["theta_deg"], g["nu_0"], np.tan(np.deg2rad(g["theta_deg"])) / g["R_mean"],
                                 nu_star)
        except ValueError as e:
            out["notes"].append(str(e))
        else:
            out["ab"] = _val(f, "ab")
            for th in f.extra_angles:
                out["mu_star"][float(th)] = _val(f, f"mu_star_th{th:g}")
                out["ab_theta"][float(th)] = out["ab"]
    ths = sorted(out["mu_star"])
    if len(ths) >= 2:
        f = fits.fit_mu_star_theta(ths, [out["mu_star"][t][0] for t in ths], theta_r_deg)
        out["s"], out["mu_star_r"] = _val(f, "s"), _val(f, "mu_star_r")
        out["theta_r_deg"] = (float(theta_r_deg), np.nan) if theta_r_deg is not None \
            else _val(f, "theta_r_deg")
    else:
        out["notes"].append(f"Eq. 41 needs mu* (Eq. 28) at >= 2 angles (has {len(ths)})")
    return out


def fmt_pm(v, nd=3) -> str:
    """'1.23 ± 0.04' (no error part when the error is NaN)."""
    x, e = v
    return f"{x:.{nd}g}" + (rf" $\pm$ {e:.2g}" if np.isfinite(e) else "")
