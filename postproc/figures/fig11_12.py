"""Figs. 11 and 12: profiles averaged over the creep window (postproc.failure: from the end
of the tilt transient to t_trig, else t_fail, else the end of the record) of the dense bed at every theta (paper: nu_0 = 0.63, theta = 24,
26, 28 deg). Slices of 4 d every 4 d; z = slice centre above the base.

Fig. 11: <v_x>(z) and <v_z>(z), error bars = standard deviation over the creep samples.
Fig. 12: <p_f>(z) with Eq. 23, p_f(z) = c eta nu^2 (H_s^2 - z^2) eps_dot_zz / (2 d^2 (1-nu)^3),
  evaluated with the creep averages of the measured global nu(t) and eps_dot_zz(t)
  (no fitted parameter, c = 150); and the local dilatancy <tan psi>(z) = <v_z>(z) / <v_x>(z)
  (Eqs. 1, 2, 5 applied to the layer [0, z] with the base at rest; ratio of the creep
  averages, robust where v_x ~ 0 at t = 0), with the bed value <tan psi> (top slice,
  creep average of observables.strain_rates) dashed. Runs that are not in the dense
  regime are skipped; ValueError when none is left."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator

from .. import model
from ..run_summary import creep_mask
from ._common import analyse, as_run, colours, long_table, save, slice_profiles
from .placeholder import NotSupported


def creep_profiles(run) -> dict | None:
    """Creep averages of one run (None unless it is dense): 'grains' (z, vx, vx_std,
    vz, vz_std, tan_psi), 'fluid' (z, p_f, p_f_std) or None, and the bed scalars
    nu, eps_dot_zz, tan_psi (creep means of the time series), the window (t0, t1), n_samples."""
    ts, info = analyse(run)
    if info["regime"] != "dense":
        return None
    t0, t1 = info["t_transient"], info["t_creep_end"]
    pr, fl = slice_profiles(run)
    g = pr[(pr["t"] >= t0) & (pr["t"] <= t1)].groupby("z")
    G = pd.DataFrame({"vx": g["vx"].mean(), "vx_std": g["vx"].std(ddof=0), "vz": g["vz"].mean(),
                      "vz_std": g["vz"].std(ddof=0)}).reset_index()
    with np.errstate(invalid="ignore", divide="ignore"):
        G["tan_psi"] = G["vz"] / G["vx"]
    F = None
    if fl is not None:
        f = fl[(fl["t"] >= t0) & (fl["t"] <= t1)].groupby("z")
        F = pd.DataFrame({"p_f": f["p_f"].mean(), "p_f_std": f["p_f"].std(ddof=0)}).reset_index()
    w = creep_mask(ts, info)
    return {"grains": G, "fluid": F, "nu": float(ts["nu"][w].mean()),
            "eps_dot_zz": float(ts["eps_dot_zz"][w].mean()), "tan_psi": float(ts["tan_psi"][w].mean()),
            "t0": t0, "t1": t1, "n_samples": int(w.sum())}


def _runs(runs):
    runs = sorted((as_run(r) for r in runs), key=lambda r: r.theta_deg)
    out = [(r, creep_profiles(r)) for r in runs]
    out = [(r, cp) for r, cp in out if cp is not None]
    if not out:
        raise NotSupported("no run in the dense creep regime among the runs given")
    return out


def _lab(run):
    return rf"$\theta$ = {run.theta_deg:g}°, $\nu_0$ = {run.nu_0:.2f}"


def make11(runs, out_base: str) -> dict:
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 3.6), sharey=True)
    rows = []
    sel = _runs(runs)
    for (run, cp), c in zip(sel, colours(len(sel))):
        G, d = cp["grains"], run.d
        s = f"theta={run.theta_deg:g}"
        for ax, col, p in zip(axes, ("vx", "vz"), "ab"):
            ax.errorbar(G[col], G["z"] / d, xerr=G[col + "_std"], fmt="o-", ms=3, capsize=2,
                        color=c, label=_lab(run))
            rows.append(long_table(p, s, G["z"], G[col], "z_m", col + "_m_s", std=G[col + "_std"],
                                   nu_0=run.nu_0, theta_deg=run.theta_deg, t0_s=cp["t0"], t1_s=cp["t1"]))
    axes[0].set_xlabel(r"$\langle v_x\rangle$ (m/s)")
    axes[1].set_xlabel(r"$\langle v_z\rangle$ (m/s)")
    axes[0].set_ylabel(r"$z/d$ (-)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 3))
        ax.xaxis.set_major_locator(MaxNLocator(5))
    axes[0].legend(loc="upper left", title="creep average (after the tilt transient)")
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))


def make12(runs, out_base: str) -> dict:
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 3.6), sharey=True)
    rows = []
    sel = _runs(runs)
    for (run, cp), c in zip(sel, colours(len(sel))):
        m, d = run.meta, run.d
        H = float(m["H_s"])
        s = f"theta={run.theta_deg:g}"
        ex = {"nu_0": run.nu_0, "theta_deg": run.theta_deg, "nu_creep": cp["nu"],
              "eps_dot_zz_creep_1_s": cp["eps_dot_zz"], "H_s_m": H, "d_m": d, "eta_Pa_s": m["eta"]}
        F = cp["fluid"]
        if F is not None:
            axes[0].errorbar(F["p_f"], F["z"] / d, xerr=F["p_f_std"], fmt="o", ms=3, capsize=2,
                             color=c, label=_lab(run))
            rows.append(long_table("a", s, F["z"], F["p_f"], "z_m", "p_f_Pa", std=F["p_f_std"], **ex))
        zl = np.linspace(0.0, H, 60)
        pl = model.pf_profile(zl, cp["nu"], H, cp["eps_dot_zz"], d, m["eta"])
        axes[0].plot(pl, zl / d, "-", color=c, lw=1)
        rows.append(long_table("a", s + ":Eq23", zl, pl, "z_m", "p_f_Pa", **ex))
        G = cp["grains"]
        axes[1].plot(G["tan_psi"], G["z"] / d, "o-", ms=3, color=c, label=_lab(run))
        axes[1].axvline(cp["tan_psi"], color=c, ls="--", lw=0.8)
        rows += [long_table("b", s, G["z"], G["tan_psi"], "z_m", "tan_psi", **ex),
                 long_table("b", s + ":bed", [H], [cp["tan_psi"]], "z_m", "tan_psi", **ex)]
    axes[0].plot([], [], "k-", lw=1, label="Eq. 23 (creep means of $\\nu$, $\\dot\\varepsilon_{zz}$)")
    axes[0].set_xlabel(r"$\langle p_f\rangle$ (Pa)")
    axes[1].set_xlabel(r"$\langle\tan\psi\rangle$ (-)")
    axes[0].set_ylabel(r"$z/d$ (-)")
    axes[1].plot([], [], "k--", lw=0.8, label="bed (top slice)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.xaxis.set_major_locator(MaxNLocator(5))
    axes[0].legend(loc="upper left", fontsize=7)
    axes[1].legend(loc="best", fontsize=7)
    fig.tight_layout()
    return save(fig, out_base, pd.concat(rows, ignore_index=True))
