"""Fig. 14: tan(theta)/<R> vs nu_0 per theta, with the linear fit of Eq. 28,
tan theta/<R> = mu*(theta) + a b (nu_0 - nu*) (fits.fit_R_line per angle, nu* from
Eq. 13). <R> = creep average of R = 1 - p_f(0)/sigma_zz(0) (Eq. 26, run_summary.creep_averages: creep window after the tilt transient).
Only dense runs (postproc.failure regime) with a finite <R> are plotted."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ._common import colours, long_table, save
from ._runtable import dense, fmt_pm, model_fits, run_table
from .placeholder import NotSupported


def make(runs, out_base: str) -> dict:
    tab = run_table(runs)
    mf = model_fits(tab)
    ns = mf["nu_star"][0]
    d = dense(tab)
    d = d[np.isfinite(d["R_mean"].astype(float)) & (d["R_mean"] > 0)]
    if d.empty:
        raise NotSupported("Fig. 14 needs dense runs with a creep-averaged R")
    fig, ax = plt.subplots(figsize=(4.8, 3.5))
    rows = []
    ths = sorted(d["theta_deg"].unique())
    for th, c in zip(ths, colours(len(ths))):
        g = d[d["theta_deg"] == th]
        y = np.tan(np.deg2rad(th)) / g["R_mean"]
        s = f"theta={th:g}"
        ax.plot(g["nu_0"], y, "o", color=c, label=rf"$\theta$ = {th:g}°")
        rows.append(long_table("a", s, g["nu_0"], y, "nu_0", "tan_theta_over_R", theta_deg=th,
                               R_mean=g["R_mean"].to_numpy()))
        if float(th) in mf["mu_star"]:
            mu, ab = mf["mu_star"][float(th)], mf["ab_theta"][float(th)]
            xl = np.linspace(min(ns, g["nu_0"].min()), g["nu_0"].max() + 0.005, 30)
            yl = mu[0] + ab[0] * (xl - ns)
            ax.plot(xl, yl, "-", color=c, lw=1,
                    label=rf"Eq. 28: $\mu^*$ = {fmt_pm(mu)}, $ab$ = {fmt_pm(ab)}")
            rows.append(long_table("a", s + ":Eq28", xl, yl, "nu_0", "tan_theta_over_R",
                                   theta_deg=th, mu_star=mu[0], mu_star_err=mu[1], ab=ab[0],
                                   ab_err=ab[1], nu_star=ns))
    ax.set_xlabel(r"$\nu_0$ (-)")
    ax.set_ylabel(r"$\tan\theta/\langle R\rangle$ (-)")
    ax.legend(loc="best", fontsize=7)
    ax.grid(alpha=0.3)
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
