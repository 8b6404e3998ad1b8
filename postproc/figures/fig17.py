"""Fig. 17: t_trig/t_c vs nu_0 with the model line of Eq. 35,
t_trig/t_c = a (nu_0 - nu*) eps_zx^trig, over the paper's range nu_0 >= 0.60
(_runtable.paper_range: the dense beds its Fig. 17 plots); a failing bed below it (0.59)
is marked with an open symbol and left out of the line's numbers: solid = prediction with
a, nu* from Eq. 13 (every dense run) and the mean failure strain <eps_zx^trig> of the
filled points (no free parameter); dotted = the same line with the prefactor a fitted to
the filled points (nu* fixed; _runtable.eq35_prefactor). t_c from Eq. 30 with the
creep-averaged <R> (run_summary.creep_averages); a run without one (<R> <= 1, no fluid) is
left out, never given a t_c fitted to its own creep. CSV series theta=<th> (filled),
theta=<th>:below_range (open), Eq35, Eq35_fit."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import model
from ._common import colours, long_table, save
from ._runtable import PAPER_NU0_MIN, eq35_prefactor, failing, fmt_pm, model_fits, paper_range, run_table
from .placeholder import NotSupported


def make(runs, out_base: str) -> dict:
    tab = run_table(runs)
    mf = model_fits(tab)
    a, ns = mf["a"][0], mf["nu_star"][0]
    d = failing(tab)
    d = d[np.isfinite(d["t_c"].astype(float)) & (d["t_c"] > 0)].copy()
    d, below = paper_range(d)
    p35 = eq35_prefactor(d, ns)
    e = p35["eps"]
    if d.empty or not np.isfinite(a * ns * e):
        raise NotSupported(f"Fig. 17 needs dense runs with nu_0 >= {PAPER_NU0_MIN:g} that fail with t_c (Eq. 30: "
                           "<R> > 1, a fluid record) and a, nu* (Eq. 13): " + "; ".join(mf["notes"]))
    d["y"] = d["t_trig"] / d["t_c"]
    below = below.assign(y=below["t_trig"] / below["t_c"])
    fig, ax = plt.subplots(figsize=(4.8, 3.5))
    rows = []
    ths = sorted(set(d["theta_deg"]) | set(below["theta_deg"]))
    for th, c in zip(ths, colours(len(ths))):
        for g, sfx, mfc in ((d[d["theta_deg"] == th], "", None), (below[below["theta_deg"] == th], ":below_range", "none")):
            if g.empty:
                continue
            ax.plot(g["nu_0"], g["y"], "o", color=c, mfc=mfc, label=rf"$\theta$ = {th:g}°" if not sfx else None)
            rows.append(long_table("a", f"theta={th:g}{sfx}", g["nu_0"], g["y"], "nu_0", "t_trig_over_tc",
                                   theta_deg=th, t_trig_s=g["t_trig"].to_numpy(), t_c_s=g["t_c"].to_numpy(),
                                   eps_zx_trig=g["eps_zx_trig"].to_numpy()))
    x_lo = max(ns, min(d["nu_0"].min(), below["nu_0"].min() if len(below) else np.inf) - 0.005)
    xl = np.linspace(x_lo, d["nu_0"].max() + 0.005, 40)
    yl = model.t_trig_over_tc(xl, a, ns, e)
    ax.plot(xl, yl, "k-", label=rf"Eq. 35: $a$ = {a:.2f}, $\nu^*$ = {ns:.3f}, "
                                rf"$\langle\varepsilon_{{zx}}^{{trig}}\rangle$ = {e:.3g}")
    rows.append(long_table("a", "Eq35", xl, yl, "nu_0", "t_trig_over_tc", a=a, nu_star=ns,
                           eps_zx_trig_mean=e))
    af = p35["a"]   # the prefactor fitted to the filled points with nu* fixed
    yf = model.t_trig_over_tc(xl, af[0], ns, e)
    ax.plot(xl, yf, "k:", label=rf"Eq. 35, $a$ fitted = {fmt_pm(af)}")
    rows.append(long_table("a", "Eq35_fit", xl, yf, "nu_0", "t_trig_over_tc", a=af[0], a_err=af[1],
                           nu_star=ns, eps_zx_trig_mean=e))
    if len(below):
        ax.plot([], [], "ko", mfc="none", label=rf"$\nu_0 < {PAPER_NU0_MIN:g}$ (not in the paper's figure; not fitted)")
    ax.set_xlabel(r"$\nu_0$ (-)")
    ax.set_ylabel(r"$t_{trig}/t_c$ (-)")
    ax.legend(loc="upper left", fontsize=7)
    ax.grid(alpha=0.3)
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
