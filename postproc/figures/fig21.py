"""Fig. 21: creep-averaged <R> vs tan(theta) of the dense runs, with Eq. 42,
R(theta) = tan theta / (mu*(theta) + a b (nu_0 - nu*)),
mu*(theta) = tan theta_r + s (tan theta - tan theta_r) (Eq. 41 with the repose condition
mu*(theta_r) = tan theta_r), one curve per nu_0, and the paper's linear approximation
<R> = tan theta / tan theta_r (dashed; s = 0 and no dilatancy term). Constants from
_runtable.model_fits: nu* (Eq. 13), ab (Eq. 28), s (Eq. 41). ``theta_r_deg`` given (the
material's stop angle from the dry tilting tests): theta_r fixed and only s fitted; else
s and theta_r fitted."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import model
from ._common import colours, long_table, save
from ._runtable import dense, fmt_pm, model_fits, run_table
from .placeholder import NotSupported


def make(runs, out_base: str, theta_r_deg: float | None = None) -> dict:
    tab = run_table(runs)
    mf = model_fits(tab, theta_r_deg)
    s, tr, mr, ab, ns = (mf[k][0] for k in ("s", "theta_r_deg", "mu_star_r", "ab", "nu_star"))
    if not np.all(np.isfinite([s, tr, mr, ab, ns])):
        raise NotSupported("Fig. 21 needs s, theta_r (Eq. 41) and ab, nu* (Eqs. 28, 13): "
                         + "; ".join(mf["notes"]))
    d = dense(tab)
    d = d[np.isfinite(d["R_mean"].astype(float))]
    consts = {"s": s, "s_err": mf["s"][1], "theta_r_deg": tr, "theta_r_deg_err": mf["theta_r_deg"][1],
              "mu_star_r": mr, "ab": ab, "nu_star": ns, "theta_r_measured": mf["theta_r_measured"]}
    fig, ax = plt.subplots(figsize=(5.0, 3.6))
    rows = []
    nus = sorted(d["nu_0"].unique())
    thl = np.linspace(min(tr, d["theta_deg"].min()) - 1.0, d["theta_deg"].max() + 2.0, 80)
    Tl = np.tan(np.deg2rad(thl))
    for nu, c in zip(nus, colours(len(nus))):
        g = d[d["nu_0"] == nu]
        T = np.tan(np.deg2rad(g["theta_deg"]))
        sn = f"nu0={nu:.3f}"
        ax.plot(T, g["R_mean"], "o", color=c, label=rf"$\nu_0$ = {nu:.2f}")
        yl = model.R_theta(thl, mr, s, tr, ab, 1.0, nu, ns)
        ax.plot(Tl, yl, "-", color=c, lw=1)
        rows += [long_table("a", sn, T, g["R_mean"], "tan_theta", "R_mean", nu_0=nu,
                            theta_deg=g["theta_deg"].to_numpy(), **consts),
                 long_table("a", sn + ":Eq42", Tl, yl, "tan_theta", "R_mean", nu_0=nu, theta_deg=thl, **consts)]
    ylin = model.R_theta_linear(thl, tr)
    ax.plot(Tl, ylin, "k--", lw=0.8, label=r"$\tan\theta/\tan\theta_r$ (linear approximation)")
    rows.append(long_table("a", "linear", Tl, ylin, "tan_theta", "R_mean", theta_deg=thl, **consts))
    how = "measured stop angle" if mf["theta_r_measured"] else "fitted"
    ax.plot([], [], "k-", lw=1, label=rf"Eq. 42: $s$ = {fmt_pm(mf['s'])}, $\theta_r$ = "
                                      rf"{fmt_pm(mf['theta_r_deg'])}° ({how})")
    ax.axvline(np.tan(np.deg2rad(tr)), color="grey", lw=0.6, ls=":")
    ax.set_xlabel(r"$\tan\theta$ (-)")
    ax.set_ylabel(r"$\langle R\rangle$ (-)")
    ax.legend(loc="best", fontsize=7)
    ax.grid(alpha=0.3)
    return save(fig, out_base, pd.concat(rows, ignore_index=True)) | {"constants": consts}
