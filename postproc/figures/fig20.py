"""Fig. 20: fabric anisotropy a_c vs eps_zx for every theta at one (dense) nu_0
(paper: theta = 24, 26, 28 deg at nu_0 = 0.63), the strain at the trigger eps_zx^trig
marked (dense runs that fail); the arrows mark a_c0, the anisotropy the bed has when the
creep starts (the first contact sample after the tilt transient, postproc.failure). Panel
b: a_c0 vs tan theta with a straight-line fit, a_c0 = k0 + k1 tan theta (the paper's
Eq. 40 relates a_c0 to the slope; both constants are fitted here, fits.fit_linear).
a_c from observables.fabric_series via fig18_19.contact_series."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import fits, run_summary
from ._common import analyse, as_run, colours, long_table, save
from .fig18_19 import contact_series


def initial_anisotropy(run) -> float:
    """a_c at the first contact sample at or after the end of the tilt transient
    (run_summary.contact_averages' a_c0)."""
    contact_series(run)   # ValueError for a run without contacts
    return run_summary.contact_averages(run)["a_c0"]


def make(runs, out_base: str) -> dict:
    runs = sorted((as_run(r) for r in runs), key=lambda r: r.theta_deg)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(8.5, 3.4))
    rows, a0 = [], []
    for run, c in zip(runs, colours(len(runs))):
        df = contact_series(run)
        _, info = analyse(run)
        s = f"theta={run.theta_deg:g}"
        ax.plot(df["eps_zx"], df["a_c"], "o-", ms=3, color=c,
                label=rf"$\theta$ = {run.theta_deg:g}°, $\nu_0$ = {run.nu_0:.2f}")
        rows.append(long_table("a", s, df["eps_zx"], df["a_c"], "eps_zx", "a_c",
                               nu_0=run.nu_0, theta_deg=run.theta_deg))
        ac0 = initial_anisotropy(run)
        a0.append((run.theta_deg, ac0))
        ax.annotate("", xy=(0.0, ac0), xytext=(-0.08, ac0), xycoords=("axes fraction", "data"),
                    arrowprops={"arrowstyle": "->", "color": c})
        rows.append(long_table("a", s + ":a_c0", [np.nan], [ac0], "eps_zx", "a_c", nu_0=run.nu_0,
                               theta_deg=run.theta_deg))
        if info["fails"] == 1.0 and np.isfinite(info["t_trig"]):
            ax.axvline(info["eps_zx_trig"], color=c, ls="--", lw=0.8)
            rows.append(long_table("a", s + ":failure", [info["eps_zx_trig"]], [np.nan], "eps_zx",
                                   "a_c", nu_0=run.nu_0, theta_deg=run.theta_deg))
    T = np.tan(np.deg2rad([t for t, _ in a0]))
    A = np.array([v for _, v in a0])
    bx.plot(T, A, "o", color="k", label=r"$a_{c0}$")
    rows.append(long_table("b", "a_c0", T, A, "tan_theta", "a_c0"))
    ok = np.isfinite(A)
    if ok.sum() >= 2:
        f = fits.fit_linear(T[ok], A[ok])
        xl = np.linspace(T.min(), T.max(), 10)
        yl = f["slope"] * xl + f["intercept"]
        e1 = f.err("slope") if f.dof > 0 else np.nan
        bx.plot(xl, yl, "k-", lw=1, label=rf"Eq. 40 (linear fit): $k_1$ = {f['slope']:.3g}"
                                          + (rf" $\pm$ {e1:.2g}" if np.isfinite(e1) else ""))
        rows.append(long_table("b", "Eq40_fit", xl, yl, "tan_theta", "a_c0", k1=f["slope"], k0=f["intercept"],
                               k1_err=e1))
    ax.set_xlabel(r"$\varepsilon_{zx}$ (-)")
    ax.set_ylabel(r"$a_c$ (-)")
    ax.legend(loc="best", fontsize=7, title=r"dashed: $\varepsilon_{zx}^{trig}$; arrows: $a_{c0}$")
    bx.set_xlabel(r"$\tan\theta$ (-)")
    bx.set_ylabel(r"$a_{c0}$ (-)")
    bx.legend(loc="best", fontsize=7)
    for a in (ax, bx):
        a.grid(alpha=0.3)
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
