"""Continuum model of the creep and trigger of an immersed dense bed (docs/physics.md section 7,
Sec. V of Mutabaruka et al. 2014). Every function takes SI inputs (m, s, Pa, kg/m^3,
Pa s, m/s^2; angles in degrees unless the name ends in _rad) and works on numpy
arrays. Heights z are measured from the top of the rough base (0 <= z <= H_s).
Stresses and strains are positive in compression; excess pore pressure p_f is
negative (suction) while the bed dilates.

Derivation of the creep law (Eqs. 29-34) used here, from Eqs. 16, 23, 26 only:
  p_f(0)/sigma_zz(0) = 1 - R  with  p_f(0) = c eta nu^2 H^2 eps_dot_zz / (2 d^2 (1-nu)^3),
  sigma_zz(0) = nu (rho_s - rho_f) g H cos(theta)
  => eps_dot_zz = -(R - 1) 2 d^2 (1-nu)^3 (rho_s-rho_f) g cos(theta) / (c eta nu H).
Mass conservation of the grains: d nu / dt = nu eps_dot_zz, so
  d nu / dt = -A (1 - nu)^3,   A = 2 (R-1) d^2 (rho_s-rho_f) g cos(theta) / (c eta H),
which (R constant = its creep average <R>) integrates to
  nu(t) = 1 - (1 - nu_0) / sqrt(1 - 2 nu_0 t / ((1 - nu_0) t_c))          (Eq. 31)
with the characteristic time (eps_dot_zz(0) = -1/t_c)
  t_c = c eta nu_0 H / (2 (R - 1) d^2 (1 - nu_0)^3 (rho_s - rho_f) g cos(theta))   (Eq. 30)
and, to first order in t/t_c, nu/nu_0 = 1 - t/t_c (Eq. 32), eps_zz = -t/t_c (Eq. 34).
These forms follow from the equations above (docs/physics.md section 7; open points in
postproc/README.md).
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "sigma_zz_hydrostatic", "kozeny_carman_permeability", "darcy_pressure_gradient",
    "pf_profile", "R_from_pressure", "R_model", "creep_rate_constant", "t_c",
    "eps_dot_zz_creep", "nu_creep", "nu_creep_linear", "eps_zz_creep",
    "eps_zz_creep_linear", "tan_psi_peak", "t_trig_over_tc", "t_trig_model",
    "t_trig_scaling", "nu_trig_over_nu0", "mu_star_theta", "R_theta",
    "R_theta_linear", "creep_time_weakening",
]


def _cos(theta_deg):
    return np.cos(np.deg2rad(theta_deg))


def sigma_zz_hydrostatic(z, nu, H_s, theta_deg, rho_s, rho_f, g=9.81):
    """Eq. 16: normal stress (Pa) from the buoyant weight of the grains above z:
    sigma_zz(z) = nu g (rho_s - rho_f) (H_s - z) cos(theta)."""
    return nu * g * (rho_s - rho_f) * (H_s - np.asarray(z, float)) * _cos(theta_deg)


def kozeny_carman_permeability(nu, d, c=150.0):
    """Eq. 20: k = d^2 (1 - nu)^3 / (c nu^2)  (m^2); c ~ 150 (Kozeny-Carman)."""
    nu = np.asarray(nu, float)
    return d * d * (1.0 - nu) ** 3 / (c * nu * nu)


def darcy_pressure_gradient(q, nu, d, eta, c=150.0):
    """Eq. 19: Darcy, dp_f/dz = -(eta / k) q (Pa/m), q = (1 - nu)(u_f - v_s) the
    fluid flux relative to the grains (m/s), k Kozeny-Carman."""
    return -eta / kozeny_carman_permeability(nu, d, c) * np.asarray(q, float)


def pf_profile(z, nu, H_s, eps_dot_zz, d, eta, c=150.0):
    """Eq. 23: excess pore pressure (Pa) in a bed deforming at eps_dot_zz (1/s,
    compression positive; < 0 when dilating -> suction), p_f(H_s) = 0:
    p_f(z) = c eta nu^2 (H_s^2 - z^2) eps_dot_zz / (2 d^2 (1 - nu)^3)."""
    z = np.asarray(z, float)
    return c * eta * nu ** 2 * (H_s ** 2 - z ** 2) * eps_dot_zz / (2.0 * d * d * (1.0 - nu) ** 3)


def R_from_pressure(pf0, sigma0):
    """Eq. 26: R = 1 - p_f(0) / sigma_zz(0) (both Pa; dimensionless)."""
    return 1.0 - np.asarray(pf0, float) / np.asarray(sigma0, float)


def R_model(theta_deg, mu_star, a, b, nu0, nu_star):
    """Eq. 28: R = tan(theta) / (mu* + a b (nu_0 - nu*)) (dimensionless)."""
    return np.tan(np.deg2rad(theta_deg)) / (mu_star + a * b * (np.asarray(nu0, float) - nu_star))


def creep_rate_constant(R, H_s, d, eta, theta_deg, rho_s, rho_f, g=9.81, c=150.0):
    """A (1/s) of d nu/dt = -A (1 - nu)^3 (module docstring)."""
    return 2.0 * (np.asarray(R, float) - 1.0) * d * d * (rho_s - rho_f) * g * _cos(theta_deg) / (c * eta * H_s)


def t_c(nu0, R, H_s, d, eta, theta_deg, rho_s, rho_f, g=9.81, c=150.0):
    """Eq. 30: characteristic creep time (s),
    t_c = c eta nu_0 H_s / (2 (R - 1) d^2 (1 - nu_0)^3 (rho_s - rho_f) g cos(theta))."""
    nu0 = np.asarray(nu0, float)
    return (c * eta * nu0 * H_s
            / (2.0 * (np.asarray(R, float) - 1.0) * d * d * (1.0 - nu0) ** 3
               * (rho_s - rho_f) * g * _cos(theta_deg)))


def eps_dot_zz_creep(nu, R, H_s, d, eta, theta_deg, rho_s, rho_f, g=9.81, c=150.0):
    """Normal strain rate (1/s) implied by Eqs. 16, 23, 26 at packing fraction nu:
    -(R - 1) 2 d^2 (1 - nu)^3 (rho_s - rho_f) g cos(theta) / (c eta nu H_s)."""
    nu = np.asarray(nu, float)
    return -creep_rate_constant(R, H_s, d, eta, theta_deg, rho_s, rho_f, g, c) * (1 - nu) ** 3 / nu


def nu_creep(t, nu0, tc):
    """Eq. 31: nu(t) = 1 - (1 - nu_0) / sqrt(1 - 2 nu_0 t / ((1 - nu_0) t_c));
    t, t_c in s. NaN past the finite-time singularity."""
    t = np.asarray(t, float)
    arg = 1.0 - 2.0 * nu0 * t / ((1.0 - nu0) * tc)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(arg > 0, 1.0 - (1.0 - nu0) / np.sqrt(np.where(arg > 0, arg, 1.0)), np.nan)


def nu_creep_linear(t, nu0, tc):
    """Eq. 32: nu(t) = nu_0 (1 - t / t_c)."""
    return nu0 * (1.0 - np.asarray(t, float) / tc)


def eps_zz_creep(t, nu0, tc):
    """Exact eps_zz(t) = ln(nu(t) / nu_0) for the creep law Eq. 31 (dimensionless)."""
    return np.log(nu_creep(t, nu0, tc) / nu0)


def eps_zz_creep_linear(t, tc):
    """Eq. 34: eps_zz = -t / t_c."""
    return -np.asarray(t, float) / tc


def tan_psi_peak(nu0, a, nu_star):
    """Eq. 13: peak dilatancy tan psi+ = a (nu_0 - nu*)."""
    return a * (np.asarray(nu0, float) - nu_star)


def t_trig_over_tc(nu0, a, nu_star, eps_zx_trig):
    """Eq. 35: t_trig / t_c = a (nu_0 - nu*) eps_zx^trig."""
    return a * (np.asarray(nu0, float) - nu_star) * np.asarray(eps_zx_trig, float)


def t_trig_model(nu0, a, nu_star, eps_zx_trig, R, H_s, d, eta, theta_deg, rho_s, rho_f,
                 g=9.81, c=150.0):
    """Eq. 35 times Eq. 30: t_trig (s)."""
    return t_trig_over_tc(nu0, a, nu_star, eps_zx_trig) * t_c(nu0, R, H_s, d, eta, theta_deg,
                                                            rho_s, rho_f, g, c)


def t_trig_scaling(nu0, nu_star, K=1.0):
    """Eq. 36: t_trig = K nu_0^2 (nu_0 - nu*) / (1 - nu_0)^3; K (s) is a fitted
    prefactor (fits.fit_trigger_scaling)."""
    nu0 = np.asarray(nu0, float)
    return K * nu0 ** 2 * (nu0 - nu_star) / (1.0 - nu0) ** 3


def nu_trig_over_nu0(nu0, a, nu_star, eps_zx_trig):
    """Eq. 37 (Eq. 32 at t_trig with Eq. 35): nu_trig / nu_0 = 1 - a (nu_0 - nu*) eps_zx^trig."""
    return 1.0 - t_trig_over_tc(nu0, a, nu_star, eps_zx_trig)


def mu_star_theta(theta_deg, mu_star_r, s, theta_r_deg):
    """Eq. 41: mu*(theta) = mu*(theta_r) + s (tan theta - tan theta_r)."""
    return mu_star_r + s * (np.tan(np.deg2rad(theta_deg)) - np.tan(np.deg2rad(theta_r_deg)))


def R_theta(theta_deg, mu_star_r, s, theta_r_deg, a, b, nu0, nu_star):
    """Eq. 42: R(theta) = tan theta / (mu*(theta) + a b (nu_0 - nu*)), mu*(theta) Eq. 41."""
    return np.tan(np.deg2rad(theta_deg)) / (mu_star_theta(theta_deg, mu_star_r, s, theta_r_deg)
                                            + a * b * (np.asarray(nu0, float) - nu_star))


def R_theta_linear(theta_deg, theta_r_deg):
    """The linear approximation of Fig. 21: <R> = tan theta / tan theta_r (Eq. 42 with s = 0
    and the dilatancy term dropped: mu* stays at its repose value tan theta_r)."""
    return np.tan(np.deg2rad(np.asarray(theta_deg, float))) / np.tan(np.deg2rad(theta_r_deg))


def creep_time_weakening(nu0, nu_end, theta_deg, mu_star, ab, nu_star, H_s, d, eta, rho_s, rho_f,
                         g=9.81, c=150.0):
    """Time (s) for a dense bed to dilate from nu_0 to nu_end (nu* <= nu_end < nu_0) when its
    strength weakens as it dilates: the creep law of the module docstring, d nu/dt =
    -A(R) (1 - nu)^3, with R taken at the current packing, R(nu) = tan(theta) / (mu* + ab (nu -
    nu*)) (Eq. 28 with nu for nu_0: the peak friction of the packing the bed has reached), so the
    suction, and with it the drainage-limited creep, grows as the bed approaches nu*, where its
    dilatancy (Eq. 13) and the creep phase end. With ab = 0 (R constant) it is Eq. 31 inverted.
    ab = a b (dimensionless, per unit of nu). Raises ValueError where R(nu) <= 1 on the way
    (that packing holds the slope without suction: no drainage-limited creep through it)."""
    if not nu_star <= nu_end < nu0 < 1:
        raise ValueError(f"need nu* <= nu_end < nu_0 < 1, got nu* {nu_star}, nu_end {nu_end}, nu_0 {nu0}")
    tan_t = np.tan(np.deg2rad(theta_deg))

    def R(nu):
        return tan_t / (mu_star + ab * (nu - nu_star))

    for nu in (nu_end, nu0):  # R is monotone in nu (its denominator is linear): the ends bound it
        if R(nu) <= 1.0:
            raise ValueError(f"R(nu = {nu:.4f}) = {R(nu):.4f} <= 1: the packing holds theta = {theta_deg} deg "
                             f"without suction")

    def dt_dnu(nu):
        return 1.0 / (creep_rate_constant(R(nu), H_s, d, eta, theta_deg, rho_s, rho_f, g, c) * (1 - nu) ** 3)

    # smooth integrand on a short interval: 64-point Gauss-Legendre is exact to round-off
    x, w = np.polynomial.legendre.leggauss(64)
    h = 0.5 * (nu0 - nu_end)
    return float(h * np.sum(w * dt_dnu(nu_end + h * (x + 1.0))))
