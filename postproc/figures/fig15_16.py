"""Fig. 15: nu/nu_0 vs t/t_c and Fig. 16: eps_zz vs t/t_c, creep phase of the dense
beds, with Eq. 32 (nu/nu_0 = 1 - t/t_c) and Eq. 34 (eps_zz = -t/t_c).

t is counted from the end of the tilt transient (postproc.failure) and the creep window
ends at t_trig (else t_fail; the end of the record for a bed that does not fail); nu_0 is
the measured nu at the start of the window. t_c per run = Eq. 30 with the creep-averaged
<R> (run_summary.creep_averages). A run without a t_c from Eq. 30 (no fluid record, <R> <= 1)
is left out: a t_c fitted to the run's own nu(t) would put it on Eq. 32 by construction.
Fig. 16 plots eps_zz (compression positive, so a dilating bed has eps_zz < 0 and Eq. 34's
-t/t_c), relative to its value at the start of the window."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import model
from ..run_summary import creep_averages, creep_mask
from ._common import analyse, as_run, colours, label_run, long_table, save
from .placeholder import NotSupported


def _make(runs, out_base, which):
    runs = sorted((as_run(r) for r in runs), key=lambda r: r.nu_0)
    fig, ax = plt.subplots(figsize=(4.8, 3.4))
    rows, xmax = [], 0.0
    for run, c in zip(runs, colours(len(runs))):
        ts, info = analyse(run)
        tc = creep_averages(run)["t_c"]
        if info["regime"] != "dense" or not np.isfinite(tc):
            continue
        w = creep_mask(ts, info)
        x = (ts["t"][w] - info["t_transient"]) / tc
        y = ts["nu"][w] / ts["nu"][w].iloc[0] if which == 15 else ts["eps_zz"][w] - ts["eps_zz"][w].iloc[0]
        ax.plot(x, y, color=c, label=label_run(run))
        xmax = max(xmax, float(x.max()))
        rows.append(long_table("a", f"nu0={run.nu_0:.3f}", x, y, "t_over_tc",
                               "nu_over_nu0" if which == 15 else "eps_zz",
                               t_c_s=tc, R_mean=creep_averages(run)["R_mean"]))
    if not rows:
        raise NotSupported(f"Fig. {which} needs dense runs with t_c from Eq. 30 (<R> > 1, a fluid record)")
    xl = np.linspace(0, xmax, 20)
    yl = 1 - xl if which == 15 else model.eps_zz_creep_linear(xl, 1.0)
    ax.plot(xl, yl, "k--", label="Eq. 32" if which == 15 else "Eq. 34")
    rows.append(long_table("a", "model", xl, yl, "t_over_tc",
                           "nu_over_nu0" if which == 15 else "eps_zz"))
    ax.ticklabel_format(axis="both", style="sci", scilimits=(-2, 3), useOffset=False)
    ax.set_xlabel(r"$t/t_c$ (-)")
    ax.set_ylabel(r"$\nu/\nu_0$ (-)" if which == 15 else r"$\varepsilon_{zz}$ (-)")
    ax.legend(loc="lower left")
    ax.grid(alpha=0.3)
    return save(fig, out_base, pd.concat(rows, ignore_index=True))


def make15(runs, out_base: str) -> dict:
    return _make(runs, out_base, 15)


def make16(runs, out_base: str) -> dict:
    return _make(runs, out_base, 16)
