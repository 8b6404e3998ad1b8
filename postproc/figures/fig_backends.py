"""Figs. S1 and S2: backend comparison on the same beds. v_x^cm(t), nu(t) - nu(0) and
p_f(z=0, t) overlaid for every backend (colour = bed and angle, line style = backend),
trigger times marked; nu from its value at t = 0, since each backend brings the bed to rest
under its own law before t = 0, which moves nu by a few 1e-4; the time axis ends with the
longest record of the backends compared with the first (their records are usually shorter).
Plus a summary per run (panel 'summary' of the CSV): means of v_x^cm, nu and p_f0 over
the bed's common creep window and t_trig, with the relative difference to the first
backend on the same bed. The common window of a bed is the part that every run of it has
in its own creep window (postproc.failure: after the tilt transient, to t_trig when the run
has one, else to t_fail or the end of the record): from the latest start to the earliest
end, so that a shorter record or a longer transient compares over the same times, never
over a window one run spends in its transient or past its trigger (columns window_start,
window_end; NaN means when that window is empty).

"The same bed" is the same angle and a nu_0 within SAME_BED_NU of the first backend's run:
a run started from another run's relaxed t = 0 grains (bed_from_run --keep-geometry,
pre_relax false) records the packing fraction of that state, which the relaxation has moved
by up to ~1e-3 from the prepared bed's (the grid's beds are >= 5e-3 apart)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ._common import analyse, as_run, colours, long_table, save

STYLES = ["-", "--", ":", "-."]
SAME_BED_NU = 2e-3


def bed_keys(runs) -> list[tuple[float, float]]:
    """(nu_0, theta) of the first backend's run on the same bed, for every run (its own for
    that backend's runs and for a run no such run is within SAME_BED_NU of)."""
    backends = list(dict.fromkeys(r.meta.get("backend", "?") for r in runs))
    ref = [(r.nu_0, r.theta_deg) for r in runs if r.meta.get("backend", "?") == backends[0]] if runs else []
    keys = []
    for r in runs:
        near = [k for k in ref if k[1] == r.theta_deg and abs(k[0] - r.nu_0) <= SAME_BED_NU]
        keys.append(min(near, key=lambda k: abs(k[0] - r.nu_0)) if near else (r.nu_0, r.theta_deg))
    return keys


def creep_window(run) -> tuple[float, float]:
    """The run's own creep window [t_transient, t_creep_end] (s)."""
    _, trig = analyse(run)
    return float(trig["t_transient"]), float(trig["t_creep_end"])


def summary(run, window: tuple[float, float] | None = None) -> dict[str, float]:
    """Means of v_x^cm, nu, p_f0 over `window` (default: the run's own creep window) and t_trig."""
    ts, trig = analyse(run)
    lo, hi = window if window is not None else creep_window(run)
    t = ts["t"].to_numpy(float)
    sel = (t >= lo - 1e-12) & (t <= hi + 1e-12) if hi >= lo else np.zeros(len(t), bool)
    out = {"t_trig": float(trig["t_trig"]), "window_start": lo, "window_end": hi,
           "vx_cm_creep": float(ts["vx_cm"][sel].mean()) if sel.any() else np.nan,
           "nu_creep": float(ts["nu"][sel].mean()) if sel.any() else np.nan}
    out["p_f0_creep"] = float(ts["p_f0"][sel].mean()) if "p_f0" in ts and sel.any() else np.nan
    return out


def compare(runs) -> pd.DataFrame:
    """One row per run: backend, nu_0, theta, summary() over its bed's common creep window,
    and rel_<q> = relative difference to the first backend's run on the same bed and angle
    (NaN for that run itself)."""
    keys = bed_keys(runs)
    windows = {}
    for r, key in zip(runs, keys):
        lo, hi = creep_window(r)
        w = windows.get(key, (-np.inf, np.inf))
        windows[key] = (max(w[0], lo), min(w[1], hi))
    rows = []
    for r, key in zip(runs, keys):
        rows.append({"backend": r.meta.get("backend", "?"), "nu_0": r.nu_0, "theta": r.theta_deg, "bed_nu_0": key[0],
                     **summary(r, windows[key])})
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    order = list(dict.fromkeys(df.backend))
    for q in ("t_trig", "vx_cm_creep", "nu_creep", "p_f0_creep"):
        ref = df[df.backend == order[0]].set_index(["bed_nu_0", "theta"])[q]
        base = [ref.get((n, t), np.nan) if b != order[0] else np.nan for b, n, t in zip(df.backend, df.bed_nu_0, df.theta)]
        df["rel_" + q] = (df[q] - np.array(base, float)) / np.abs(np.array(base, float))
    return df


def make(runs, out_base: str) -> dict:
    runs = [as_run(r) for r in runs]
    backends = list(dict.fromkeys(r.meta.get("backend", "?") for r in runs))
    keys = dict(zip(map(id, runs), bed_keys(runs)))
    beds = sorted(set(keys.values()))
    col = dict(zip(beds, colours(len(beds))))
    others = [float(analyse(r)[0]["t"].max()) for r in runs if r.meta.get("backend", "?") != backends[0]]
    t_axis = max(others) if others else np.inf       # the time axis: the compared records' span
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    rows = []
    for r in sorted(runs, key=lambda r: (keys[id(r)], backends.index(r.meta.get("backend", "?")))):
        b = r.meta.get("backend", "?")
        ts, trig = analyse(r)
        ts = ts[ts["t"] <= t_axis + 1e-12]
        c, ls = col[keys[id(r)]], STYLES[backends.index(b) % len(STYLES)]
        lab = rf"{b}, $\nu_0$ = {r.nu_0:.3f}, $\theta$ = {r.theta_deg:g}°"
        s = f"{b}:nu0={r.nu_0:.3f}:th={r.theta_deg:g}"
        for ax, key, panel, yname in ((axes[0], "vx_cm", "a", "vx_cm_m_s"), (axes[1], "nu", "b", "dnu"),
                                      (axes[2], "p_f0", "c", "p_f0_Pa")):
            if key not in ts:
                continue
            y = ts[key] - ts[key].iloc[0] if key == "nu" else ts[key]   # each backend relaxes its own t = 0
            ax.plot(ts["t"], y, color=c, ls=ls, label=lab)
            rows.append(long_table(panel, s, ts["t"], y, "t_s", yname))
            if trig["t_trig"] <= t_axis:
                ax.axvline(trig["t_trig"], color=c, ls=ls, lw=0.7)
    cmp = compare(runs)
    for _, row in cmp.iterrows():
        s = f"{row.backend}:nu0={row.nu_0:.3f}:th={row.theta:g}"
        for q in [c for c in cmp.columns if c not in ("backend", "nu_0", "theta", "bed_nu_0")]:
            rows.append(long_table("summary", s, [0.0], [row[q]], "-", q))
    for ax, yl in zip(axes, (r"$v_x^{cm}$ (m/s)", r"$\nu - \nu(t=0)$ (-)", r"$p_f(z=0)$ (Pa)")):
        if np.isfinite(t_axis):
            ax.set_xlim(0.0, t_axis)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
