"""Fig. 6: excess pore pressure at the base p_f(z=0, t) and dilatancy tan psi(t) for
several nu_0, with the paper's trigger t_trig (dashed line, dot at psi = 0) and the end of
dilation t_fail (dotted; postproc.failure) of the beds that fail; the tilt transient
(excluded from every decision) shaded. tan psi is not drawn where the bed is at rest
(|eps_dot_zx| < rest_rate): there it is the ratio of two noises (the arrested dense beds
reach |tan psi| ~ 60 at |eps_dot_zx| ~ 1e-8 .. 3e-5 1/s, where a creeping or flowing bed
shears at 0.1 1/s and more), and would set the panel's range."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ..observables import running_median
from ._common import analyse, as_run, colours, label_run, long_table, save


def moving(ts: pd.DataFrame, values, rest_rate: float) -> np.ndarray:
    """``values`` (one per sample of ts) where the bed shears (|eps_dot_zx| >= rest_rate,
    1/s, either sign), NaN where it is at rest."""
    return np.where(np.abs(ts["eps_dot_zx"].to_numpy(float)) >= rest_rate, np.asarray(values, float), np.nan)


def make(runs, out_base: str, smooth: int = 9, rest_rate: float = 1e-3) -> dict:
    """tan psi is drawn raw (thin) and median-filtered over ``smooth`` samples (the
    trigger filter, thick), both only where the bed shears (``moving``)."""
    runs = sorted((as_run(r) for r in runs), key=lambda r: r.nu_0)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8.5, 3.3))
    rows = []
    for run, c in zip(runs, colours(len(runs))):
        ts, trig = analyse(run)
        lab = label_run(run)
        s = f"nu0={run.nu_0:.3f}"
        if "p_f0" in ts:
            a1.plot(ts["t"], ts["p_f0"], color=c, label=lab)
            rows.append(long_table("a", s, ts["t"], ts["p_f0"], "t_s", "p_f0_Pa"))
        f = moving(ts, running_median(ts["tan_psi"], smooth), rest_rate)
        raw = moving(ts, ts["tan_psi"], rest_rate)
        a2.plot(ts["t"], raw, color=c, lw=0.4, alpha=0.5)
        a2.plot(ts["t"], f, color=c, lw=1.5, label=lab)
        rows += [long_table("b", s + ":raw", ts["t"], raw, "t_s", "tan_psi"),
                 long_table("b", s + ":filtered", ts["t"], f, "t_s", "tan_psi")]
        tt, tf = trig["t_trig"], trig["t_fail"]
        if np.isfinite(tt):
            for a in (a1, a2):
                a.axvline(tt, color=c, ls="--", lw=0.8)
            a2.plot([tt], [0.0], "o", color=c, ms=4)
            rows.append(long_table("b", s + ":trigger", [tt], [0.0], "t_s", "tan_psi"))
        if np.isfinite(tf):
            for a in (a1, a2):
                a.axvline(tf, color=c, ls=":", lw=0.8)
            rows.append(long_table("a", s + ":t_fail", [tf], [0.0], "t_s", "p_f0_Pa"))
        t_tr = trig["t_transient"]
    if runs:
        for a in (a1, a2):
            a.axvspan(0.0, t_tr, color="grey", alpha=0.15, lw=0)
    a1.set_xlabel("t (s)")
    a1.set_ylabel(r"$p_f(z=0)$ (Pa)")
    a2.set_xlabel("t (s)")
    a2.set_ylabel(r"$\tan\psi$ (-)")
    a2.axhline(0, color="k", lw=0.5)
    a1.legend(loc="lower right")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
