"""Fig. 8: trigger time t_trig and nu_trig/nu_0 vs nu_0 per theta, with model lines, over
the paper's range nu_0 >= 0.60 (_runtable.paper_range: the dense beds its Fig. 8 plots);
a failing bed below it (0.59) is marked with an open symbol, left out of every fit here:
(a) Eq. 36, t_trig = K nu_0^2 (nu_0 - nu*) / (1 - nu_0)^3, K (s) fitted per angle
    (fits.fit_trigger_scaling) to the filled points, nu* from Eq. 13 (_runtable.model_fits,
    every dense run);
(b) Eq. 37, nu_trig/nu_0 = 1 - a (nu_0 - nu*) eps_zx^trig with a, nu* from Eq. 13
    and the mean failure strain of the angle's filled points (no free parameter); dotted:
    the same with Eq. 35's prefactor fitted to the filled points of every angle with nu*
    fixed (_runtable.eq35_prefactor) and their mean failure strain, i.e. 1 minus Fig. 17's
    dotted line.
Only dense runs that fail (_runtable.failing) have a t_trig; arrested and undecided runs
are left out. nu_trig/nu_0 divides by the
measured nu at the first sample (as Fig. 15), not the nominal nu_0 of run.json, so
that the plotted ratio is the relative compaction/dilation of the bed itself. CSV series
theta=<th> (filled), theta=<th>:below_range (open), theta=<th>:Eq36, theta=<th>:Eq37, Eq37_fit."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import fits, model
from ._common import colours, long_table, save
from ._runtable import PAPER_NU0_MIN, eq35_prefactor, failing, model_fits, paper_range, run_table
from .placeholder import NotSupported


def make(runs, out_base: str) -> dict:
    tab = run_table(runs)
    mf = model_fits(tab)
    a, ns = mf["a"][0], mf["nu_star"][0]
    if not (np.isfinite(a) and np.isfinite(ns)):
        raise NotSupported("Fig. 8 needs a and nu* (Eq. 13): " + "; ".join(mf["notes"]))
    dil, below = paper_range(failing(tab))
    if dil.empty:
        raise NotSupported(f"Fig. 8 needs dense runs with nu_0 >= {PAPER_NU0_MIN:g} that fail (a trigger)")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8.5, 3.4))
    rows = []
    x_lo = min(dil["nu_0"].min(), below["nu_0"].min() if len(below) else np.inf) - 0.005
    x_lo = max(x_lo, ns)
    xl = np.linspace(x_lo, dil["nu_0"].max() + 0.005, 60)
    ths = sorted(dil["theta_deg"].unique())
    for th, c in zip(ths, colours(len(ths))):
        g = dil[dil["theta_deg"] == th]
        s = f"theta={th:g}"
        lab = rf"$\theta$ = {th:g}°"
        a1.plot(g["nu_0"], g["t_trig"], "o", color=c, label=lab)
        y = g["nu_trig"] / g["nu_start"]
        a2.plot(g["nu_0"], y, "o", color=c, label=lab)
        rows += [long_table("a", s, g["nu_0"], g["t_trig"], "nu_0", "t_trig_s", theta_deg=th),
                 long_table("b", s, g["nu_0"], y, "nu_0", "nu_trig_over_nu0", theta_deg=th)]
        gb = below[below["theta_deg"] == th]
        if len(gb):
            yb = gb["nu_trig"] / gb["nu_start"]
            a1.plot(gb["nu_0"], gb["t_trig"], "o", mfc="none", color=c)
            a2.plot(gb["nu_0"], yb, "o", mfc="none", color=c)
            rows += [long_table("a", s + ":below_range", gb["nu_0"], gb["t_trig"], "nu_0", "t_trig_s", theta_deg=th),
                     long_table("b", s + ":below_range", gb["nu_0"], yb, "nu_0", "nu_trig_over_nu0", theta_deg=th)]
        K = fits.fit_trigger_scaling(g["nu_0"], g["t_trig"], ns)
        a1.plot(xl, model.t_trig_scaling(xl, ns, K["K"]), "-", color=c, lw=1)
        rows.append(long_table("a", s + ":Eq36", xl, model.t_trig_scaling(xl, ns, K["K"]), "nu_0",
                               "t_trig_s", theta_deg=th, K_s=K["K"], nu_star=ns))
        e = float(g["eps_zx_trig"].mean())
        yl = model.nu_trig_over_nu0(xl, a, ns, e)
        a2.plot(xl, yl, "-", color=c, lw=1)
        rows.append(long_table("b", s + ":Eq37", xl, yl, "nu_0", "nu_trig_over_nu0", theta_deg=th,
                               a=a, nu_star=ns, eps_zx_trig_mean=e))
    p35 = eq35_prefactor(dil, ns)
    af, e_all = p35["a"][0], p35["eps"]
    if np.isfinite(af) and np.isfinite(e_all):
        yl = model.nu_trig_over_nu0(xl, af, ns, e_all)
        a2.plot(xl, yl, "k:", lw=1, label=rf"Eq. 37, $a$ fitted (Eq. 35) = {af:.2f}, "
                                           rf"$\langle\varepsilon_{{zx}}^{{trig}}\rangle$ = {e_all:.3g}")
        rows.append(long_table("b", "Eq37_fit", xl, yl, "nu_0", "nu_trig_over_nu0", a=af, nu_star=ns,
                               eps_zx_trig_mean=e_all))
    a1.plot([], [], "k-", lw=1, label=rf"Eq. 36, $K$ fitted, $\nu^*$ = {ns:.3f}")
    a2.plot([], [], "k-", lw=1, label=rf"Eq. 37, $a$ = {a:.2f}, $\langle\varepsilon_{{zx}}^{{trig}}\rangle_\theta$")
    if len(below):
        for ax in (a1, a2):
            ax.plot([], [], "ko", mfc="none", label=rf"$\nu_0 < {PAPER_NU0_MIN:g}$ (not in the paper's figure; not fitted)")
    a1.set_ylabel(r"$t_{trig}$ (s)")
    a2.set_ylabel(r"$\nu_{trig}/\nu_0$ (-)")
    for ax in (a1, a2):
        ax.set_xlabel(r"$\nu_0$ (-)")
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=7)
    a2.ticklabel_format(axis="y", useOffset=False)
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
