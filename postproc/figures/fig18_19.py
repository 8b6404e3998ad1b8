"""Fig. 18: coordination number Z and fabric anisotropy a_c vs eps_zx; Fig. 19:
fabric direction theta_c and stress direction theta_sigma vs eps_zx (degrees from
the downslope x axis). eps_zx is interpolated at the contact sample times."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import run_summary
from ._common import as_run, colours, label_run, long_table, save
from .placeholder import NotSupported


def contact_series(run) -> pd.DataFrame:
    """The run's contact series (run_summary.contacts); ValueError for a run without contacts."""
    df = run_summary.contacts(run)
    if df is None:
        raise NotSupported(f"{run.path}: no contact series (a run without contacts)")
    return df


def _two_panels(runs, out_base, cols, ylabels):
    runs = sorted((as_run(r) for r in runs), key=lambda r: (r.theta_deg, r.nu_0))
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 3.3))
    rows = []
    for run, c in zip(runs, colours(len(runs))):
        df = contact_series(run)
        for ax, col, p in zip(axes, cols, "ab"):
            ax.plot(df["eps_zx"], df[col], "o-", ms=3, color=c, label=label_run(run, theta=True))
            rows.append(long_table(p, f"nu0={run.nu_0:.3f},theta={run.theta_deg:g}",
                                   df["eps_zx"], df[col], "eps_zx", col))
    for ax, yl in zip(axes, ylabels):
        ax.set_xlabel(r"$\varepsilon_{zx}$ (-)")
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best")
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))


def make18(runs, out_base: str) -> dict:
    return _two_panels(runs, out_base, ["Z", "a_c"], [r"$Z$ (-)", r"$a_c$ (-)"])


def make19(runs, out_base: str) -> dict:
    return _two_panels(runs, out_base, ["theta_c", "theta_sigma"],
                       [r"$\theta_c$ (deg)", r"$\theta_\sigma$ (deg)"])
