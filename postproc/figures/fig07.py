"""Fig. 7: v_x^cm(t), nu(t) and p_f(z=0, t) for every theta at one (dense) nu_0
(paper: theta = 24, 26, 28 deg at nu_0 = 0.63); trigger time marked (dashed)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ._common import analyse, as_run, colours, long_table, save


def make(runs, out_base: str) -> dict:
    runs = sorted((as_run(r) for r in runs), key=lambda r: r.theta_deg)
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.3))
    cols = [("vx_cm", r"$v_x^{cm}$ (m/s)", "vx_cm_m_s"), ("nu", r"$\nu$ (-)", "nu"),
            ("p_f0", r"$p_f(z=0)$ (Pa)", "p_f0_Pa")]
    rows = []
    for run, c in zip(runs, colours(len(runs))):
        ts, trig = analyse(run)
        s = f"theta={run.theta_deg:g}"
        lab = rf"$\theta$ = {run.theta_deg:g}°, $\nu_0$ = {run.nu_0:.2f}"
        for ax, (col, _, yname), p in zip(axes, cols, "abc"):
            if col not in ts:
                continue
            ax.plot(ts["t"], ts[col], color=c, label=lab)
            rows.append(long_table(p, s, ts["t"], ts[col], "t_s", yname, nu_0=run.nu_0,
                                   theta_deg=run.theta_deg))
            if np.isfinite(trig["t_trig"]):
                ax.axvline(trig["t_trig"], color=c, ls="--", lw=0.8)
        if np.isfinite(trig["t_trig"]):
            rows.append(long_table("a", s + ":trigger", [trig["t_trig"]], [np.nan], "t_s", "t_trig_s",
                                   nu_0=run.nu_0, theta_deg=run.theta_deg))
    for ax, (_, yl, _) in zip(axes, cols):
        ax.set_xlabel("t (s)")
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", title="dashed: trigger")
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
