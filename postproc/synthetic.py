"""Synthetic raw runs in the schema of docs/physics.md section 5 with a prescribed (known) motion, for
tests and for rendering the figures without a simulation. Not physics: the grain
velocities follow the affine field v_x = gamma_dot(t) h, v_z = eps_dot_zz... chosen
by the caller (plus optional noise), the fluid pressure follows Eq. 23 of the
imposed eps_dot_zz, and contact normals are drawn with a chosen anisotropy.
"""
from __future__ import annotations

import json
import os

import numpy as np
import pandas as pd

from . import model

__all__ = ["base_meta", "make_bed", "creep_history", "make_run", "make_prep_history",
           "creep_R_mean", "gdot_for_R", "EQ42_TRUTH", "R_truth", "make_grid"]


def base_meta(nu_0=0.60, theta_deg=26.0, d=6.9e-4, L=6.0, H=25.0, **kw) -> dict:
    """run.json content (SI) of a paper-like cell: L x L section, H_s = H d."""
    m = {"L_x": L * d, "L_y": L * d, "z_base": 0.5 * d, "H_s": H * d, "nu_0": nu_0,
         "theta_deg": theta_deg, "d_mean": d, "rho_s": 2600.0, "rho_f": 1000.0,
         "eta": 0.025, "g": 9.81, "backend": "synthetic", "status": "done"}
    m.update(kw)
    return m


def make_bed(meta: dict, seed=0) -> pd.DataFrame:
    """Mobile grains at random positions with heights in [r, H_s - r] (so the solid
    lies inside the bed slab) in the number that gives nu_0, diameters uniform in
    [d_min, 1.33 d_min] with mean d; plus one square layer of fixed base grains.
    Overlaps are allowed (this is a kinematic test bed, not a packing)."""
    rng = np.random.default_rng(seed)
    d = meta["d_mean"]
    dmin = d / 1.165
    Lx, Ly, H = meta["L_x"], meta["L_y"], meta["H_s"]
    vol_target = meta["nu_0"] * Lx * Ly * H
    rs = []
    while np.sum(4 / 3 * np.pi * np.asarray(rs) ** 3) < vol_target:
        rs.append(0.5 * rng.uniform(dmin, 1.33 * dmin))
    r = np.asarray(rs)
    n = len(r)
    h = rng.uniform(r, H - r)
    x = rng.uniform(0, Lx, n)
    y = rng.uniform(0, Ly, n)
    nb = int(round(Lx / d))
    bx, by = np.meshgrid((np.arange(nb) + 0.5) * Lx / nb, (np.arange(nb) + 0.5) * Ly / nb)
    mob = pd.DataFrame({"id": np.arange(n) + nb * nb, "x": x, "y": y, "z": h + meta["z_base"],
                        "r": r, "fixed": False})
    fix = pd.DataFrame({"id": np.arange(nb * nb), "x": bx.ravel(), "y": by.ravel(),
                        "z": np.full(nb * nb, meta["z_base"] - d / 2), "r": np.full(nb * nb, d / 2),
                        "fixed": True})
    return pd.concat([fix, mob], ignore_index=True)


def creep_history(t, nu_0, nu_star=0.585, a=2.0, t_trig0=0.35, gdot_creep=1.0,
                  gdot_growth=40.0, outcome="fail", psi_noise=0.0, brief_dilation=0.0, seed=0,
                  t_peak=0.03):
    """Prescribed strain-rate history (1/s) of a bed.

    Dense (nu_0 > nu*): creep at gamma_dot = gdot_creep with a dilatancy that rises to its
    peak tan psi+ = a (nu_0 - nu*) (Eq. 13) at t_pk = min(t_peak, t_trig / 2) (a quarter
    sine: the first slip after the tilt, as in the paper-size runs, whose peak comes at
    14-38 ms) and then declines as a quarter cosine to 0 at t_trig = t_trig0 (nu_0 - nu*) /
    0.03; tan psi crosses 0 there, dips below 0 and relaxes to 0. ``outcome`` 'fail': the
    flow then accelerates (gamma_dot grows by gdot_growth per s); 'arrest': the slip stops
    (gamma_dot decays with a 10 ms time constant to 1e-5 of the creep rate).
    Loose (nu_0 <= nu*): immediate flow (gamma_dot grows from gdot_creep) with contractancy
    tan psi = a (nu_0 - nu*) exp(-t / 0.15 s) (< 0); ``brief_dilation`` > 0 adds a dilation
    pulse tan psi = +brief_dilation during the first 15 ms (inside the tilt transient).
    ``psi_noise``: white noise (standard deviation, seeded) added to tan psi at every sample
    (noisy creep: the filtered dilatancy of a slow creep crosses zero now and then).
    Returns gamma_dot(t), eps_dot_zz(t), tan_psi(t), t_trig (0 for loose beds; the imposed
    crossing also for an arrest)."""
    t = np.asarray(t, float)
    if outcome not in ("fail", "arrest"):
        raise ValueError(f"outcome = {outcome!r}: must be 'fail' or 'arrest'")
    if nu_0 > nu_star:
        tt = t_trig0 * (nu_0 - nu_star) / 0.03
        tp = a * (nu_0 - nu_star)
        t1 = 1.2 * tt      # tan psi crosses 0 at tt with a finite slope, dips, relaxes
        t_pk = min(t_peak, 0.5 * tt)

        def shape(x):
            return np.where(x < t_pk, np.sin(0.5 * np.pi * x / t_pk),
                            np.cos(0.5 * np.pi * (x - t_pk) / (tt - t_pk)))
        tan_psi = tp * np.where(t < t1, shape(t), shape(t1) * np.exp(-(t - t1) / 0.03))
        if outcome == "fail":
            gd = np.where(t < tt, gdot_creep, gdot_creep + gdot_growth * (t - tt))
        else:
            gd = np.where(t < tt, gdot_creep, gdot_creep * (1e-5 + np.exp(-(t - tt) / 0.01)))
    else:
        tt = 0.0
        tan_psi = a * (nu_0 - nu_star) * np.exp(-t / 0.15)
        tan_psi = np.where(t < 0.015, brief_dilation, tan_psi) if brief_dilation > 0 else tan_psi
        gd = gdot_creep + gdot_growth * t
    if psi_noise > 0:
        tan_psi = tan_psi + psi_noise * np.random.default_rng(seed).normal(size=len(t))
    return gd, -tan_psi * gd, tan_psi, tt


def _normals(rng, n, p_aligned, theta_deg, spread=0.15):
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1)[:, None]
    m = rng.random(n) < p_aligned
    th = np.deg2rad(theta_deg)
    # major direction theta in the paper's convention: from +x towards -z
    u = np.array([np.cos(th), 0.0, -np.sin(th)]) + spread * rng.normal(size=(m.sum(), 3))
    u *= np.sign(rng.random(m.sum()) - 0.5)[:, None]
    v[m] = u / np.linalg.norm(u, axis=1)[:, None]
    return v


def make_run(folder: str, meta: dict, t_end=0.6, dt=2e-3, dt_contacts=1e-2, seed=0,
             history=None, noise_v=0.0, with_contacts=True, with_fluid=True) -> dict:
    """Write run.json, grains.parquet, contacts.parquet and fluid_profiles.parquet of
    a synthetic run with the affine motion of ``history(t) -> (gamma_dot,
    eps_dot_zz, ...)`` (default creep_history for meta['nu_0']). Returns meta with
    the imposed truth under meta['synthetic']."""
    os.makedirs(folder, exist_ok=True)
    rng = np.random.default_rng(seed)
    bed = make_bed(meta, seed)
    t = np.arange(0.0, t_end + 1e-12, dt)
    if history is None:
        gd, ezz, tpsi, tt = creep_history(t, meta["nu_0"])
    else:
        gd, ezz, tpsi, tt = history(t)
    E = np.concatenate([[0.0], np.cumsum(0.5 * (ezz[1:] + ezz[:-1]) * np.diff(t))])
    scale = np.exp(-E)                     # h(t) = h0 exp(-int eps_dot_zz)
    Gx = np.concatenate([[0.0], np.cumsum(0.5 * (gd[1:] * scale[1:] + gd[:-1] * scale[:-1])
                                            * np.diff(t))])
    mob = ~bed["fixed"].to_numpy()
    h0 = bed["z"].to_numpy() - meta["z_base"]
    frames = []
    n = len(bed)
    for k, tk in enumerate(t):
        h = np.where(mob, h0 * scale[k], h0)
        vx = np.where(mob, gd[k] * h, 0.0)
        vz = np.where(mob, -ezz[k] * h, 0.0)
        x = bed["x"].to_numpy() + np.where(mob, h0 * Gx[k], 0.0)
        nz = noise_v * rng.normal(size=(3, n)) * mob
        frames.append(pd.DataFrame({
            "t": tk, "id": bed["id"].to_numpy(), "x": x, "y": bed["y"].to_numpy(),
            "z": h + meta["z_base"], "vx": vx + nz[0], "vy": nz[1], "vz": vz + nz[2],
            "wx": 0.0, "wy": 0.0, "wz": 0.0, "r": bed["r"].to_numpy(), "fixed": bed["fixed"].to_numpy()}))
    pd.concat(frames, ignore_index=True).to_parquet(os.path.join(folder, "grains.parquet"))
    truth = {"t": t.tolist(), "gamma_dot": np.asarray(gd).tolist(),
             "eps_dot_zz": np.asarray(ezz).tolist(), "tan_psi": np.asarray(tpsi).tolist(),
             "t_trig": float(tt)}
    if with_fluid:
        dx = meta["d_mean"] / 10
        zl = meta["z_base"] - meta["d_mean"] + dx * (np.arange(int(round((meta["H_s"] + 11 * meta["d_mean"]) / dx))) + 0.5)
        hl = zl - meta["z_base"]
        rows = []
        for k, tk in enumerate(t):
            nu = meta["nu_0"] * np.exp(E[k])
            Hk = meta["H_s"] * scale[k]
            pf = np.where((hl >= 0) & (hl <= Hk),
                          model.pf_profile(np.clip(hl, 0, None), nu, Hk, ezz[k], meta["d_mean"],
                                           meta["eta"]), 0.0)
            pf = np.where(hl < 0, pf[np.argmax(hl >= 0)], pf)
            sf = np.where(hl < 0, 0.5, np.where(hl <= Hk, nu, 0.0))
            rows.append(pd.DataFrame({"t": tk, "z": zl, "p_f": pf, "ux": 0.0, "uy": 0.0,
                                      "uz": 0.0, "solid_fraction": sf}))
        pd.concat(rows, ignore_index=True).to_parquet(os.path.join(folder, "fluid_profiles.parquet"))
    if with_contacts:
        tc = np.arange(0.0, t_end + 1e-12, dt_contacts)
        ids = bed["id"].to_numpy()
        rows = []
        for tk in tc:
            ncont = int(3.0 * mob.sum())
            i1 = rng.choice(ids[mob], ncont)
            i2 = rng.choice(ids, ncont)
            frac = np.clip(tk / t_end, 0, 1)
            nv = _normals(rng, ncont, 0.15 + 0.2 * frac, 90.0 - 30.0 * frac)
            fn = rng.exponential(1e-3, ncont)
            lv = nv * meta["d_mean"]
            rows.append(pd.DataFrame({"t": tk, "id1": i1, "id2": i2, "nx": nv[:, 0], "ny": nv[:, 1],
                                      "nz": nv[:, 2], "fn": fn, "ftx": 0.0, "fty": 0.0, "ftz": 0.0,
                                      "lx": lv[:, 0], "ly": lv[:, 1], "lz": lv[:, 2]}))
        pd.concat(rows, ignore_index=True).to_parquet(os.path.join(folder, "contacts.parquet"))
    out = dict(meta)
    with open(os.path.join(folder, "run.json"), "w") as fh:
        json.dump(out, fh, indent=1)
    out["synthetic"] = truth
    return out


def make_prep_history(n_steps=300, nu_start=0.63, nu_end=0.56, seed=0) -> pd.DataFrame:
    """nu vs number of grains removed with stepwise partial compactions (Fig. 2)."""
    rng = np.random.default_rng(seed)
    nu = [nu_start]
    for _ in range(n_steps):
        drop = (nu_start - nu_end) / n_steps * 1.6
        comp = drop * 3 * rng.random() if rng.random() < 0.15 else 0.0
        nu.append(max(nu[-1] - drop + comp, nu_end - 0.002))
    return pd.DataFrame({"n_removed": np.arange(n_steps + 1), "nu": np.asarray(nu)})


def creep_R_mean(meta: dict, gdot_creep: float, t_end=0.6, dt=2e-3, c=150.0) -> float:
    """Creep average (0 < t <= t_trig) of R = 1 - p_f(0)/sigma_zz(0) (Eq. 26) that
    make_run produces with history creep_history(t, nu_0, gdot_creep=gdot_creep):
    p_f(0) from Eq. 23 of the imposed eps_dot_zz with the current nu and bed height,
    sigma_zz(0) from Eq. 16 with the current nu and H_s (as run_summary.creep_averages), over
    the analysis' creep window [t_transient, t_trig] (postproc.failure)."""
    from .failure import transient_time
    t = np.arange(0.0, t_end + 1e-12, dt)
    _, ezz, _, tt = creep_history(t, meta["nu_0"], gdot_creep=gdot_creep)
    E = np.concatenate([[0.0], np.cumsum(0.5 * (ezz[1:] + ezz[:-1]) * np.diff(t))])
    nu = meta["nu_0"] * np.exp(E)
    pf0 = model.pf_profile(0.0, nu, meta["H_s"] * np.exp(-E), ezz, meta["d_mean"], meta["eta"], c)
    sig0 = model.sigma_zz_hydrostatic(0.0, nu, meta["H_s"], meta["theta_deg"], meta["rho_s"],
                                      meta["rho_f"], meta["g"])
    w = (t >= transient_time(meta) - 1e-12) & (t <= tt)
    return float(np.mean(model.R_from_pressure(pf0, sig0)[w]))


def gdot_for_R(meta: dict, R_target: float, t_end=0.6, dt=2e-3) -> float:
    """Creep shear rate gamma_dot (1/s) of creep_history that makes the creep-averaged
    <R> of a dense synthetic run equal R_target (> 1: suction while dilating), so that
    tests can impose Eq. 28 / Eq. 42 with known constants. <R> - 1 is nearly
    proportional to gamma_dot; a few secant steps converge to 1e-9."""
    if not R_target > 1.0:
        raise ValueError(f"R_target = {R_target}: must be > 1 (a dilating bed sucks fluid in)")
    g = 1.0
    for _ in range(8):
        r = creep_R_mean(meta, g, t_end, dt) - 1.0
        g *= (R_target - 1.0) / r
    return g


# Constants imposed by make_grid on the creep-averaged <R> of the dense runs (Eqs. 28,
# 41, 42 with nu* and a of creep_history): b = ab / a.
EQ42_TRUTH = {"s": 0.5, "theta_r_deg": 20.0, "mu_star_r": float(np.tan(np.deg2rad(20.0))),
              "ab": 0.5, "nu_star": 0.585}


def R_truth(theta_deg, nu_0, truth=None) -> float:
    """<R> of Eq. 42 with the constants ``truth`` (default EQ42_TRUTH)."""
    c = EQ42_TRUTH if truth is None else truth
    return float(model.R_theta(theta_deg, c["mu_star_r"], c["s"], c["theta_r_deg"], c["ab"], 1.0,
                               nu_0, c["nu_star"]))


def make_grid(folder: str, thetas, nu0s, t_end=0.6, dt=4e-3, noise_v=1e-4, truth=None,
              **meta_kw) -> list[str]:
    """Synthetic runs folder/nu0{nu_0}_th{theta} for every (theta, nu_0); the dense ones
    (nu_0 > nu*) creep at the shear rate that gives <R> = R_truth(theta, nu_0), so
    Eq. 28 holds at each angle and Eq. 42 across angles with known s, theta_r. The fluid
    viscosity defaults to eta/10 (0.0025 Pa s, as the project's reduced-viscosity runs):
    at the paper's eta the imposed <R> ~ 1.1-1.3 leaves creep rates (Eq. 23) so small that
    the beds dilate by less than the analysis' nu noise (the paper's time-scale
    inconsistency, postproc/paper.py). Returns the run folders."""
    meta_kw.setdefault("eta", 0.0025)
    out = []
    for k, (th, nu0) in enumerate((th, n) for th in thetas for n in nu0s):
        meta = base_meta(nu_0=nu0, theta_deg=th, **meta_kw)
        d = os.path.join(folder, f"nu0{nu0:.3f}_th{th:g}")
        hist = None
        if nu0 > 0.585:
            g = gdot_for_R(meta, R_truth(th, nu0, truth), t_end, dt)
            hist = (lambda t, nu0=nu0, g=g: creep_history(t, nu0, gdot_creep=g))
        make_run(d, meta, t_end=t_end, dt=dt, seed=k, history=hist, noise_v=noise_v)
        out.append(d)
    return out
