"""The paper's stated parameters (Mutabaruka et al. 2014) and the time scales its own model
gives with them, for the report's side-by-side table.

With c = 150 (Kozeny-Carman), eta = 0.025 Pa s, d = 0.69 mm, H_s = 25 d, rho_s = 2600,
rho_f = 1000 kg/m^3, nu_0 = 0.63 at theta = 26 deg and R ~ 1.1-1.2, Eq. 30 gives t_c of
several hundred seconds, and Eq. 35 with tan psi+ = a (nu_0 - nu*) and the failure strain
a trigger after t_c tan psi+ eps_zx^trig, i.e. tens of seconds for tan psi+ ~ 0.1 and
eps_zx^trig ~ 0.2-0.5; the paper reports a failure at t ~ 0.28 s. Eq. 23 with p_f(0) =
(1 - R) sigma_zz(0) gives the creep's dilation rate -1/t_c, i.e. a change of nu of
nu_0 t / t_c ~ 1e-3 or less by that time. These numbers are computed here, not typed: see
:func:`time_scales`. The analysis does not tune anything to 0.28 s.
"""
from __future__ import annotations

import numpy as np

from . import model

__all__ = ["PAPER", "FINDINGS", "time_scales"]

PAPER = {"c_kc": 150.0, "eta": 0.025, "d": 6.9e-4, "H_s_d": 25.0, "rho_s": 2600.0, "rho_f": 1000.0,
         "g": 9.81, "nu_0": 0.63, "theta_deg": 26.0, "R": (1.1, 1.2), "t_fail_reported_s": 0.28}


# The paper's quantitative findings, for postproc.findings (the report's side-by-side table).
# value: the paper's number where this project's sources state it, else None: the report
# then says "not in the project's sources". To compare with the paper, write its value here
# (with the figure or equation it is read from); the verdict follows. Never our own numbers.
_NA = None
FINDINGS = {
    "nu_transition": {"finding": "loose/dense transition nu_c (regimes at 26 deg)", "value": _NA},
    "a": {"finding": "a of Eq. 13 (tan psi+ = a (nu_0 - nu*))", "value": _NA},
    "nu_star": {"finding": "nu* of Eq. 13", "value": _NA},
    "s": {"finding": "s of Eq. 41 (mu*(theta))", "value": _NA},
    "theta_r_deg": {"finding": "angle of repose theta_r (deg)", "value": _NA},
    "a_eq35": {"finding": "prefactor of Eq. 35 fitted with nu* fixed (slope of Fig. 17)", "value": _NA},
    "eps_zx_trig": {"finding": "shear strain at the trigger eps_zx^trig (mean, spread)", "value": _NA},
    "nu_trig": {"finding": "packing fraction at the trigger nu_trig", "value": _NA},
    "Z_creep": {"finding": "coordination number Z during creep", "value": _NA},
    "a_c0": {"finding": "fabric anisotropy a_c at the start of creep (a_c0)", "value": _NA},
    "a_c_creep": {"finding": "fabric anisotropy a_c during creep", "value": _NA},
    "theta_c0": {"finding": "fabric direction theta_c at the start of creep (deg)", "value": 42.0,
                 "source": "Fig. 19, read as '42 -> 45 deg during creep'"},
    "theta_c_trig": {"finding": "fabric direction theta_c at the trigger (deg)", "value": 45.0,
                     "source": "Fig. 19, read as '42 -> 45 deg during creep'"},
    "nu_flow": {"finding": "packing fraction of the flow after failure (the steady nu*)", "value": _NA},
    "R_theta": {"finding": "<R>(theta) during creep (Eq. 42)", "value": _NA},
    "I_max": {"finding": "largest inertial number during creep I_max", "value": _NA},
    "t_fail_abs": {"finding": "absolute failure time, nu_0 = 0.63, 26 deg", "value": _NA,
                   "text": "~0.28 s", "source": "the paper's text"},
}


def time_scales(tan_psi_plus: float = np.nan, eps_zx_trig: float = np.nan, p: dict = PAPER) -> list[dict]:
    """One dict per R of p['R']: R, t_c (s, Eq. 30), t_trig_eq35 (s: t_c tan_psi_plus
    eps_zx_trig, Eq. 35; NaN without them), dnu_at_reported (change of nu by the reported
    failure time at the Eq. 23 / Eq. 30 creep rate, nu_0 t / t_c), t_reported (s)."""
    H = p["H_s_d"] * p["d"]
    out = []
    for R in p["R"]:
        tc = float(model.t_c(p["nu_0"], R, H, p["d"], p["eta"], p["theta_deg"], p["rho_s"], p["rho_f"],
                             p["g"], p["c_kc"]))
        out.append({"R": R, "t_c": tc, "t_trig_eq35": tc * tan_psi_plus * eps_zx_trig,
                    "dnu_at_reported": p["nu_0"] * p["t_fail_reported_s"] / tc,
                    "t_reported": p["t_fail_reported_s"]})
    return out
