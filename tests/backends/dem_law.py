"""The linear spring-dashpot law of docs/physics.md section 2 (per-contact values, no tension) and the
analytic results the DEM-only backend checks compare to. Shared by the YADE script and
the LIGGGHTS inputs of this folder."""
import math

# smoke-profile law (immersed/profiles/run/smoke.yaml), paper grain size and density
KN, GAMMA_N, KT, GAMMA_T, MU = 1.0e4, 0.057, 0.8e4, 0.0, 0.4
D, RHO_S, G = 6.9e-4, 2600.0, 9.81
MASS = RHO_S * math.pi / 6 * D**3


def head_on(m_eff, kn=KN, gamma_n=GAMMA_N):
    """Contact duration [s] and restitution [-] of a head-on collision of the linear
    spring-dashpot with the force clamped at zero (no tension, docs/physics.md section 2):
    delta(t) = v0/w e^{-b t} sin(w t), b = gamma/(2 m), w = sqrt(k/m - b^2), until the
    force k delta + gamma delta' reaches zero at tan(w t_f) = -2 b w / (w0^2 - 2 b^2); the
    grains then part at the constant velocity delta'(t_f) and the overlap closes at
    t_f + delta(t_f)/|delta'(t_f)|. Returns (duration, restitution)."""
    w0sq = kn / m_eff
    b = gamma_n / (2 * m_eff)
    w = math.sqrt(w0sq - b * b)
    tf = math.atan2(2 * b * w, -(w0sq - 2 * b * b)) / w   # w t_f in (pi/2, pi): sin > 0, cos < 0 (b^2 < w0^2/2)
    dl = math.exp(-b * tf) * math.sin(w * tf) / w         # delta / v0
    dv = math.exp(-b * tf) * (math.cos(w * tf) - b / w * math.sin(w * tf))   # delta' / v0 (< 0)
    return tf + dl / abs(dv), abs(dv)


def sliding_stop(v0, mu=MU, g=G):
    """Distance [m] a grain that cannot rotate slides on a flat base under gravity g until
    Coulomb friction mu m g stops it: v0^2 / (2 mu g)."""
    return v0 * v0 / (2 * mu * g)
