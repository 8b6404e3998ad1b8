"""Fig. 10: v_x(z, t) and p_f(z, t) at several heights z (slices of 4 d, every 4 d,
at most ``n_max`` of them evenly picked) for one bed (paper: nu_0 = 0.63 at
theta = 26 deg); trigger time marked (dashed)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ._common import analyse, as_run, colours, label_run, long_table, save, slice_profiles


def make(runs, out_base: str, n_max: int = 6) -> dict:
    run = as_run(runs[0] if isinstance(runs, (list, tuple)) else runs)
    pr, fl = slice_profiles(run)
    _, trig = analyse(run)
    d = run.d
    zs = np.unique(pr["z"].to_numpy(float))
    if len(zs) > n_max:
        zs = zs[np.unique(np.round(np.linspace(0, len(zs) - 1, n_max)).astype(int))]
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 3.3))
    rows = []
    for z, c in zip(zs, colours(len(zs))):
        lab = rf"$z$ = {z / d:.0f} $d$"
        s = f"z={z:.6g}"
        g = pr[np.isclose(pr["z"], z)]
        axes[0].plot(g["t"], g["vx"], color=c, label=lab)
        rows.append(long_table("a", s, g["t"], g["vx"], "t_s", "vx_m_s", z_m=z, z_over_d=z / d))
        if fl is not None:
            f = fl[np.isclose(fl["z"], z)]
            axes[1].plot(f["t"], f["p_f"], color=c, label=lab)
            rows.append(long_table("b", s, f["t"], f["p_f"], "t_s", "p_f_Pa", z_m=z, z_over_d=z / d))
    if np.isfinite(trig["t_trig"]):
        for ax in axes:
            ax.axvline(trig["t_trig"], color="k", ls="--", lw=0.8)
    axes[0].set_ylabel(r"$v_x(z)$ (m/s)")
    axes[1].set_ylabel(r"$p_f(z)$ (Pa)")
    for ax in axes:
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", title=label_run(run, theta=True) + "; dashed: trigger")
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
