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
    if Path(path).is_dir():
        die(f"--bed '{path}' is a folder: name a bed file in it (.parquet, .csv or .json of the common bed format)")
    if not (Path(path).exists() or Path(str(Path(path).with_suffix("")) + ".json").exists()):
        die(f"--bed: no such bed file '{path}' (prepare it with cases/yade/prepare.py)")
    try:
        bed, meta = bedio.read_bed(path)
    except (ValueError, FileNotFoundError, KeyError) as e:
        die(f"--bed '{path}': {e}")
    if not 0 < meta["nu_0"] <= 0.7405:
        die(f"bed nu_0 = {meta['nu_0']} must be in (0, 0.7405] (0.7405: densest sphere packing)")
    return bed, meta


# The largest overlap accepted between two grains (mobile or base), as a fraction of the
# smaller radius. Prepared beds hold <= 0.001 (their preparation's soft contacts under the
# buoyant weight; records/paper/beds_*); 0.05 is 50 times that. A deeper overlap is not a
# state at rest: the run's contact law throws the pair apart at t = 0.
OVERLAP_MAX = 0.05
# The bed json's d_mean must be the mean diameter of its mobile grains within this fraction
# (a sample of ~1000 grains of the paper's distribution has its mean within 0.3 % of the
# nominal one); the lattice spacing is d_mean / d_over_dx, so a wrong d_mean is a wrong
# resolution. d_min / d_max, when given, must bound every mobile diameter (to 1e-9 relative).
D_MEAN_TOL = 0.05
# nu at t = 0 (after the pre-relaxation) may differ from the bed's nu_0 by at most this
# (a quarter of the grid's spacing in nu_0, 0.01); the relaxation of a prepared bed moves it
# by ~1e-4.
NU_START_TOL = 0.0025


def check_sizes(bed, meta, die):
    """d_mean (and d_min, d_max when given) of the json against the grains: finite, > 0, the
    mean mobile diameter within D_MEAN_TOL, every mobile diameter within [d_min, d_max]."""
    import math
    dm = meta.get("d_mean")
    if not (isinstance(dm, (int, float)) and math.isfinite(dm) and dm > 0):
        die(f"bed: d_mean = {dm} must be a finite diameter > 0 [m]")
    mob = bed[~bed.fixed] if (~bed.fixed).any() else bed
    d = 2.0 * mob.r.to_numpy()
    if abs(d.mean() / dm - 1.0) > D_MEAN_TOL:
        die(f"bed: d_mean = {dm:.6g} m but the mobile grains' mean diameter is {d.mean():.6g} m (allowed: within "
            f"{100 * D_MEAN_TOL:g} %; the lattice spacing is d_mean / d_over_dx)")
    for key, bad, word in (("d_min", d.min() < (meta.get("d_min") or 0) * (1 - 1e-9), "smallest"),
                           ("d_max", d.max() > (meta.get("d_max") or math.inf) * (1 + 1e-9), "largest")):
        if meta.get(key) is not None and bad:
            die(f"bed: {key} = {meta[key]:.6g} m but the {word} mobile grain has d = "
                f"{(d.min() if key == 'd_min' else d.max()):.6g} m")


def check_start(nu_start, meta, die):
    """nu of the bed at t = 0 (after the pre-relaxation) against the bed's nu_0 (NU_START_TOL)."""
    if not abs(nu_start - float(meta["nu_0"])) <= NU_START_TOL:
        die(f"the bed at t = 0 (after the pre-relaxation) fills nu = {nu_start:.4f} of its slab, its json says "
            f"nu_0 = {float(meta['nu_0']):.4f} (allowed: within {NU_START_TOL}; grains thrown out of the slab?)")


def start_packing(z, r, meta, die):
    """nu at t = 0 of the mobile grains (centres z, radii r) in the bed's slab z_base .. z_base +
    H_s, checked against nu_0 (check_start); returns it."""
    nu = bedio.slab_packing_fraction(np.asarray(z, float), np.asarray(r, float), meta["L_x"], meta["L_y"],
                                     meta["z_base"], meta["z_base"] + meta["H_s"])
    check_start(nu, meta, die)
    return nu


def load_bed(path, die):
    """(grains, meta) of a bed file, checked: read_bed_checked, d_mean / d_min / d_max against
    the grains (check_sizes), no pair overlapping by more than OVERLAP_MAX of the smaller
    radius (check_overlaps), and nu_0 that of the grains (bedio.check_nu_0)."""
    bed, meta = read_bed_checked(path, die)
    check_sizes(bed, meta, die)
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
    """Grains overlapping the floor by more than a radius (a mobile centre below z = 0), or
    a mobile grain overlapping a base grain or another mobile grain by more than OVERLAP_MAX
    of the smaller radius (periodic in x, y). Calls die(message) on the first one."""
    mob, fix = bed[~bed.fixed], bed[bed.fixed]
    if (mob.z < 0).any():
        i = mob.index[np.argmin(mob.z.to_numpy())]
        die(f"grain {int(bed.id[i])} overlaps the base by more than its radius (centre z = {bed.z[i]:.3g} m < 0)")
    X, R = mob[["x", "y", "z"]].to_numpy(), mob.r.to_numpy()
    for other, Ro, what in ((fix, fix.r.to_numpy(), "base grain"), (mob, R, "grain")):
        if not len(other) or not len(mob):
            continue
        Y = other[["x", "y", "z"]].to_numpy()
        for lo in range(0, len(X), 256):
            dist = _distances(X[lo:lo + 256], Y, meta)
            if other is mob:
                rows = np.arange(lo, min(lo + 256, len(X)))
                dist[rows - lo, rows] = np.inf
            r1, r2 = R[lo:lo + 256, None], Ro[None, :]
            frac = (r1 + r2 - dist) / np.minimum(r1, r2)
            bad = np.argwhere(frac > OVERLAP_MAX)
            if len(bad):
                i, j = bad[0][0], bad[0][1]
                die(f"grain {int(mob.id.iloc[i + lo])} and {what} {int(other.id.iloc[j])} overlap by "
                    f"{100 * frac[i, j]:.3g} % of the smaller radius (allowed: {100 * OVERLAP_MAX:g} %; "
                    f"prepared beds hold <= 0.1 %): not a bed at rest")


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


MACH_SPEED = 10.0       # c_s >= MACH_SPEED sqrt(g d): the grain-scale speed sqrt(g d) at Mach <= 0.1
DRAG_STEPS = 10.0       # dt_LBM <= t_p / DRAG_STEPS, t_p = rho_s d^2 / (18 eta) the grains' drag response time


def check_coupling(meta, P, die):
    """The lattice velocity c = dx / dt_LBM must give a fluid that (1) resolves the grains'
    drag response, dt_LBM <= t_p / 10 with t_p = rho_s d^2 / (18 eta) (Stokes' relaxation time
    of a grain); (2) stays weakly compressible at the grain-scale speed, c_s = c / sqrt(3) >=
    10 sqrt(g d) (Mach <= 0.1 at sqrt(g d)); (3) steps no faster than the DEM, dt_LBM >= dt_dem
    (a shorter fluid step cannot be sub-cycled: the coupling would cap c silently). Calls
    die(one line naming lattice_velocity and its allowed range)."""
    import math
    if P.get("fluid", "lbm") == "none":
        return
    d = meta["d_mean"]
    dx = d / P["d_over_dx"]
    t_p = P["rho_s"] * d * d / (18.0 * P["eta"])
    c_min = max(MACH_SPEED * math.sqrt(3.0 * P["g"] * d), dx * DRAG_STEPS / t_p)
    c_max = dx / P["dt_dem"]
    c = P["lattice_velocity"]
    if not c_min <= c <= c_max:
        die(f"lattice_velocity = {c:g} m/s must be in [{c_min:.3g}, {c_max:.3g}] m/s for this bed and profile "
            f"(low end: Mach <= 0.1 at sqrt(g d) and dt_LBM <= t_p / {DRAG_STEPS:g}, t_p = rho_s d^2 / (18 eta) = "
            f"{t_p:.3g} s; high end: dt_LBM = dx / c >= dt_dem = {P['dt_dem']:g} s)")


def check_memory(G, meta, P, die, bytes_per_value=8):
    """The lattice's populations (19 per node, ghost layers included) must fit in this
    machine's memory; die(one line with the lattice size, the memory it needs and has)."""
    import os
    if P.get("fluid", "lbm") == "none":
        return
    nx, ny = round(meta["L_x"] / G["dx"]), round(meta["L_y"] / G["dx"])
    need = 19 * (nx + 2) * (ny + 2) * (G["nz"] + 2) * bytes_per_value
    try:
        have = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError):
        return
    if need > 0.8 * have:
        die(f"d_over_dx = {P['d_over_dx']:g}: the lattice {nx} x {ny} x {G['nz']} needs {need / 2**30:.3g} GiB for its "
            f"populations, this machine has {have / 2**30:.3g} GiB (allowed: 80 %); lower d_over_dx")


def checked_geometry(meta, P, theta_deg, die):
    """run_geometry of an immersed run after its lattice checks: the lattice velocity's range
    (check_coupling) before, the lattice's memory (check_memory) after."""
    check_coupling(meta, P, die)
    G = run_geometry(meta, P, theta_deg)
    check_memory(G, meta, P, die)
    return G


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
