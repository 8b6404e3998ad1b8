"""Fig. 17: t_trig/t_c vs nu_0 with the model line of Eq. 35,
t_trig/t_c = a (nu_0 - nu*) eps_zx^trig: solid = prediction with a, nu* from Eq. 13
and the mean failure strain <eps_zx^trig> (no free parameter); dotted = the same
line with the prefactor a fitted to these points (fits.fit_trigger_prefactor, nu*
fixed; model_constants' a_eq35). t_c from Eq. 30 with the creep-averaged <R> (run_summary.creep_averages); a run
without one (<R> <= 1, no fluid) is left out, never given a t_c fitted to its own creep."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import model
from ._common import colours, long_table, save
from ._runtable import failing, fmt_pm, model_fits, run_table
from .placeholder import NotSupported


def make(runs, out_base: str) -> dict:
    tab = run_table(runs)
    mf = model_fits(tab)
    a, ns, e = mf["a"][0], mf["nu_star"][0], mf["eps_zx_trig_mean"][0]
    d = failing(tab)
    d = d[np.isfinite(d["t_c"].astype(float)) & (d["t_c"] > 0)].copy()
    if d.empty or not np.isfinite(a * ns * e):
        raise NotSupported("Fig. 17 needs dense runs that fail with t_c (Eq. 30: <R> > 1, a fluid record) "
                         "and a, nu* (Eq. 13): " + "; ".join(mf["notes"]))
    d["y"] = d["t_trig"] / d["t_c"]
    fig, ax = plt.subplots(figsize=(4.8, 3.5))
    rows = []
    ths = sorted(d["theta_deg"].unique())
    for th, c in zip(ths, colours(len(ths))):
        g = d[d["theta_deg"] == th]
        ax.plot(g["nu_0"], g["y"], "o", color=c, label=rf"$\theta$ = {th:g}°")
        rows.append(long_table("a", f"theta={th:g}", g["nu_0"], g["y"], "nu_0", "t_trig_over_tc",
                               theta_deg=th, t_trig_s=g["t_trig"].to_numpy(), t_c_s=g["t_c"].to_numpy(),
                               eps_zx_trig=g["eps_zx_trig"].to_numpy()))
    xl = np.linspace(ns, d["nu_0"].max() + 0.005, 40)
    yl = model.t_trig_over_tc(xl, a, ns, e)
    ax.plot(xl, yl, "k-", label=rf"Eq. 35: $a$ = {a:.2f}, $\nu^*$ = {ns:.3f}, "
                                rf"$\langle\varepsilon_{{zx}}^{{trig}}\rangle$ = {e:.3g}")
    rows.append(long_table("a", "Eq35", xl, yl, "nu_0", "t_trig_over_tc", a=a, nu_star=ns,
                           eps_zx_trig_mean=e))
    af = mf["a_eq35"]   # model_constants: the prefactor fitted with nu* fixed
    yf = model.t_trig_over_tc(xl, af[0], ns, e)
    ax.plot(xl, yf, "k:", label=rf"Eq. 35, $a$ fitted = {fmt_pm(af)}")
    rows.append(long_table("a", "Eq35_fit", xl, yf, "nu_0", "t_trig_over_tc", a=af[0], a_err=af[1],
                           nu_star=ns, eps_zx_trig_mean=e))
    ax.set_xlabel(r"$\nu_0$ (-)")
    ax.set_ylabel(r"$t_{trig}/t_c$ (-)")
    ax.legend(loc="upper left", fontsize=7)
    ax.grid(alpha=0.3)
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
