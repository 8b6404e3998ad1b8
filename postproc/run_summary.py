"""Per-run analysis: the time series, regime, trigger and failure, and the creep averages of
one run, computed once and shared by the figures, the workflow's analyse_run rule and
cases/yade/monitor.py.

* :func:`analyse` -> (ts, info): ``ts`` = observables.time_series (eps_dot_zx = v_x(H_s)/H_s,
  Eq. 1, with I_mid, the inertial number at mid-height, Eq. 6), ``info`` =
  failure.analyse_failure (regime, fails, t_trig, t_fail, tan_psi_plus, windows ...).
* :func:`creep_averages`: over the creep window [t_transient, t_creep_end] (failure module):
  <R> (Eq. 26 with sigma_zz(0) of Eq. 16 at the measured nu(t)), t_c by Eq. 30 with <R>
  (NaN when <R> <= 1 or without fluid: never a fitted stand-in), t_c_fit (Eq. 32 fitted to
  nu(t): a diagnostic, not used by the figures), the creep means of p_f(0), nu and
  eps_dot_zz, Eq. 23's p_f(0) from those means (eq23_ratio = measured / Eq. 23), and I_max
  (largest I_mid over the creep window).
* :func:`summary`: one flat dict per run (the columns of the run tables and of analyse_run).
"""
from __future__ import annotations

import numpy as np

from . import failure, fits, model
from . import observables as ob

__all__ = ["analyse", "creep_averages", "summary", "creep_mask"]


def analyse(run, rules: failure.Rules = failure.RULES):
    """(ts, info) of a schema.Run; cached on the run (run.extra['_analysis'])."""
    cache = run.extra.setdefault("_analysis", {})
    if "ts" not in cache:
        ts = ob.time_series(run.grains, run.meta, run.fluid)
        m = run.meta
        if "rho_s" in m:
            mass = ob.mean_grain_mass(run.grains, float(m["rho_s"]))
            sig = model.sigma_zz_hydrostatic(0.5 * float(m["H_s"]), ts["nu"], float(m["H_s"]),
                                             float(m["theta_deg"]), float(m["rho_s"]), float(m["rho_f"]),
                                             float(m["g"]))
            ts["I_mid"] = ob.inertial_number(np.abs(ts["eps_dot_zx"]), sig, mass, float(m["d_mean"]))
        cache["ts"], cache["info"] = ts, failure.analyse_failure(ts, m, rules)
    return cache["ts"], cache["info"]


def creep_mask(ts, info) -> np.ndarray:
    """Samples of the creep window [t_transient, t_creep_end]."""
    t = ts["t"].to_numpy(float)
    return (t >= info["t_transient"]) & (t <= info["t_creep_end"])


def creep_averages(run) -> dict:
    """See the module docstring. Cached on the run."""
    cache = run.extra.setdefault("_analysis", {})
    if "creep" in cache:
        return cache["creep"]
    ts, info = analyse(run)
    m = run.meta
    nan = np.nan
    out = {"R_mean": nan, "t_c": nan, "t_c_fit": nan, "p_f0_creep": nan, "nu_creep": nan,
           "eps_dot_zz_creep": nan, "p_f0_eq23": nan, "eq23_ratio": nan, "I_max": nan,
           "n_creep": 0}
    w = creep_mask(ts, info)
    if info["regime"] == "dense" and w.sum() >= 2:
        out["n_creep"] = int(w.sum())
        nu_c = float(ts["nu"][w].mean())
        ezz = float(ts["eps_dot_zz"][w].mean())
        out |= {"nu_creep": nu_c, "eps_dot_zz_creep": ezz}
        if "I_mid" in ts:
            out["I_max"] = float(ts["I_mid"][w].max())
        if "p_f0" in ts:
            sig0 = model.sigma_zz_hydrostatic(0.0, ts["nu"], m["H_s"], m["theta_deg"], m["rho_s"],
                                              m["rho_f"], m["g"])
            R = float(np.mean(model.R_from_pressure(ts["p_f0"], sig0)[w]))
            pf = float(ts["p_f0"][w].mean())
            p23 = float(model.pf_profile(0.0, nu_c, m["H_s"], ezz, m["d_mean"], m["eta"]))
            out |= {"R_mean": R, "p_f0_creep": pf, "p_f0_eq23": p23,
                    "eq23_ratio": pf / p23 if p23 != 0 else nan}
            if R > 1:
                out["t_c"] = float(model.t_c(run.nu_0, R, m["H_s"], m["d_mean"], m["eta"], m["theta_deg"],
                                             m["rho_s"], m["rho_f"], m["g"]))
        t = ts["t"][w].to_numpy(float) - info["t_transient"]
        nu = ts["nu"][w].to_numpy(float)
        if len(t) >= 3 and nu[-1] < nu[0]:
            out["t_c_fit"] = float(fits.fit_tc(t, nu, nu[0])["t_c"])
    cache["creep"] = out
    return out


def summary(run) -> dict:
    """One flat dict: nu_0, theta_deg, nu_start (measured nu at the first sample), t_end,
    the failure module's info, the creep averages, and the state at the end of the record."""
    ts, info = analyse(run)
    last = ts.iloc[-1]
    out = {"nu_0": float(run.nu_0), "theta_deg": float(run.theta_deg), "nu_start": float(ts["nu"].iloc[0]),
           "t_end": float(last["t"]), "n_samples": len(ts)}
    out |= {k: v for k, v in info.items()}
    out |= creep_averages(run)
    out |= {"vx_cm_end": float(last["vx_cm"]), "nu_end": float(last["nu"]), "eps_zx_end": float(last["eps_zx"])}
    if "p_f0" in ts:
        out |= {"p_f0_min": float(ts["p_f0"].min()), "p_f0_absmax": float(ts["p_f0"].abs().max())}
    return out
