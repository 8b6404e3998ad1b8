"""The LBM core's validation cases (used by tests/lbm, the validation figure S3 and
bench/drag_table.py): SI parameters built from lattice quantities, the force-driven
channel, the Taylor-Green decay, the fixed-sphere drag in a periodic array and its
Sangani-Acrivos reference.

We use dx = 1 mm, dt = 1 ms, rho = 1000 kg/m3, so the lattice speed dx/dt is 1 m/s and
lattice and SI numbers are easy to compare; everything passed to lbmcore is SI.
"""
import numpy as np

import lbmcore

DX = 1e-3
DT = 1e-3
RHO = 1000.0
# Scale of the round-off tolerances (the tests that check an exact result "to round-off"):
# 1 for the default double storage; 1e6 for a build with LBM_SINGLE=ON, whose populations are
# stored as float (f - w_q: 7 significant digits of the deviation from rest, ~1e-9 of the
# lattice speed at Mach ~0.05 against ~1e-15 in double). The measured errors of the single
# build are in plugins/lbm/README.md ("Single precision").
SINGLE = lbmcore.population_storage != "double"
ROUNDOFF = 1e6 if SINGLE else 1.0


def eta_for_tau(tau, dx=DX, dt=DT, rho=RHO):
    """Dynamic viscosity [Pa s] giving relaxation time tau (inverse of the paper's Eq. A19)."""
    return (tau - 0.5) / 3.0 * rho * dx * dx / dt


def poiseuille_channel(nz, tau, collision, g_lat=1e-5):
    """Steady force-driven channel between two no-slip walls at z = 0 and z = nz dx (half-way
    bounce-back), 2 x 2 x nz periodic in x, y. Returns z (m), the velocity field (2, 2, nz, 3)
    (m/s) and the exact parabola u_x = g z (H - z) / (2 nu) (m/s)."""
    g = g_lat * DX / DT ** 2 * (16.0 / nz) ** 2  # same centre-line Mach at every resolution
    p = params((2, 2, nz), tau, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.no_slip()},
               collision=collision, body_accel=[g, 0.0, 0.0])
    f = lbmcore.Fluid(p)
    # ~ 20 viscous times H^2/nu: the slowest mode decays as exp(-pi^2 nu t / H^2),
    # exp(-20 pi^2) ~ 1e-86, far below round-off
    f.step(int(20 * nz * nz / ((tau - 0.5) / 3)))
    nu = p.eta / RHO
    z = (np.arange(nz) + 0.5) * DX
    return z, f.velocity_field(), g / (2 * nu) * z * (nz * DX - z)


def tgv_rate_error(N, tau, collision, u0_lat=0.04):
    """Relative error of the decay rate of u = U sin(kx) cos(ky), v = -U cos(kx) sin(ky)
    (exact: amplitude ~ exp(-2 nu k^2 t)) on an N x N x 1 periodic lattice.
    The amplitude is the projection of u_x on sin(kx)cos(ky), which filters the acoustic
    waves of the equilibrium start; log A is fitted over the last 3/4 of one e-folding time.
    Diffusive scaling: tau fixed and U ~ 1/N, so compressibility errors also fall as N^-2."""
    U = u0_lat * 16.0 / N * DX / DT
    p = params((N, N, 1), tau, collision=collision)
    f = lbmcore.Fluid(p)
    k = 2 * np.pi / (N * DX)
    x = (np.arange(N) + 0.5) * DX
    X, Y = np.meshgrid(x, x, indexing="ij")
    mode = np.sin(k * X) * np.cos(k * Y)
    vel = np.zeros((N, N, 1, 3))
    vel[..., 0, 0] = U * mode
    vel[..., 0, 1] = -U * np.cos(k * X) * np.sin(k * Y)
    pres = -p.rho * U ** 2 / 4 * (np.cos(2 * k * X) + np.cos(2 * k * Y))
    f.set_equilibrium(velocity=vel, pressure=pres[..., None])
    rate = 2 * (p.eta / p.rho) * k * k
    nsteps = int(round(1.0 / rate / DT))
    ts, amp = [], []
    for _ in range(40):
        f.step(max(1, nsteps // 40))
        ts.append(f.time)
        amp.append(np.sum(f.velocity_field()[..., 0, 0] * mode) / np.sum(mode * mode))
    slope = np.polyfit(np.array(ts[10:]), np.log(np.array(amp[10:])), 1)[0]
    return -slope / rate - 1.0


def params(shape, tau=1.0, faces=None, **kw):
    p = lbmcore.FluidParams(nx=shape[0], ny=shape[1], nz=shape[2], dx=DX, dt=DT, rho=RHO,
                            eta=eta_for_tau(tau), quiet=True)
    if faces:
        F = p.faces
        for i, fc in faces.items():
            F[i] = fc
        p.faces = F
    for k, v in kw.items():
        setattr(p, k, v)
    return p


def K_sangani_acrivos(c):
    """Dimensionless drag K = F/(6 pi eta a U) of a simple cubic array of spheres at solid
    fraction c (Hasimoto 1959; Sangani & Acrivos 1982, Int. J. Multiphase Flow 8:343, their
    series for the SC array, truncated after chi^10, chi = c^(1/3)). U is the superficial
    (cell-averaged) fluid velocity relative to the spheres and F the total force per sphere
    in pressure-driven flow (F = -grad<p> x cell volume). Spot checks against Zick & Homsy
    (1982): c = 0.027 -> 2.008, c = 0.064 -> 2.810, c = 0.125 -> 4.292."""
    x = c ** (1.0 / 3.0)
    return 1.0 / (1.0 - 1.7601 * x + c - 1.5593 * c ** 2 + 3.9799 * c ** (8.0 / 3.0)
                  - 3.0734 * c ** (10.0 / 3.0))


def run_to_steady(f, get, chunk=100, rtol=1e-6, max_steps=40000):
    """Step until the scalar get(f) changes by less than rtol (relative) over `chunk` steps."""
    old = None
    while f.time_step_count() < max_steps:
        f.step(chunk)
        v = get(f)
        if old is not None and abs(v - old) <= rtol * abs(v):
            return v
        old = v
    raise AssertionError(f"not steady after {max_steps} steps (last {v}, previous {old})")


def fixed_sphere_drag(a, L, bfl, tau=1.0, g=1e-3, axis=0, rtol=1e-6):
    """Steady drag on one fixed sphere of radius a*dx in a periodic L^3 box driven by a body
    acceleration g [m/s2] along `axis`. Returns a dict with
      K      = F_SA / (6 pi eta a U_s)   compared with the Sangani-Acrivos series,
      F      = measured hydrodynamic force on the sphere [N] (equals rho g V_fluid),
      F_SA   = F * N_total / N_fluid = rho g V_cell: the force in the equivalent
               pressure-driven problem (adds the mean-pressure-gradient 'buoyancy' on
               the solid volume, which a body force on the fluid does not produce),
      U_s    = superficial velocity: sum of u over fluid nodes / all nodes,
      U_f    = mean velocity over fluid nodes (intrinsic),
      R      = F / U_f (the drag coefficient used by the settling test)."""
    acc = [0.0, 0.0, 0.0]
    acc[axis] = g
    p = params((L, L, L), tau, interpolated_bb=bfl, body_accel=acc)
    f = lbmcore.Fluid(p)
    c0 = L * DX / 2
    f.set_spheres(np.array([[c0, c0, c0]]), np.array([a * DX]), fixed=np.array([1]))
    F = run_to_steady(f, lambda f: f.forces()[0, axis], rtol=rtol)
    u = f.velocity_field()[..., axis]
    solid = f.solid_field()
    n_fluid = int((solid == 0).sum())
    U_s = u.sum() / L ** 3
    U_f = u[solid == 0].mean()
    F_SA = F * L ** 3 / n_fluid
    eta = p.eta
    c = 4.0 / 3.0 * np.pi * a ** 3 / L ** 3
    K = F_SA / (6 * np.pi * eta * a * DX * U_s)
    return dict(a=a, L=L, c=c, bfl=bfl, K=K, K_SA=K_sangani_acrivos(c), err=K / K_sangani_acrivos(c) - 1,
                F=F, F_body=RHO * g * n_fluid * DX ** 3, U_s=U_s, U_f=U_f, R=F / U_f,
                steps=f.time_step_count(), eta=eta)
