"""run.json, the record of a run (docs/schema.md): the key set every backend writes.

    run = runjson.make("done", "yade", args, nu_0, geometry, P, gvec, t_end, derived, versions)
    run |= {"wall_time_s": ..., ...}          # what the backend adds (timings, resume state)

The keys of `make` are the same for every backend, in this order: status, backend, profile,
bed, theta_deg, nu_0, the geometry (L_x, L_y, z_base, H_s, N_mobile, N_fixed, d_mean), the
physics in SI (rho_s, rho_f, eta, g, gravity, mu_s, kn, gamma_n, kt, gamma_t), the resolved
run parameters, t_end, derived (the backend's numerics: time steps, lattice or mesh,
kappa, ...) and versions (code version first)."""

GEOMETRY = ("L_x", "L_y", "z_base", "H_s", "N_mobile", "N_fixed", "d_mean")
KEYS = ("status", "backend", "profile", "bed", "theta_deg", "nu_0", *GEOMETRY, "rho_s", "rho_f", "eta", "g",
        "gravity", "mu_s", "kn", "gamma_n", "kt", "gamma_t", "parameters", "t_end", "derived", "versions")
STATUSES = ("running", "done", "failed")


def make(status: str, backend: str, profile: str, bed: str, theta_deg: float, nu_0: float, geometry: dict,
         P: dict, gravity, t_end: float, derived: dict, versions: dict) -> dict:
    """The common part of run.json. geometry: the GEOMETRY keys of the simulated cell (the
    bed's, or a tiled copy of it); P: the resolved run parameters (immersed.runparams)."""
    if status not in STATUSES:
        raise ValueError(f"status = {status!r} must be one of {STATUSES}")
    missing = [k for k in GEOMETRY if k not in geometry]
    if missing:
        raise ValueError(f"geometry: missing {missing}")
    return {"status": status, "backend": backend, "profile": profile, "bed": str(bed), "theta_deg": float(theta_deg),
            "nu_0": float(nu_0), **{k: geometry[k] for k in GEOMETRY},
            "rho_s": P["rho_s"], "rho_f": P["rho_f"], "eta": P["eta"], "g": P["g"], "gravity": [float(x) for x in gravity],
            "mu_s": P["mu_s"], "kn": P["kn"], "gamma_n": P["gamma_n"], "kt": P["kt_over_kn"] * P["kn"],
            "gamma_t": P["gamma_t"], "parameters": P, "t_end": t_end, "derived": derived, "versions": versions}
