"""Set-up of a run that every backend shares: the bed loaded and checked (format, nu_0,
overlaps), the DEM time step checked against the contact duration, and the run geometry
(lattice spacing, fluid height, tilted gravity, stiffness level)."""
from pathlib import Path

import numpy as np

from immersed import bedio


# run.json derived.pre_relaxation of a run started with pre_relax false (every backend)
NO_PRE_RELAX = {"steps": 0, "skipped": True, "note": "none (pre_relax false): the bed as given is the state at t = 0"}


def read_bed_checked(path, die):
    """(grains, meta) of a bed file that exists, reads in the common bed format
    (bedio.read_bed) and has 0 < nu_0 <= 0.7405; otherwise one line through `die`."""
    if not (Path(path).exists() or Path(str(Path(path).with_suffix("")) + ".json").exists()):
        die(f"--bed: no such bed file '{path}' (prepare it with cases/yade/prepare.py)")
    try:
        bed, meta = bedio.read_bed(path)
    except (ValueError, FileNotFoundError, KeyError) as e:
        die(f"--bed '{path}': {e}")
    if not 0 < meta["nu_0"] <= 0.7405:
        die(f"bed nu_0 = {meta['nu_0']} must be in (0, 0.7405] (0.7405: densest sphere packing)")
    return bed, meta


def load_bed(path, die):
    """(grains, meta) of a bed file, checked: read_bed_checked, then no grain overlapping the
    base or another grain by more than a radius, and nu_0 that of the grains
    (bedio.check_nu_0)."""
    bed, meta = read_bed_checked(path, die)
    check_overlaps(bed, meta, die)
    try:
        bedio.check_nu_0(bed, meta)
    except ValueError as e:
        die(f"--bed '{path}': {e}")
    return bed, meta


def _distances(A, B, meta):
    """Centre distances (len(A), len(B)) [m], minimum image in the periodic x, y."""
    d = A[:, None, :] - B[None, :, :]
    for a, L in ((0, meta["L_x"]), (1, meta["L_y"])):
        d[..., a] -= L * np.round(d[..., a] / L)
    return np.linalg.norm(d, axis=2)


def check_overlaps(bed, meta, die):
    """Grains overlapping the base by more than a radius: a mobile centre below the floor,
    or inside a fixed grain (periodic in x, y). Calls die(message) on the first one."""
    mob, fix = bed[~bed.fixed], bed[bed.fixed]
    if (mob.z < 0).any():
        i = mob.index[np.argmin(mob.z.to_numpy())]
        die(f"grain {int(bed.id[i])} overlaps the base by more than its radius (centre z = {bed.z[i]:.3g} m < 0)")
    if len(fix) and len(mob):
        dist = _distances(mob[["x", "y", "z"]].to_numpy(), fix[["x", "y", "z"]].to_numpy(), meta)
        bad = np.argwhere(dist < fix.r.to_numpy()[None, :])
        if len(bad):
            m_, f_ = bad[0]
            die(f"grain {int(mob.id.iloc[m_])} overlaps base grain {int(fix.id.iloc[f_])} by more than a radius "
                f"(centre distance {dist[m_, f_]:.3g} m < {fix.r.iloc[f_]:.3g} m)")
    # mobile pairs overlapping by more than the smaller radius (centre distance < larger
    # radius): no prepared bed has them (its overlaps are ~1e-4 d); YADE would start with
    # forces ~ kn r and blow the bed apart, or its collider abort
    X, R = mob[["x", "y", "z"]].to_numpy(), mob.r.to_numpy()
    for lo in range(0, len(X), 256):
        dist = _distances(X[lo:lo + 256], X, meta)
        rows = np.arange(lo, min(lo + 256, len(X)))
        dist[rows - lo, rows] = np.inf
        bad = np.argwhere(dist < np.maximum(R[lo:lo + 256, None], R[None, :]))
        if len(bad):
            i, j = bad[0][0] + lo, bad[0][1]
            die(f"grains {int(mob.id.iloc[i])} and {int(mob.id.iloc[j])} overlap by more than the smaller radius "
                f"(centre distance {dist[i - lo, j]:.3g} m < {max(R[i], R[j]):.3g} m): not a prepared bed")


def check_time_step(bed, P, die):
    """The DEM step must resolve the shortest contact: the undamped duration of a contact
    between the two lightest grains, t_c = pi sqrt(m_min / (2 kn)), must be >= 10 dt_dem
    (the paper used ~12-15 steps per contact; the profiles use 11.8). Calls die(message)."""
    r_min = float(bed.r[~bed.fixed].min()) if (~bed.fixed).any() else float(bed.r.min())
    m_min = P["rho_s"] * 4.0 / 3.0 * np.pi * r_min ** 3
    t_c = np.pi * np.sqrt(m_min / (2.0 * P["kn"]))
    if P["dt_dem"] > t_c / 10.0:
        die(f"dt_dem = {P['dt_dem']:.3g} s is too long for kn = {P['kn']:.3g} N/m: allowed <= t_c/10 = "
            f"{t_c / 10:.3g} s (t_c = pi sqrt(m_min/(2 kn)) = {t_c:.3g} s, lightest grain {m_min:.3g} kg)")


def run_geometry(meta, P, theta_deg):
    """Derived numbers of an immersed run, the same for every backend: d_mean, lattice
    spacing dx = d / d_over_dx, fluid height (z_base + H_s + H_f_extra_d d rounded up to
    whole dx: nz, z_top), tilted gravity g (sin theta, 0, -cos theta), buoyant weight
    stress at the base sigma_zz and stiffness level kappa = kn / (sigma_zz d) (docs/physics.md section 2)."""
    import math
    d = meta["d_mean"]
    dx = d / P["d_over_dx"]
    nz = int(math.ceil((meta["z_base"] + meta["H_s"] + P["H_f_extra_d"] * d) / dx - 1e-9))
    th = math.radians(theta_deg)
    sigma_zz = meta["nu_0"] * (P["rho_s"] - P["rho_f"]) * P["g"] * meta["H_s"] * math.cos(th)
    return {"d_mean": d, "dx": dx, "nz": nz, "z_top": nz * dx, "theta_rad": th,
            "gvec": (P["g"] * math.sin(th), 0.0, -P["g"] * math.cos(th)), "nu0": meta["nu_0"],
            "sigma_zz": sigma_zz, "kappa": P["kn"] / (sigma_zz * d) if sigma_zz > 0 else math.inf}
