"""The DEM part of a YADE case, shared by avalanche.py (immersed run) and repose.py (dry
tilting test): bed checks, the periodic cell with its grains, and the contact law.

Contact law (SPEC section 2): linear spring-dashpot, Coulomb friction mu_s. YADE's
ViscElMat combines the per-material kn, cn, ks, cs in series, so each material gets
twice the per-contact values of the run profile.
"""
from pathlib import Path

import numpy as np

import bedio


def load_bed(path, die):
    """(grains, meta) of a bed file, checked: exists, readable, 0 < nu_0 <= 0.7405, no
    grain overlapping the base or another grain by more than a radius, nu_0 that of the
    grains (bedio.check_nu_0)."""
    if not (Path(path).exists() or Path(str(Path(path).with_suffix("")) + ".json").exists()):
        die(f"--bed: no such bed file '{path}' (prepare it with cases/yade/prepare.py)")
    try:
        bed, meta = bedio.read_bed(path)
    except (ValueError, FileNotFoundError, KeyError) as e:
        die(f"--bed '{path}': {e}")
    if not 0 < meta["nu_0"] <= 0.7405:
        die(f"bed nu_0 = {meta['nu_0']} must be in (0, 0.7405] (0.7405: densest sphere packing)")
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


def build_scene(bed, meta, P, height):
    """Reset O: periodic cell L_x x L_y x height (z never wraps for contacts) holding the
    bed's grains (fixed ones fixed) of one ViscElMat material from the profile P."""
    import math
    from yade import O, utils
    from yade.wrapper import ViscElMat

    O.reset()
    O.periodic = True
    O.cell.setBox(meta["L_x"], meta["L_y"], height)
    mat = O.materials.append(ViscElMat(
        density=P["rho_s"], kn=2 * P["kn"], cn=2 * P["gamma_n"], ks=2 * P["kt_over_kn"] * P["kn"],
        cs=2 * P["gamma_t"], frictionAngle=math.atan(P["mu_s"]), label="grains"))
    for row in bed.itertuples():
        O.bodies.append(utils.sphere((row.x, row.y, row.z), row.r, material=mat, fixed=bool(row.fixed)))


def contact_engines():
    """Collider and interaction loop of the linear spring-dashpot law."""
    from yade.wrapper import (Bo1_Sphere_Aabb, Ig2_Sphere_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                              Ip2_ViscElMat_ViscElMat_ViscElPhys, Law2_ScGeom_ViscElPhys_Basic)
    return [InsertionSortCollider([Bo1_Sphere_Aabb()], label="collider"),
            InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_ViscElMat_ViscElMat_ViscElPhys()],
                            [Law2_ScGeom_ViscElPhys_Basic()])]


def relax(g_mag, P, tol=0.01, damping=0.4, max_steps=200000, check_every=200):
    """Bring the loaded bed to rest under the run's own contact law before t = 0.

    A bed is prepared with the preparation profile's (softer) contacts and without
    buoyancy; its overlaps therefore hold forces that do not balance the run's contact
    law, and would kick every grain when the run starts (measured on the quick loose bed:
    mean grain speed ~1e-2 m/s in the first 25 ms of a dry tilt). This relaxes the bed,
    untilted, under the vertical gravity g_mag [m/s^2] (the run's effective weight) with
    local damping until the unbalanced-force ratio < tol, then zeroes all velocities and
    resets the clock. Positions move by ~ the overlaps (~ d / kappa). Returns
    (steps, unbalanced ratio)."""
    from yade import O, utils
    from yade.wrapper import ForceResetter, NewtonIntegrator

    engines, dt = O.engines, O.dt
    O.engines = [ForceResetter(), *contact_engines(), NewtonIntegrator(damping=damping, gravity=(0, 0, -g_mag))]
    O.dt = P["dt_dem"]
    steps, ub = 0, float("inf")
    while steps < max_steps:
        O.run(check_every, True)
        steps += check_every
        ub = utils.unbalancedForce()
        if ub < tol:
            break
    for b in O.bodies:
        b.state.vel = (0, 0, 0)
        b.state.angVel = (0, 0, 0)
    O.engines, O.dt = engines, dt
    O.resetTime()
    return steps, ub


def run_geometry(meta, P, theta_deg):
    """Derived numbers of an immersed run, the same for every backend: d_mean, lattice
    spacing dx = d / d_over_dx, fluid height (z_base + H_s + H_f_extra_d d rounded up to
    whole dx: nz, z_top), tilted gravity g (sin theta, 0, -cos theta), buoyant weight
    stress at the base sigma_zz and stiffness level kappa = kn / (sigma_zz d) (SPEC 2)."""
    import math
    d = meta["d_mean"]
    dx = d / P["d_over_dx"]
    nz = int(math.ceil((meta["z_base"] + meta["H_s"] + P["H_f_extra_d"] * d) / dx - 1e-9))
    th = math.radians(theta_deg)
    sigma_zz = meta["nu_0"] * (P["rho_s"] - P["rho_f"]) * P["g"] * meta["H_s"] * math.cos(th)
    return {"d_mean": d, "dx": dx, "nz": nz, "z_top": nz * dx, "theta_rad": th,
            "gvec": (P["g"] * math.sin(th), 0.0, -P["g"] * math.cos(th)), "nu0": meta["nu_0"],
            "sigma_zz": sigma_zz, "kappa": P["kn"] / (sigma_zz * d) if sigma_zz > 0 else math.inf}
