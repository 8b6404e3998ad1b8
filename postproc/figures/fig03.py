"""Fig. 3: snapshot of one run at one sample time, a 3D render with matplotlib
(mplot3d): grains as points (area ~ r^2) coloured by their speed |v|, fixed base
grains grey; force-carrying contacts (fn > 0) as segments from grain 1 along the
branch vector l, line width ~ fn (the ``max_contacts`` strongest shown); and, beside
it, the excess pore pressure profile p_f(z) of the fluid layers at that time.

Sample time: ``t`` given -> the contact sample nearest to it; default: the contact
sample nearest to the strongest suction at the base (minimum of p_f(z=0, t) over the
creep phase 0 < t <= t_trig), else the middle of the run (no trigger or no fluid). Grains and fluid are taken at their sample nearest
to that time. x, y are wrapped into the periodic cell [0, L_x) x [0, L_y).

CSV columns: kind (grain / base_grain / contact / p_f), t, x, y, z (m; for p_f:
z only), x2, y2, z2 (contact end, m), value (grain |v| m/s, contact fn N,
p_f Pa), r (m)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib import colors
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: F401  (registers 3d)

from ._common import analyse, as_run, label_run, needs_grains, record, save


def _nearest(values, t):
    v = np.unique(np.asarray(values, float))
    return float(v[np.argmin(np.abs(v - t))])


def snapshot_time(run, t=None) -> float:
    tc = run.contacts["t"] if run.contacts is not None and len(run.contacts) else run.grains["t"]
    tv = np.unique(tc.to_numpy(float))
    if t is not None:
        return _nearest(tv, t)
    series, trig = analyse(run)
    tt = trig["t_trig"]
    w = (series["t"] > 0) & (series["t"] <= tt)
    if np.isfinite(tt) and "p_f0" in series and w.any():
        return _nearest(tv, float(series["t"][w].iloc[int(np.argmin(series["p_f0"][w].to_numpy()))]))
    return _nearest(tv, 0.5 * (tv[0] + tv[-1]))


def snapshot(run, t=None, max_contacts=1500) -> pd.DataFrame:
    """The plotted numbers (CSV layout of the module docstring)."""
    m = run.meta
    ts = snapshot_time(run, t)
    G = run.grains[run.grains["t"] == _nearest(run.grains["t"], ts)]
    Lx, Ly = float(m["L_x"]), float(m["L_y"])
    x, y = np.mod(G["x"].to_numpy(float), Lx), np.mod(G["y"].to_numpy(float), Ly)
    speed = np.sqrt(G["vx"] ** 2 + G["vy"] ** 2 + G["vz"] ** 2).to_numpy(float)
    fixed = G["fixed"].to_numpy(bool)
    rows = [pd.DataFrame({"kind": np.where(fixed, "base_grain", "grain"), "t": ts, "x": x, "y": y,
                          "z": G["z"].to_numpy(float), "value": speed, "r": G["r"].to_numpy(float)})]
    if run.contacts is not None and len(run.contacts):
        C = run.contacts[(run.contacts["t"] == ts) & (run.contacts["fn"] > 0)]
        C = C.nlargest(max_contacts, "fn")
        pos = pd.DataFrame({"id": G["id"].to_numpy(), "x": x, "y": y, "z": G["z"].to_numpy(float)})
        P = C[["id1"]].merge(pos, left_on="id1", right_on="id", how="left")
        ok = np.isfinite(P["x"].to_numpy(float))
        C, P = C[ok], P[ok]
        rows.append(pd.DataFrame({"kind": "contact", "t": ts, "x": P["x"].to_numpy(), "y": P["y"].to_numpy(),
                                  "z": P["z"].to_numpy(), "x2": P["x"].to_numpy() + C["lx"].to_numpy(),
                                  "y2": P["y"].to_numpy() + C["ly"].to_numpy(),
                                  "z2": P["z"].to_numpy() + C["lz"].to_numpy(),
                                  "value": C["fn"].to_numpy(float)}))
    if run.fluid is not None and len(run.fluid):
        F = run.fluid[run.fluid["t"] == _nearest(run.fluid["t"], ts)]
        rows.append(pd.DataFrame({"kind": "p_f", "t": ts, "z": F["z"].to_numpy(float),
                                  "value": F["p_f"].to_numpy(float)}))
    return pd.concat(rows, ignore_index=True)


def make(runs, out_base: str, t=None, max_contacts: int = 1500) -> dict:
    run = as_run(runs[0] if isinstance(runs, (list, tuple)) else runs)
    rec = record(run)
    if rec is not None and rec.get("snapshot") is not None and t is None:
        tab = rec["snapshot"]                     # a reduced record: the snapshot it keeps
    else:
        needs_grains(run, "Fig. 3 (snapshot)" if t is None else f"Fig. 3 at t = {t} s")
        tab = snapshot(run, t, max_contacts)
    m, d = run.meta, run.d
    fig = plt.figure(figsize=(8.0, 5.0))
    ax = fig.add_axes([0.0, 0.04, 0.56, 0.86], projection="3d")
    gr, base = tab[tab.kind == "grain"], tab[tab.kind == "base_grain"]
    # marker area ~ r^2, scaled so that a grain of diameter d spans ~ its size in the cell
    scale = (0.3 * 8.0 * 72 / (float(m["L_x"] + m["L_y"]) / d)) ** 2 / (0.5 * d) ** 2
    norm = colors.Normalize(0.0, max(float(gr["value"].max()), 1e-12))
    ax.scatter(base["x"] / d, base["y"] / d, base["z"] / d, s=scale * base["r"] ** 2, c="0.7",
               alpha=0.5, depthshade=False, linewidths=0)
    sc = ax.scatter(gr["x"] / d, gr["y"] / d, gr["z"] / d, s=scale * gr["r"] ** 2, c=gr["value"],
                    cmap="viridis", norm=norm, alpha=0.35, depthshade=True, linewidths=0)
    ct = tab[tab.kind == "contact"]
    if len(ct):
        seg = np.stack([ct[["x", "y", "z"]].to_numpy(float), ct[["x2", "y2", "z2"]].to_numpy(float)], axis=1) / d
        lw = 0.3 + 2.7 * ct["value"].to_numpy(float) / float(ct["value"].max())
        ax.add_collection3d(Line3DCollection(seg, linewidths=lw, colors="crimson", alpha=0.8))
    ax.set_xlabel(r"$x/d$ (-)")
    ax.set_ylabel(r"$y/d$ (-)")
    ax.set_zlabel(r"$z/d$ (-)", labelpad=8)
    ax.set_box_aspect((float(m["L_x"]), float(m["L_y"]), float(m["z_base"] + m["H_s"])))
    ax.view_init(elev=12, azim=-60)
    t0 = float(tab["t"].iloc[0])
    ax.set_title(f"{label_run(run, theta=True)}, t = {t0:.3g} s\n"
                 f"red: {len(ct)} strongest contacts, width ~ $f_n$ (max {ct['value'].max() if len(ct) else 0:.2g} N)",
                 fontsize=9)
    for a in (ax.xaxis, ax.yaxis):
        a.set_major_locator(MaxNLocator(3, integer=True))
    cb = fig.colorbar(sc, cax=fig.add_axes([0.57, 0.25, 0.015, 0.5]))
    cb.formatter.set_powerlimits((-2, 3))
    cb.set_label(r"$|v|$ (m/s)")
    a2 = fig.add_axes([0.79, 0.14, 0.19, 0.72])
    pf = tab[tab.kind == "p_f"]
    if len(pf):
        a2.plot(pf["value"], pf["z"] / d, "-", color="C0")
        a2.axhline(float(m["z_base"]) / d, color="0.5", lw=0.6, ls=":")
        a2.axhline(float(m["z_base"] + m["H_s"]) / d, color="0.5", lw=0.6, ls="--")
    a2.set_xlabel(r"$p_f$ (Pa)")
    a2.set_ylabel(r"$z/d$ (-)")
    a2.set_title("excess pressure (layers)\n dotted: base, dashed: bed top", fontsize=8)
    a2.grid(alpha=0.3)
    return save(fig, out_base, tab)
