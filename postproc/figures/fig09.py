"""Fig. 9: centre-of-mass velocity v_x^cm vs cumulative shear strain eps_zx, one panel per
angle (the paper's 24, 26, 28 deg when the grid has them), with the strain at the trigger
eps_zx^trig marked on the dense runs that fail (postproc.failure)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ._common import analyse, as_run, colours, label_run, long_table, save


def make(runs, out_base: str) -> dict:
    runs = sorted((as_run(r) for r in runs), key=lambda r: (r.theta_deg, r.nu_0))
    ths = sorted({r.theta_deg for r in runs})
    fig, axes = plt.subplots(1, len(ths), figsize=(4.2 * len(ths), 3.4), squeeze=False, sharey=True)
    rows = []
    for ax, th in zip(axes[0], ths):
        sel = [r for r in runs if r.theta_deg == th]
        for run, c in zip(sel, colours(len(sel))):
            ts, info = analyse(run)
            s = f"nu0={run.nu_0:.3f},theta={run.theta_deg:g}"
            ax.plot(ts["eps_zx"], ts["vx_cm"], color=c, label=label_run(run))
            rows.append(long_table("a", s, ts["eps_zx"], ts["vx_cm"], "eps_zx", "vx_cm_m_s", theta_deg=th))
            if info["fails"] == 1.0 and np.isfinite(info["t_trig"]):
                v = float(np.interp(info["t_trig"], ts["t"], ts["vx_cm"]))
                ax.plot([info["eps_zx_trig"]], [v], "v", color=c, ms=6)
                rows.append(long_table("a", s + ":failure", [info["eps_zx_trig"]], [v], "eps_zx", "vx_cm_m_s",
                                       theta_deg=th))
        ax.set_title(rf"$\theta$ = {th:g}°", fontsize=9)
        ax.set_xlabel(r"$\varepsilon_{zx}$ (-)")
        ax.set_xscale("symlog", linthresh=1e-3)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", fontsize=7, title=r"$\blacktriangledown$: $\varepsilon_{zx}^{trig}$")
    axes[0][0].set_ylabel(r"$v_x^{cm}$ (m/s)")
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
