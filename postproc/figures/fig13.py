"""Fig. 13: peak dilatancy tan psi+ vs nu_0 with the linear fit of Eq. 13,
tan psi+ = a (nu_0 - nu*). tan psi+ = the peak of the filtered tan psi at the start of the
creep (the early window after the tilt transient: postproc.failure). The fit is the
report's (postproc.model_constants over the same runs): every dense run of every angle
(tan psi+ does not depend on theta in the model); with several angles, each angle's own
fit is drawn dashed (the check of that); runs of the other regimes are drawn open, not
fitted."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import model
from ._common import colours, long_table, save
from ._runtable import model_fits, run_table
from .placeholder import NotSupported


def make(runs, out_base: str) -> dict:
    tab = run_table(runs)
    mf = model_fits(tab)
    (a, ea), (ns, ens) = mf["a"], mf["nu_star"]
    if not (np.isfinite(a) and np.isfinite(ns)):
        raise NotSupported("Fig. 13 needs a and nu* (Eq. 13): " + "; ".join(mf["notes"]))
    fig, ax = plt.subplots(figsize=(4.5, 3.3))
    rows = []
    ths = sorted(tab["theta_deg"].unique())
    for th, c in zip(ths, colours(len(ths))):
        g = tab[tab["theta_deg"] == th]
        ok = (g["regime"] == "dense").to_numpy(bool)
        ax.plot(g.loc[ok, "nu_0"], g.loc[ok, "tan_psi_plus"], "o", color=c, label=rf"$\theta$ = {th:g}° (dense)")
        if (~ok).any():
            ax.plot(g.loc[~ok, "nu_0"], g.loc[~ok, "tan_psi_plus"], "o", mfc="none", color=c)
        rows.append(long_table("a", f"theta={th:g}", g["nu_0"], g["tan_psi_plus"], "nu_0", "tan_psi_plus",
                               fitted=ok, regime=g["regime"].to_numpy(), theta_deg=th))
        if float(th) in mf["eq13_theta"] and len(ths) > 1:   # this angle's own fit (the model has no theta)
            (at, _), (nst, _) = mf["eq13_theta"][float(th)]
            xt = np.linspace(nst, tab["nu_0"].max() + 0.005, 50)
            ax.plot(xt, model.tan_psi_peak(xt, at, nst), "--", color=c, lw=0.9,
                    label=rf"{th:g}° alone: $a$ = {at:.2f}, $\nu^*$ = {nst:.3f}")
            rows.append(long_table("a", f"fit_Eq13_theta={th:g}", xt, model.tan_psi_peak(xt, at, nst), "nu_0",
                                   "tan_psi_plus", theta_deg=th))
    if (tab["regime"] != "dense").any():
        ax.plot([], [], "o", mfc="none", color="grey", label="other regimes (not fitted)")
    xl = np.linspace(ns, tab["nu_0"].max() + 0.005, 50)
    yl = model.tan_psi_peak(xl, a, ns)
    ax.plot(xl, yl, "-", color="k",
            label=rf"Eq. 13: $a$ = {a:.2f} $\pm$ {ea:.2f}, $\nu^*$ = {ns:.4f} $\pm$ {ens:.4f}")
    rows.append(long_table("a", "fit_Eq13", xl, yl, "nu_0", "tan_psi_plus"))
    ax.set_xlabel(r"$\nu_0$ (-)")
    ax.set_ylabel(r"$\tan\psi^+$ (-)")
    ax.legend(loc="upper left", fontsize=7)
    ax.grid(alpha=0.3)
    t = pd.concat(rows, ignore_index=True)
    fp = {"a": a, "a_err": ea, "nu_star": ns, "nu_star_err": ens}
    for k, v in fp.items():
        t[k] = v
    return save(fig, out_base, t) | {"fit": fp}
