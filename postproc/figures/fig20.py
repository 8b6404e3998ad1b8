"""Fig. 20: fabric anisotropy a_c vs eps_zx for every theta at one (dense) nu_0
(paper: theta = 24, 26, 28 deg at nu_0 = 0.63); failure strain eps_zx^trig marked.
a_c from observables.fabric_series via fig18_19.contact_series."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ._common import analyse, as_run, colours, long_table, save
from .fig18_19 import contact_series


def make(runs, out_base: str) -> dict:
    runs = sorted((as_run(r) for r in runs), key=lambda r: r.theta_deg)
    fig, ax = plt.subplots(figsize=(4.8, 3.4))
    rows = []
    for run, c in zip(runs, colours(len(runs))):
        df = contact_series(run)
        _, trig = analyse(run)
        s = f"theta={run.theta_deg:g}"
        ax.plot(df["eps_zx"], df["a_c"], "o-", ms=3, color=c,
                label=rf"$\theta$ = {run.theta_deg:g}°, $\nu_0$ = {run.nu_0:.2f}")
        rows.append(long_table("a", s, df["eps_zx"], df["a_c"], "eps_zx", "a_c",
                               nu_0=run.nu_0, theta_deg=run.theta_deg))
        if np.isfinite(trig["t_trig"]):
            ax.axvline(trig["eps_zx_trig"], color=c, ls="--", lw=0.8)
            rows.append(long_table("a", s + ":failure", [trig["eps_zx_trig"]], [np.nan], "eps_zx",
                                   "a_c", nu_0=run.nu_0, theta_deg=run.theta_deg))
    ax.set_xlabel(r"$\varepsilon_{zx}$ (-)")
    ax.set_ylabel(r"$a_c$ (-)")
    ax.legend(loc="best", title=r"dashed: $\varepsilon_{zx}^{trig}$")
    ax.grid(alpha=0.3)
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
