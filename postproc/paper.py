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
# value: the paper's number (None where it states a text only: "text" then says what it
# states); source: where in the paper it is stated (section, figure, equation). They are
# compared with ours, never tuned to; never our own numbers.
FINDINGS = {
    "nu_transition": {"finding": "loose/dense transition nu_c (regimes at 26 deg)", "value": 0.595,
                      "text": "0.59-0.60 (loose for nu_0 <= 0.59, dense above)", "source": "Sec. III, Fig. 5"},
    "outcome_dense": {"finding": "outcome of the dense beds (nu_0 >= 0.60)", "value": None,
                      "text": "every dense bed creeps, then fails (a trigger at every nu_0 >= 0.60, 24, 26, 28 deg)",
                      "source": "Secs. III-V, Figs. 5, 8, 9"},
    "a": {"finding": "a of Eq. 13 (tan psi+ = a (nu_0 - nu*))", "value": 4.4,
          "text": "~4.4 (experiments ~3)", "source": "Fig. 13, Eq. 13"},
    "nu_star": {"finding": "nu* of Eq. 13", "value": 0.59, "text": "~0.59", "source": "Fig. 13, Eq. 13"},
    "ab": {"finding": "a b of Eq. 28 (tan theta/<R> against nu_0 - nu*)", "value": 0.0,
           "text": "b ~ 0: tan theta/<R> independent of nu_0, growing with theta", "source": "Fig. 14, Eq. 28"},
    "s": {"finding": "s of Eq. 41 (mu*(theta))", "value": 0.3, "text": "0.3 (fits every run and the experiments; "
          "s = 0 does not)", "source": "Fig. 21, Eq. 42"},
    "theta_r_deg": {"finding": "angle of repose theta_r (deg)", "value": 22.0,
                    "text": "~22 (mu*(theta_r) = tan theta_r ~ 0.4)", "source": "Sec. II; Sec. VI after Eq. 41"},
    "theta_r_R1_deg": {"finding": "theta_r as the angle where <R> = 1 (deg)", "value": 22.0,
                       "text": "22 (Eq. 42 with s = 0.3 fits every run)", "source": "Fig. 21, Eq. 42"},
    "a_eq35": {"finding": "prefactor of Eq. 35 fitted with nu* fixed (slope of Fig. 17)", "value": None,
               "text": "t_trig/t_c linear in nu_0 (Eq. 35: slope a of Eq. 13 times eps_zx^trig)",
               "source": "Fig. 17, Eq. 35"},
    "eps_zx_trig": {"finding": "shear strain at the trigger eps_zx^trig (mean, spread)", "value": 0.2,
                    "text": "~0.2 (0.18-0.22), independent of nu_0 and theta (experiments ~0.25)",
                    "source": "Sec. V C, Fig. 9"},
    "eps_zx_trig_first": {"finding": "shear strain at the literal trigger (first return of psi to zero)",
                          "value": 0.2, "text": "~0.2 (0.18-0.22) at the trigger, the first time psi returns to zero",
                          "source": "Sec. III, Fig. 6; Sec. V C, Fig. 9"},
    "nu_trig": {"finding": "packing fraction at the trigger nu_trig", "value": 0.605,
                "text": "0.60-0.61 for nu_0 = 0.60-0.63, above nu*", "source": "Fig. 8b"},
    "eq23_ratio": {"finding": "creep p_f(0) over Eq. 23's (measured creep means of nu, eps_dot_zz)", "value": 1.0,
                   "text": "Darcy (Eq. 23) without adjusted parameters: 1", "source": "Figs. 11, 12, Eq. 23"},
    "Z_creep": {"finding": "coordination number Z during creep", "value": 4.7,
                "text": "~4.7, nearly constant during creep up to eps_zx ~ 0.2", "source": "Fig. 18"},
    "a_c0": {"finding": "fabric anisotropy a_c at the start of creep (a_c0)", "value": 0.35,
             "text": "~0.35 (the first peak after the tilt grows linearly with theta, Eq. 40)",
             "source": "Fig. 18; Fig. 20"},
    "a_c_creep": {"finding": "fabric anisotropy a_c during creep", "value": None,
                  "text": "grows from ~0.35 to ~0.45 at failure, then stays", "source": "Fig. 18"},
    "theta_c0": {"finding": "fabric direction theta_c at the start of creep (deg)", "value": 42.0,
                 "text": "~42 after the tilt", "source": "Fig. 19"},
    "theta_c_trig": {"finding": "fabric direction theta_c at the trigger (deg)", "value": 45.0,
                     "text": "~45 at failure (linear trend in eps_zx)", "source": "Fig. 19"},
    "nu_flow": {"finding": "packing fraction of the flow after failure (the steady nu*)", "value": 0.58,
                "text": "~0.58 at 24 deg, smaller at larger theta; steady by t ~ 1.5 s", "source": "Sec. III, Fig. 7"},
    "R_theta": {"finding": "<R>(theta) during creep (Eq. 42)", "value": None,
                "text": "Eq. 42 with s = 0.3, theta_r = 22 deg fits every run", "source": "Fig. 21, Eq. 42"},
    "I_max": {"finding": "largest inertial number during creep, top layer (mid-height beside)", "value": 0.003,
              "text": "0.003, topmost layer, 28 deg", "source": "Sec. III, Eq. 6"},
    "t_fail_abs": {"finding": "absolute failure time, nu_0 = 0.63, 26 deg", "value": None,
                   "text": "~0.28 s (slope failure; the lowest layers later)", "source": "Sec. III, Fig. 4"},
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
