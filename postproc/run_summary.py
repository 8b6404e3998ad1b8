"""Per-run analysis: the time series, regime, trigger and failure, and the creep averages of
one run, computed once and shared by the figures, the workflow's analyse_run rule and
cases/yade/monitor.py.

* :func:`analyse` -> (ts, info): ``ts`` = observables.time_series (eps_dot_zx = v_x(H_s)/H_s,
  Eq. 1, with I_mid and I_top, the inertial number of Eq. 6 at mid-height and at the top
  layer: :func:`I_top_series`), ``info`` =
  failure.analyse_failure (regime, fails, t_trig, t_fail, tan_psi_plus, windows ...).
* :func:`creep_averages`: over the creep window [t_transient, t_creep_end] (failure module):
  <R> (Eq. 26 with sigma_zz(0) of Eq. 16 at the measured nu(t)), t_c by Eq. 30 with <R>
  (NaN when <R> <= 1 or without fluid: never a fitted stand-in), t_c_fit (Eq. 32 fitted to
  nu(t): a diagnostic, not used by the figures), the creep means of p_f(0), nu and
  eps_dot_zz, Eq. 23's p_f(0) from those means (eq23_ratio = measured / Eq. 23), I_max
  (largest I_mid over the creep window) and I_top_max (largest I_top over it: the paper
  quotes I in the topmost layer).
* :func:`contacts`: the contact series of a run (observables.contact_series from the raw
  contacts, or the reduced record's table) with eps_zx at the contact sample times.
* :func:`contact_averages`: the contact network over the windows of the failure module:
  Z_creep, a_c_creep, theta_c_creep, theta_sigma_creep (means over the contact samples of the
  creep window of a dense bed), a_c0 and theta_c0 (the first contact sample at or after the
  end of the tilt transient: the state the creep starts from, not the tilt's response) and
  theta_c_trig (the last contact sample at or before t_trig).
* :func:`flow_state`: nu_flow, the packing fraction of the flow after failure: the mean
  nu over the last ``FLOW_WINDOW_S`` of a record that fails and goes on at least
  ``FLOW_AFTER_S`` beyond its trigger (or, for a bed that fails at once, beyond the end of
  the transient), with nu_flow_drift, the change of the mean between the two halves of
  that window (a flow at a steady packing fraction drifts by less than the noise).
* :func:`summary`: one flat dict per run (the columns of the run tables and of analyse_run).
"""
from __future__ import annotations

import numpy as np

from . import failure, fits, model
from . import observables as ob

__all__ = ["analyse", "I_top_series", "creep_averages", "contacts", "contact_averages", "flow_state", "summary", "creep_mask",
           "R_series", "FLOW_WINDOW_S", "FLOW_AFTER_S"]

FLOW_WINDOW_S = 0.05   # s: the window of nu_flow, at the end of the record
FLOW_AFTER_S = 0.1     # s: the least record after the trigger for nu_flow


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
            ts["I_top"] = I_top_series(ts, m)
        cache["ts"], cache["info"] = ts, failure.analyse_failure(ts, m, rules)
    return cache["ts"], cache["info"]


def I_top_series(ts, meta) -> np.ndarray:
    """I at the top layer (Eq. 6): the same shear rate eps_dot_zx = v_x(H_s)/H_s (Eq. 1) and
    grain mass as I_mid, with sigma_zz (Eq. 16) at the mean height z_top of the top slice
    [H_s - 4 d, H_s], the slice whose velocity gives eps_dot_zx, instead of at H_s/2:
    I_top = I_mid sqrt((H_s/2) / (H_s - z_top)) (sigma_zz is proportional to H_s - z).
    NaN without I_mid or z_top in ``ts``."""
    if "I_mid" not in ts or "z_top" not in ts:
        return np.full(len(ts), np.nan)
    H = float(meta["H_s"])
    depth = H - np.asarray(ts["z_top"], float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.asarray(ts["I_mid"], float) * np.sqrt(0.5 * H / np.where(depth > 0, depth, np.nan))


def R_series(ts, meta) -> np.ndarray:
    """R(t) = 1 - p_f(0)/sigma_zz(0) (Eq. 26, sigma_zz(0) of Eq. 16 at the measured nu(t))."""
    sig0 = model.sigma_zz_hydrostatic(0.0, ts["nu"], meta["H_s"], meta["theta_deg"], meta["rho_s"],
                                      meta["rho_f"], meta["g"])
    return np.asarray(model.R_from_pressure(ts["p_f0"], sig0), float)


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
           "I_top_max": nan, "n_creep": 0}
    w = creep_mask(ts, info)
    if info["regime"] == "dense" and w.sum() >= 2:
        out["n_creep"] = int(w.sum())
        nu_c = float(ts["nu"][w].mean())
        ezz = float(ts["eps_dot_zz"][w].mean())
        out |= {"nu_creep": nu_c, "eps_dot_zz_creep": ezz}
        if "I_mid" in ts:
            out["I_max"] = float(ts["I_mid"][w].max())
            I_top = ts["I_top"].to_numpy(float) if "I_top" in ts else I_top_series(ts, m)
            if np.any(np.isfinite(I_top[np.asarray(w)])):
                out["I_top_max"] = float(np.nanmax(I_top[np.asarray(w)]))
        if "p_f0" in ts:
            R = float(np.mean(R_series(ts, m)[np.asarray(w)]))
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


def contacts(run):
    """The contact series (observables.contact_series columns, plus eps_zx interpolated at
    the contact sample times); None for a run without contacts. Cached on the run."""
    cache = run.extra.setdefault("_analysis", {})
    if "contacts" not in cache:
        ts, _ = analyse(run)
        rec = run.extra.get("record")
        if rec is not None:   # a reduced record (postproc.records) keeps the series itself
            df = None if rec["contact_series"] is None else rec["contact_series"].copy()
        elif run.contacts is not None and len(run.contacts):
            df = ob.contact_series(run.contacts, run.grains, run.meta)
        else:
            df = None
        if df is not None:
            df["eps_zx"] = np.interp(df["t"], ts["t"], ts["eps_zx"])
        cache["contacts"] = df
    return cache["contacts"]


def contact_averages(run) -> dict:
    """See the module docstring; NaN where the run has no contacts or no such window."""
    cache = run.extra.setdefault("_analysis", {})
    if "contact_averages" not in cache:
        cache["contact_averages"] = _contact_averages(run)
    return dict(cache["contact_averages"])


def _contact_averages(run) -> dict:
    nan = np.nan
    out = {"Z_creep": nan, "a_c_creep": nan, "theta_c_creep": nan, "theta_sigma_creep": nan,
           "a_c0": nan, "theta_c0": nan, "theta_c_trig": nan, "n_contact_creep": 0}
    df = contacts(run)
    if df is None or df.empty:
        return out
    _, info = analyse(run)
    t = df["t"].to_numpy(float)
    after = np.flatnonzero(t >= info["t_transient"] - 1e-12)
    if len(after):
        out |= {"a_c0": float(df["a_c"].iloc[after[0]]), "theta_c0": float(df["theta_c"].iloc[after[0]])}
    if np.isfinite(info["t_trig"]):
        before = np.flatnonzero(t <= info["t_trig"] + 1e-12)
        if len(before):
            out["theta_c_trig"] = float(df["theta_c"].iloc[before[-1]])
    if info["regime"] == "dense":
        w = (t >= info["t_transient"] - 1e-12) & (t <= info["t_creep_end"] + 1e-12)
        if w.any():
            out |= {"Z_creep": float(df["Z"][w].mean()), "a_c_creep": float(df["a_c"][w].mean()),
                    "theta_c_creep": float(df["theta_c"][w].mean()),
                    "theta_sigma_creep": float(df["theta_sigma"][w].mean()), "n_contact_creep": int(w.sum())}
    return out


def flow_state(run) -> dict:
    """See the module docstring: nu_flow, nu_flow_drift (NaN unless the bed fails and the
    record goes on long enough after its trigger)."""
    ts, info = analyse(run)
    out = {"nu_flow": np.nan, "nu_flow_drift": np.nan}
    if not (np.isfinite(info["fails"]) and info["fails"]):
        return out
    start = info["t_trig"] if np.isfinite(info["t_trig"]) else info["t_transient"]
    t = ts["t"].to_numpy(float)
    if not np.isfinite(start) or t[-1] - start < FLOW_AFTER_S - 1e-12:
        return out
    nu = ts["nu"].to_numpy(float)
    w = t >= t[-1] - FLOW_WINDOW_S - 1e-12
    half = t[-1] - 0.5 * FLOW_WINDOW_S
    out["nu_flow"] = float(nu[w].mean())
    out["nu_flow_drift"] = float(nu[w & (t >= half)].mean() - nu[w & (t < half)].mean())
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
    out |= contact_averages(run)
    out |= flow_state(run)
    out |= {"vx_cm_end": float(last["vx_cm"]), "vx_cm_peak": float(ts["vx_cm"].abs().max()), "nu_end": float(last["nu"]),
            "eps_zx_end": float(last["eps_zx"])}
    if "p_f0" in ts:
        out |= {"p_f0_min": float(ts["p_f0"].min()), "p_f0_absmax": float(ts["p_f0"].abs().max())}
    return out
