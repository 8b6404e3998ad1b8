"""Fig. S3: validation sheet of the LBM fluid solver (lbmcore), from
postproc.validation_data: (a) Poiseuille profile vs the parabola, (b) Poiseuille error
vs resolution (BGK second order, TRT exact), (c) Taylor-Green decay-rate error vs
resolution with the fitted convergence order, (d) drag of a simple cubic array of
spheres vs the Sangani-Acrivos series at a/dx = 4 and 6.

make(data, out_base): data = a validation CSV path, its DataFrame, or None / an empty
list (the workflow passes no runs): then the lbmcore cases are run here (~1 min)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ._common import save


def order(x, y) -> float:
    """Least-squares slope of log y vs log x, sign flipped (convergence order)."""
    return float(-np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(y, float)), 1)[0])


def make(data, out_base: str) -> dict:
    if data is None or (isinstance(data, (list, tuple)) and not data):
        from .. import validation_data
        df = validation_data.collect()
    elif isinstance(data, pd.DataFrame):
        df = data
    else:
        df = pd.read_csv(data[0] if isinstance(data, (list, tuple)) else data)
    fig, axes = plt.subplots(2, 2, figsize=(8.5, 6.4))
    (a, b), (c, d) = axes
    P = df[df.case == "poiseuille_profile"]
    H = float(P["H_m"].iloc[0])
    for (s, g), m in zip(P.groupby("series", sort=False), ("o", "x")):
        a.plot(g["y"] * 1e3, g["x"] / H, m, ms=5, label=f"LBM {s}")
    zz = np.linspace(0, H, 100)
    g0 = P[P.series == P.series.iloc[0]]
    umax = float(np.max(g0["ref"]))
    a.plot(umax * 4 * zz / H * (1 - zz / H) * 1e3, zz / H, "k-", lw=1, label="parabola (exact)")
    a.set_xlabel(r"$u_x$ (mm/s)")
    a.set_ylabel(r"$z/H$ (-)")
    a.set_title("(a) Poiseuille channel", fontsize=9)
    E = df[df.case == "poiseuille_error"]
    for s, g in E.groupby("series", sort=False):
        y = np.maximum(g["y"], 1e-16)
        lab = f"{s}" + (f", order {order(g['x'], y):.2f}" if (g["y"] > 1e-9).all() else " (round-off)")
        b.loglog(g["x"], y, "o-", label=lab)
    be = E[E.series.str.startswith("BGK")]
    if len(be):
        x = be["x"].to_numpy(float)
        b.loglog(x, be["y"].iloc[0] * (x[0] / x) ** 2, "k--", lw=0.8, label=r"$\propto n_z^{-2}$")
    b.set_xlabel(r"$n_z$ (nodes across the channel)")
    b.set_ylabel(r"max $|u-u_{exact}|/u_{max}$ (-)")
    b.set_title("(b) Poiseuille error vs resolution", fontsize=9)
    T = df[df.case == "tgv_error"]
    for s, g in T.groupby("series", sort=False):
        c.loglog(g["x"], g["y"], "o-", label=f"{s}, order {order(g['x'], g['y']):.2f}")
    if len(T):
        x = np.unique(T["x"].to_numpy(float))
        c.loglog(x, T["y"].max() * (x[0] / x) ** 2, "k--", lw=0.8, label=r"$\propto N^{-2}$")
        c.axhline(0.01, color="r", lw=0.6, ls=":", label="1 % (target)")
    c.set_xlabel(r"$N$ (nodes per wavelength)")
    c.set_ylabel(r"$|k_{LBM}/k_{exact} - 1|$ (-)")
    c.set_title("(c) Taylor-Green decay rate", fontsize=9)
    D = df[df.case == "sphere_drag"]
    for (s, g), m in zip(D.groupby("series", sort=False), ("o", "s")):
        d.plot(g["x"], g["y"], m + "-", label=s)
        for x, y, e in zip(g["x"], g["y"], g["rel_error"]):
            d.annotate(f"{100 * e:+.1f} %", (x, y), textcoords="offset points", xytext=(6, 0),
                       fontsize=7, va="center")
    if len(D):
        d.axhline(float(D["ref"].iloc[0]), color="k", lw=1,
                  label=f"Sangani-Acrivos, c = {float(D['c'].iloc[0]):.4f}")
        d.set_xlim(D["x"].min() - 1, D["x"].max() + 2)
    d.set_xlabel(r"$a/\Delta x$ (-)")
    d.set_ylabel(r"$K = F/(6\pi\eta a U_s)$ (-)")
    d.set_title("(d) drag, simple cubic array of spheres", fontsize=9)
    for ax, cs in ((b, E), (c, T)):
        if len(cs):
            v = np.unique(cs["x"].to_numpy(float))
            ax.minorticks_off()
            ax.set_xticks(v, [f"{x:g}" for x in v])
    for ax in axes.ravel():
        ax.grid(alpha=0.3, which="both")
        ax.legend(loc="best", fontsize=7)
    fig.tight_layout()
    return save(fig, out_base, df)
