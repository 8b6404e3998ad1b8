"""Observables of docs/physics.md section 6, computed from the raw schema only.

Conventions
-----------
* Heights ``h = z - z_base`` (m) above the top of the rough base; bed height H_s.
* Only mobile grains (``fixed == False``) enter the averages.
* Stresses and strains are positive in compression. With the base at rest:
      eps_dot_zx = v_x(top) / h_top            (Eq. 1)
      eps_dot_zz = -v_z(top) / h_top           (Eq. 2)
      eps_zx, eps_zz = time integrals (trapezoid) of the rates (Eqs. 3-4)
      tan psi = -eps_dot_zz / eps_dot_zx       (Eq. 5; > 0 for dilation)
  v(top) is the volume-averaged velocity of the top slice of the bed, the slab
  [H_s - Dz, H_s] with Dz = 4 d. By default we divide by H_s, as the paper (Eq. 1,
  ``height='H_s'``); ``height='centroid'`` divides by h_top, the volume-weighted mean
  height of the solid in that slice, which is exact for an affine field v_x = gamma_dot h
  (larger rates by ~Dz/(2 H_s) ~ 8 %). tan psi is independent of that choice.
* Angles (theta_c, theta_sigma) are in degrees in [0, 180), measured from the +x axis
  (downslope) towards -z (into the bed), the paper's convention: in a bed sheared
  downslope (v_x growing with z) the compression axis, along which contacts and the
  major principal stress align, points downslope and down, at ~45 deg, not at the
  135 deg an angle counted towards +z gives.
* Friction mu = -sigma_xz / sigma_zz (compression positive: a bed loaded downslope has
  sigma_xz < 0, and mu = tan theta for a static dry bed).
"""
from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from .slices import (fluid_at_height, fluid_slice_average, slice_averages,
                     slice_centres, sphere_slab_volume)

__all__ = [
    "geometry", "mobile", "profiles", "top_slice", "cumulative", "dilatancy",
    "strain_rates", "centre_of_mass_velocity", "global_packing_fraction",
    "running_median", "values_at", "time_series",
    "inertial_number", "mean_grain_mass", "coordination_number", "fabric_xz",
    "fabric_series", "granular_stress", "principal_direction_xz", "stress_series",
    "contact_series", "fluid_profiles", "pf_base",
]


def geometry(meta: dict[str, Any]) -> dict[str, float]:
    """The numbers of run.json the observables use (SI; theta in rad too)."""
    g = {k: float(meta[k]) for k in ("L_x", "L_y", "z_base", "H_s", "d_mean")}
    g["area"] = g["L_x"] * g["L_y"]
    g["d"] = g["d_mean"]
    for k in ("theta_deg", "rho_s", "rho_f", "g", "eta", "nu_0"):
        if k in meta:
            g[k] = float(meta[k])
    if "theta_deg" in g:
        g["theta"] = np.deg2rad(g["theta_deg"])
    return g


def mobile(grains: pd.DataFrame) -> pd.DataFrame:
    return grains[~grains["fixed"].to_numpy(bool)]


def profiles(grains: pd.DataFrame, meta: dict, thickness: float | None = None,
             step: float | None = None, fields=("vx", "vy", "vz")) -> pd.DataFrame:
    """Slice profiles for every grain sample: long DataFrame with columns
    t (s), z (slice centre above the base, m), z_mean (m), nu (-), vx, vy, vz (m/s).
    Slices of thickness Dz (default 4 d) centred from Dz/2 to H_s - Dz/2 by ``step``
    (default Dz)."""
    g = geometry(meta)
    dz = 4.0 * g["d"] if thickness is None else thickness
    centres = slice_centres(g["H_s"], g["d"], dz, step)
    out = []
    for t, s in mobile(grains).groupby("t", sort=True):
        h = s["z"].to_numpy(float) - g["z_base"]
        df = slice_averages(h, s["r"].to_numpy(float), g["area"], centres, dz,
                            {f: s[f].to_numpy(float) for f in fields})
        df.insert(0, "t", t)
        out.append(df)
    return pd.concat(out, ignore_index=True)


def top_slice(grains: pd.DataFrame, meta: dict, thickness: float | None = None) -> pd.DataFrame:
    """Top slice of the bed, slab [H_s - Dz, H_s] (Dz = 4 d default), per sample:
    t, z_top (volume-weighted mean height, m), nu, vx, vz (m/s)."""
    g = geometry(meta)
    dz = 4.0 * g["d"] if thickness is None else thickness
    c = np.array([g["H_s"] - dz / 2.0])
    rows = []
    for t, s in mobile(grains).groupby("t", sort=True):
        h = s["z"].to_numpy(float) - g["z_base"]
        df = slice_averages(h, s["r"].to_numpy(float), g["area"], c, dz,
                            {"vx": s["vx"].to_numpy(float), "vz": s["vz"].to_numpy(float)})
        rows.append((t, df["z_mean"][0], df["nu"][0], df["vx"][0], df["vz"][0]))
    return pd.DataFrame(rows, columns=["t", "z_top", "nu", "vx", "vz"])


def cumulative(t, rate) -> np.ndarray:
    """Cumulative trapezoid integral of rate(t), starting at 0 at t[0]."""
    t = np.asarray(t, float)
    rate = np.asarray(rate, float)
    out = np.zeros_like(rate)
    if len(t) > 1:
        out[1:] = np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))
    return out


def dilatancy(eps_dot_zx, eps_dot_zz, min_rate: float = 0.0) -> np.ndarray:
    """tan psi = -eps_dot_zz / eps_dot_zx (Eq. 5); NaN where |eps_dot_zx| <= min_rate
    (1/s), e.g. at t = 0 when the bed is at rest."""
    a = np.asarray(eps_dot_zx, float)
    b = np.asarray(eps_dot_zz, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(np.abs(a) > min_rate, -b / a, np.nan)


def strain_rates(grains: pd.DataFrame, meta: dict, height: str = "H_s",
                 thickness: float | None = None, min_rate: float = 0.0) -> pd.DataFrame:
    """Eqs. 1-5 per grain sample: t, z_top, vx_top, vz_top, eps_dot_zx, eps_dot_zz
    (1/s), eps_zx, eps_zz (-), tan_psi (-). ``height``: 'H_s' (default, Eq. 1) or
    'centroid' (see module docstring)."""
    ts = top_slice(grains, meta, thickness)
    H = ts["z_top"].to_numpy(float) if height == "centroid" else float(meta["H_s"])
    if height not in ("centroid", "H_s"):
        raise ValueError("height must be 'centroid' or 'H_s'")
    out = pd.DataFrame({"t": ts["t"], "z_top": ts["z_top"], "vx_top": ts["vx"],
                        "vz_top": ts["vz"]})
    out["eps_dot_zx"] = ts["vx"].to_numpy(float) / H
    out["eps_dot_zz"] = -ts["vz"].to_numpy(float) / H
    out["eps_zx"] = cumulative(out["t"], out["eps_dot_zx"])
    out["eps_zz"] = cumulative(out["t"], out["eps_dot_zz"])
    out["tan_psi"] = dilatancy(out["eps_dot_zx"], out["eps_dot_zz"], min_rate)
    return out


def centre_of_mass_velocity(grains: pd.DataFrame, meta: dict) -> pd.DataFrame:
    """t, vx_cm (mass-weighted mean v_x of the mobile grains, m/s; grain mass ~ r^3)
    and vx_mid (volume-averaged v_x of the 4 d slice centred at H_s/2, m/s)."""
    g = geometry(meta)
    dz = 4.0 * g["d"]
    rows = []
    for t, s in mobile(grains).groupby("t", sort=True):
        r3 = s["r"].to_numpy(float) ** 3
        vx = s["vx"].to_numpy(float)
        h = s["z"].to_numpy(float) - g["z_base"]
        w = sphere_slab_volume(h, s["r"].to_numpy(float), g["H_s"] / 2 - dz / 2,
                               g["H_s"] / 2 + dz / 2)
        rows.append((t, np.sum(r3 * vx) / np.sum(r3),
                     np.sum(w * vx) / np.sum(w) if np.sum(w) > 0 else np.nan))
    return pd.DataFrame(rows, columns=["t", "vx_cm", "vx_mid"])


def global_packing_fraction(grains: pd.DataFrame, meta: dict,
                            thickness: float | None = None) -> pd.DataFrame:
    """Global packing fraction nu(t) of the bed (docs/physics.md section 4 definition, followed in time).

    Bed surface h_s(t) = H_s + mean vertical displacement (since the first sample) of
    the grains that were in the top slice [H_s - Dz, H_s] at the first sample
    (Lagrangian, by id; follows dilation and compaction). nu(t) = solid volume of
    mobile grains in [0, h_s(t)] (exact slab volumes) / (L_x L_y h_s(t)).
    Returns t, h_surface (m), nu (-)."""
    g = geometry(meta)
    dz = 4.0 * g["d"] if thickness is None else thickness
    mob = mobile(grains)
    t0 = mob["t"].min()
    s0 = mob[mob["t"] == t0]
    h0 = s0["z"].to_numpy(float) - g["z_base"]
    top_ids = s0["id"].to_numpy()[(h0 >= g["H_s"] - dz) & (h0 <= g["H_s"])]
    z0 = pd.Series(s0["z"].to_numpy(float), index=s0["id"].to_numpy())
    rows = []
    for t, s in mob.groupby("t", sort=True):
        zz = pd.Series(s["z"].to_numpy(float), index=s["id"].to_numpy())
        common = np.intersect1d(top_ids, zz.index.to_numpy())
        dh = float(np.mean(zz[common].to_numpy() - z0[common].to_numpy())) if len(common) else 0.0
        hs = g["H_s"] + dh
        vs = np.sum(sphere_slab_volume(s["z"].to_numpy(float) - g["z_base"],
                                       s["r"].to_numpy(float), 0.0, hs))
        rows.append((t, hs, vs / (g["area"] * hs)))
    return pd.DataFrame(rows, columns=["t", "h_surface", "nu"])


def running_median(x, window: int) -> np.ndarray:
    """Centred running median over ``window`` samples (odd; shrinks at the ends;
    NaNs ignored)."""
    x = np.asarray(x, float)
    if window <= 1:
        return x.copy()
    k = window // 2
    out = np.empty_like(x)
    for i in range(len(x)):
        seg = x[max(0, i - k): i + k + 1]
        seg = seg[np.isfinite(seg)]
        out[i] = np.median(seg) if len(seg) else np.nan
    return out


def values_at(t, series: dict[str, Any], t_star: float) -> dict[str, float]:
    """Linear interpolation of each series at t_star (e.g. nu_trig, eps_zx^trig)."""
    t = np.asarray(t, float)
    if not np.isfinite(t_star):
        return {k: np.nan for k in series}
    return {k: float(np.interp(t_star, t, np.asarray(v, float))) for k, v in series.items()}


def mean_grain_mass(grains: pd.DataFrame, rho_s: float) -> float:
    """Mean mass (kg) of the mobile grains of the first sample."""
    m = mobile(grains)
    s = m[m["t"] == m["t"].min()]
    return float(np.mean(rho_s * 4.0 / 3.0 * np.pi * s["r"].to_numpy(float) ** 3))


def inertial_number(eps_dot_zx, sigma_zz, m: float, d: float):
    """I = eps_dot_zx sqrt(m / (sigma_zz d)) (Eq. 6). eps_dot_zx (1/s), sigma_zz (Pa,
    e.g. model.sigma_zz_hydrostatic at the height wanted), m mean grain mass (kg),
    d mean diameter (m). Dimensionless."""
    return np.asarray(eps_dot_zx, float) * np.sqrt(m / (np.asarray(sigma_zz, float) * d))


def _fixed_ids(grains: pd.DataFrame) -> np.ndarray:
    return np.unique(grains.loc[grains["fixed"].to_numpy(bool), "id"].to_numpy())


def coordination_number(contacts: pd.DataFrame, grains: pd.DataFrame,
                        fn_min: float = 0.0) -> pd.DataFrame:
    """Z(t) = (number of grain-contact incidences on mobile grains) / N_mobile, over
    force-carrying contacts (fn > fn_min). A mobile-mobile contact counts twice, a
    mobile-base contact once. Returns t, Z, n_contacts."""
    fixed = _fixed_ids(grains)
    n_mob = grains.loc[~grains["fixed"].to_numpy(bool), "id"].nunique()
    rows = []
    for t, c in contacts.groupby("t", sort=True):
        c = c[c["fn"].to_numpy(float) > fn_min]
        m1 = ~np.isin(c["id1"].to_numpy(), fixed)
        m2 = ~np.isin(c["id2"].to_numpy(), fixed)
        rows.append((t, (m1.sum() + m2.sum()) / n_mob, int((m1 | m2).sum())))
    return pd.DataFrame(rows, columns=["t", "Z", "n_contacts"])


def _major_direction_xz(A: np.ndarray) -> tuple[float, float, float]:
    """Principal values (A1 >= A3) and major direction of the symmetric part of a 2x2 xz
    tensor [[xx, xz], [zx, zz]]: degrees in [0, 180) from +x towards -z (module docstring)."""
    S = 0.5 * (A + A.T)
    w, v = np.linalg.eigh(S)
    a1, a3 = w[1], w[0]
    vx, vz = v[0, 1], v[1, 1]
    ang = np.degrees(np.arctan2(-vz, vx)) % 180.0
    if np.isclose(ang, 180.0):
        ang = 0.0
    return float(a1), float(a3), float(ang)


def fabric_xz(nx, nz, ny=None) -> dict[str, float]:
    """Fabric tensor F_ab = <n_a n_b> (Eq. 38) restricted to the xz plane (the xz
    block of the 3D tensor; ny is not needed), principal values F1 >= F3,
    anisotropy a_c = 2 (F1 - F3) / (F1 + F3) (Eq. 39), major direction theta_c (deg
    from +x towards -z, the paper's convention). Returns dict F_xx, F_xz, F_zz, F1, F3, a_c,
    theta_c, n."""
    nx = np.asarray(nx, float)
    nz = np.asarray(nz, float)
    F = np.array([[np.mean(nx * nx), np.mean(nx * nz)], [np.mean(nx * nz), np.mean(nz * nz)]])
    f1, f3, ang = _major_direction_xz(F)
    return {"F_xx": F[0, 0], "F_xz": F[0, 1], "F_zz": F[1, 1], "F1": f1, "F3": f3,
            "a_c": 2.0 * (f1 - f3) / (f1 + f3), "theta_c": ang, "n": len(nx)}


def fabric_series(contacts: pd.DataFrame, grains: pd.DataFrame | None = None,
                  fn_min: float = 0.0) -> pd.DataFrame:
    """fabric_xz for every contact sample, over force-carrying contacts touching at
    least one mobile grain (all contacts when grains is None)."""
    fixed = _fixed_ids(grains) if grains is not None else np.array([], dtype=np.int64)
    rows = []
    for t, c in contacts.groupby("t", sort=True):
        c = c[c["fn"].to_numpy(float) > fn_min]
        keep = ~(np.isin(c["id1"].to_numpy(), fixed) & np.isin(c["id2"].to_numpy(), fixed))
        c = c[keep]
        rows.append({"t": t} | fabric_xz(c["nx"], c["nz"]))
    return pd.DataFrame(rows)


def granular_stress(contacts: pd.DataFrame, volume: float) -> np.ndarray:
    """Granular stress tensor sigma_ab = (1/V) sum_c f_a^c l_b^c (Pa, positive in
    compression) of one contact sample. f^c = fn n + ft is the force exerted by grain
    1 on grain 2, l^c the branch vector 1 -> 2, V (m^3) the control volume.
    Rows a = x, y, z of the force, columns b of the branch vector."""
    f = (contacts["fn"].to_numpy(float)[:, None]
         * contacts[["nx", "ny", "nz"]].to_numpy(float)
         + contacts[["ftx", "fty", "ftz"]].to_numpy(float))
    lv = contacts[["lx", "ly", "lz"]].to_numpy(float)
    return f.T @ lv / volume


def principal_direction_xz(S: np.ndarray) -> dict[str, float]:
    """Principal values (s1 >= s3) and major direction theta (deg in [0, 180) from +x towards
    -z, the paper's convention) of the xz block of a 3x3 tensor (symmetric part)."""
    A = np.array([[S[0, 0], S[0, 2]], [S[2, 0], S[2, 2]]])
    s1, s3, ang = _major_direction_xz(A)
    return {"s1": s1, "s3": s3, "theta": ang}


def stress_series(contacts: pd.DataFrame, grains: pd.DataFrame, meta: dict,
                  volume: float | None = None, fn_min: float = 0.0) -> pd.DataFrame:
    """Granular stress for every contact sample, over force-carrying contacts that
    touch at least one mobile grain, control volume V = L_x L_y H_s by default
    (the bed; base contacts enter with their full branch vector). Returns t,
    sigma_xx, sigma_zz, sigma_xz, sigma_zx (Pa), s1, s3 (Pa), theta_sigma (deg), mu
    (= -sigma_xz / sigma_zz, sigma_xz = sum f_x l_z / V: the shear force carried across
    planes parallel to the bed; module docstring)."""
    g = geometry(meta)
    V = g["area"] * g["H_s"] if volume is None else volume
    fixed = _fixed_ids(grains)
    rows = []
    for t, c in contacts.groupby("t", sort=True):
        c = c[c["fn"].to_numpy(float) > fn_min]
        keep = ~(np.isin(c["id1"].to_numpy(), fixed) & np.isin(c["id2"].to_numpy(), fixed))
        S = granular_stress(c[keep], V)
        p = principal_direction_xz(S)
        mu = -S[0, 2] / S[2, 2] if S[2, 2] != 0 else np.nan
        rows.append((t, S[0, 0], S[2, 2], S[0, 2], S[2, 0], p["s1"], p["s3"], p["theta"], mu))
    return pd.DataFrame(rows, columns=["t", "sigma_xx", "sigma_zz", "sigma_xz", "sigma_zx",
                                       "s1", "s3", "theta_sigma", "mu"])


def contact_series(contacts: pd.DataFrame, grains: pd.DataFrame, meta: dict) -> pd.DataFrame:
    """Per contact sample: t, Z, n_contacts (coordination_number), a_c, theta_c
    (fabric_series), theta_sigma, mu, sigma_zz (stress_series)."""
    z = coordination_number(contacts, grains)
    f = fabric_series(contacts, grains)
    s = stress_series(contacts, grains, meta)
    return z.merge(f[["t", "a_c", "theta_c"]], on="t").merge(s[["t", "theta_sigma", "mu", "sigma_zz"]], on="t")


def fluid_profiles(fluid: pd.DataFrame, meta: dict, thickness: float | None = None,
                   step: float | None = None) -> pd.DataFrame:
    """Slice-averaged fluid profiles (same slices as :func:`profiles`): t, z, p_f (Pa),
    ux, uy, uz (m/s)."""
    g = geometry(meta)
    dz = 4.0 * g["d"] if thickness is None else thickness
    centres = slice_centres(g["H_s"], g["d"], dz, step)
    out = []
    for t, f in fluid.groupby("t", sort=True):
        df = fluid_slice_average(f, g["z_base"], centres, dz)
        df.insert(0, "t", t)
        out.append(df)
    return pd.concat(out, ignore_index=True)


def pf_base(fluid: pd.DataFrame, meta: dict, half_width: float | None = None) -> pd.DataFrame:
    """Excess pressure at the base p_f(z=0, t) (Pa): fluid-fraction-weighted mean of
    the layers within half_width (default d/2) of the top of the rough base.
    Returns t, p_f0."""
    g = geometry(meta)
    hw = 0.5 * g["d"] if half_width is None else half_width
    s = fluid_at_height(fluid, g["z_base"], 0.0, "p_f", hw)
    return s.rename(columns={"p_f": "p_f0"})


def time_series(grains: pd.DataFrame, meta: dict, fluid: pd.DataFrame | None = None,
                height: str = "H_s") -> pd.DataFrame:
    """All per-sample scalars of a run in one table: t, eps_dot_zx, eps_dot_zz,
    eps_zx, eps_zz, tan_psi, vx_cm, vx_mid, nu, h_surface (+ p_f0 when fluid given,
    interpolated onto the grain sample times)."""
    sr = strain_rates(grains, meta, height=height)
    cm = centre_of_mass_velocity(grains, meta)
    nu = global_packing_fraction(grains, meta)
    out = sr.merge(cm, on="t").merge(nu, on="t")
    if fluid is not None and len(fluid):
        pf = pf_base(fluid, meta)
        out["p_f0"] = np.interp(out["t"], pf["t"], pf["p_f0"])
    return out
