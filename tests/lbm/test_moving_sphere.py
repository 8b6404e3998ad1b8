"""Moving spheres: Galilean invariance of the drag and a freely settling sphere."""
import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DT, DX, RHO, fixed_sphere_drag, params


def fluid_mean(f, axis):
    u = f.velocity_field()[..., axis]
    return u[f.solid_field() == 0].mean()


@pytest.mark.parametrize("bfl", [True, False])
def test_galilean_translating_vs_fixed(bfl):
    """Frame A: fixed sphere, fluid driven by g along x -> steady mean fluid velocity U_A.
    Frame B: the same body force, the sphere translating at V = -U_A through fluid that
    starts at rest (so the fluid stays at rest on average). Compare the drag coefficient
    F / (relative velocity) with the relative velocity <u_fluid> - V_sphere."""
    a, L, g = 6, 21, 0.08  # g in m/s2 gives U ~ 0.012 dx/dt (Mach 0.02)
    c0 = L * DX / 2
    p = params((L, L, L), 1.0, interpolated_bb=bfl, body_accel=[g, 0, 0])
    fa = lbmcore.Fluid(p)
    fa.set_spheres(np.array([[c0, c0, c0]]), np.array([a * DX]))
    fa.step(3000)  # 3000 steps: force steady to < 1e-4 (checked in the drag test)
    FA, UA = fa.forces()[0, 0], fluid_mean(fa, 0)
    fb = lbmcore.Fluid(p)
    V = -UA
    x = c0
    Fs, Us = [], []
    for n in range(5000):
        fb.set_spheres(np.array([[x, c0, c0]]), np.array([a * DX]), vel=np.array([[V, 0.0, 0.0]]))
        fb.step(1)
        x += V * DT
        if n >= 3000:  # average over 2000 steps = 24 lattice crossings of the sphere
            Fs.append(fb.forces()[0, 0])
            if n % 50 == 0:
                Us.append(fluid_mean(fb, 0))
    FB, UB = np.mean(Fs), np.mean(Us) - V
    assert abs(np.mean(Us)) < 0.05 * abs(V)  # the fluid is indeed (nearly) at rest
    # target: same drag within 2 % (measured 0.1 % BFL, 0.3 % bounce-back)
    assert abs((FB / UB) / (FA / UA) - 1) < 0.02, (FA, UA, FB, UB)


def test_settling_sphere_terminal_velocity():
    """A sphere (rho_s = 2.6 rho_f) settles under gravity along -z in a periodic box; its
    motion is integrated here from the returned hydrodynamic force (explicit Euler, one
    LBM step). The fluid carries the opposite uniform force so the total momentum stays
    zero (no net acceleration of the periodic suspension). At terminal velocity the
    relative velocity V_s - <u_fluid> must equal W / R, R = F/U_f from the fixed-sphere
    drag test at the same a, L (U_f = mean velocity over the fluid nodes)."""
    a, L = 6, 21
    ref = fixed_sphere_drag(a, L, True, axis=2)
    R = ref["R"]  # N / (m/s)
    rho_s = 2.6 * RHO
    V_s = 4.0 / 3.0 * np.pi * (a * DX) ** 3
    m_s = rho_s * V_s
    W = 7e-4  # N, buoyant weight -> relative velocity ~0.013 m/s (Mach 0.02)
    g = W / ((rho_s - RHO) * V_s)
    # counter force on the fluid: W spread over the fluid mass
    p = params((L, L, L), 1.0, interpolated_bb=True)
    f = lbmcore.Fluid(p)
    c0 = L * DX / 2
    z, v = c0, 0.0
    f.set_spheres(np.array([[c0, c0, z]]), np.array([a * DX]), vel=np.array([[0, 0, v]]))
    m_f = f.total_mass()  # mass on the fluid nodes [kg]
    f.set_body_accel(0.0, 0.0, W / m_f)
    rel = []
    for n in range(4000):
        f.set_spheres(np.array([[c0, c0, z]]), np.array([a * DX]), vel=np.array([[0, 0, v]]))
        f.step(1)
        Fz = f.forces()[0, 2]
        v += DT * (Fz - W) / m_s
        z += DT * v
        if n >= 3000 and n % 50 == 0:
            rel.append(v - fluid_mean(f, 2))
    U_rel = np.mean(rel)
    expected = -W / R
    assert f.max_mach_seen() < 0.1
    # target: within 3 %
    assert abs(U_rel / expected - 1) < 0.03, (U_rel, expected)


def test_average_forces_is_the_two_step_mean():
    """forces()/torques() with average_forces (the default) are the mean of the instantaneous
    momentum exchange of the last two steps, which two runs from the same state show exactly."""
    rng = np.random.default_rng(3)
    pos = np.array([[6.0, 7.0, 8.0], [13.5, 8.0, 8.5]]) * DX
    r = np.array([3.3, 2.7]) * DX
    vel = rng.normal(0, 0.01, (2, 3)) * DX / DT
    om = rng.normal(0, 0.01, (2, 3)) / DT
    runs = {}
    for avg in (False, True):
        f = lbmcore.Fluid(params((20, 16, 16), 0.8, interpolated_bb=True, average_forces=avg,
                                 body_accel=[0.3, 0.0, -0.2]))
        F, T = [], []
        for n in range(6):
            f.set_spheres(pos + n * vel * DT, r, vel=vel, omega=om)
            f.step(1)
            F.append(f.forces().copy())
            T.append(f.torques().copy())
        runs[avg] = (np.array(F), np.array(T))
    (F0, T0), (F1, T1) = runs[False], runs[True]
    np.testing.assert_array_equal(F1[0], F0[0])  # first step: nothing to average with
    np.testing.assert_allclose(F1[1:], 0.5 * (F0[1:] + F0[:-1]), rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(T1[1:], 0.5 * (T0[1:] + T0[:-1]), rtol=1e-12, atol=1e-21)
    assert np.abs(F0[1:] - F0[:-1]).max() > 1e-3 * np.abs(F0).max()  # the test is not trivial
