"""Fig. 4: space-time maps of v_x(z, t) and p_f(z, t) for a loose and a dense bed
(paper: nu_0 = 0.57 and 0.63 at theta = 26 deg). v_x on slices of 4 d every d inside the
bed; p_f on the fluid's own lattice layers from the base to the top of the fluid (the
fluid above the bed included). The bed surface h_s(t) (observables.global_packing_fraction)
is drawn as a white line, the trigger t_trig and the end of dilation t_fail
(postproc.failure) as dashed and dotted vertical lines."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import observables as ob
from ._common import analyse, as_run, fine_profiles, label_run, save


def _grid(df, col):
    p = df.pivot(index="z", columns="t", values=col)
    return p.columns.to_numpy(float), p.index.to_numpy(float), p.to_numpy(float)


def make(run_loose, run_dense, out_base: str) -> dict:
    runs = [as_run(run_loose), as_run(run_dense)]
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex="col")
    rows = []
    for j, run in enumerate(runs):
        d = run.d
        ts, info = analyse(run)
        pr = fine_profiles(run)   # 4 d slices every d
        maps = [("vx", pr, r"$v_x$ (m/s)", "viridis")]
        if run.fluid is not None and len(run.fluid):
            fl = run.fluid[run.fluid["z"] >= float(run.meta["z_base"])][["t", "z", "p_f"]].copy()
            fl["z"] = fl["z"] - float(run.meta["z_base"])
            maps.append(("p_f", fl, r"$p_f$ (Pa)", "RdBu_r"))
        for i, (col, df, lab, cmap) in enumerate(maps):
            t, z, v = _grid(df, col)
            ax = axes[i, j]
            kw = {}
            if col == "p_f":
                m = np.nanmax(np.abs(v)) or 1.0
                kw = {"vmin": -m, "vmax": m}
            im = ax.pcolormesh(t, z / d, v, shading="nearest", cmap=cmap, **kw)
            fig.colorbar(im, ax=ax, label=lab)
            ax.plot(ts["t"], ts["h_surface"] / d, "w-", lw=1.0)
            for key, ls in (("t_trig", "--"), ("t_fail", ":")):
                if np.isfinite(info[key]):
                    ax.axvline(info[key], color="k", ls=ls, lw=0.9)
            ax.set_ylabel(r"$z/d$ (-)")
            ax.set_title(label_run(run, theta=True) + f", {info['regime']}", fontsize=9)
            if i == 1 or len(maps) == 1:
                ax.set_xlabel("t (s)")
            rows.append(pd.DataFrame({"panel": f"{'ab'[j]}{i}", "series": f"nu0={run.nu_0:.3f}",
                                      "quantity": col, "t": df["t"], "z": df["z"], "value": df[col]}))
        rows.append(pd.DataFrame({"panel": f"{'ab'[j]}0", "series": f"nu0={run.nu_0:.3f}", "quantity": "h_surface",
                                  "t": ts["t"], "z": ts["h_surface"], "value": np.nan}))
        for key in ("t_trig", "t_fail"):
            rows.append(pd.DataFrame({"panel": f"{'ab'[j]}0", "series": f"nu0={run.nu_0:.3f}", "quantity": key,
                                      "t": [info[key]], "z": [np.nan], "value": [np.nan]}))
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
