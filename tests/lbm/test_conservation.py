"""Mass conservation in a closed box and momentum = force x time in a periodic box."""
import numpy as np

import lbmcore
from immersed.lbmcases import DT, DX, RHO, params, ROUNDOFF


def test_mass_conserved_closed_box():
    # all six faces are walls (one of them moving), a body force drives a circulation and a
    # fixed sphere sits inside (half-way bounce-back): every link conserves mass exactly,
    # so over 1e4 steps only round-off may change the mass.
    n = 12
    faces = {i: lbmcore.Face.no_slip() for i in range(6)}
    faces[5] = lbmcore.Face.moving_wall(0.01, 0.005, 0.0)
    p = params((n, n, n), 0.9, faces=faces, body_accel=[0.02, 0.0, 0.01])
    f = lbmcore.Fluid(p)
    f.set_spheres(np.array([[0.004, 0.006, 0.005]]), np.array([0.0025]), fixed=np.array([1]))
    f.step(1)
    m0 = f.total_mass()
    f.step(10000)
    assert f.max_mach_seen() > 1e-3  # the fluid did move
    # round-off: ~1e4 steps x 1e-16 per operation, summed over the box -> 1e-12 relative
    assert abs(f.total_mass() - m0) < 1e-12 * ROUNDOFF * m0, (f.total_mass() - m0) / m0


def test_momentum_equals_force_times_time():
    # periodic box, uniform body acceleration g: total momentum grows as M g t exactly
    n = 10
    g = np.array([0.01, -0.02, 0.005])  # m/s2
    p = params((n, n, n), 0.8, body_accel=list(g))
    f = lbmcore.Fluid(p)
    rng = np.random.default_rng(1)
    f.set_equilibrium(velocity=rng.normal(0, 1e-3, (n, n, n, 3)))
    P0 = np.array(f.total_momentum())
    M = f.total_mass()
    nsteps = 2000
    f.step(nsteps)
    P = np.array(f.total_momentum())
    expected = P0 + M * g * nsteps * DT
    # round-off only (Guo forcing adds exactly F per step to sum_q f c_q)
    assert np.allclose(P, expected, rtol=1e-10 * ROUNDOFF, atol=1e-12 * ROUNDOFF * np.abs(expected).max()), (P, expected)
    assert abs(M - RHO * n ** 3 * DX ** 3) < 1e-12 * M  # and mass is unchanged


def _closed_box_with_sphere(interpolated):
    """A closed box (no-slip on every face) with one sphere (a = 4.6 dx, half-way or BFL
    bounce-back) given u = 0.02 dx/dt along x, after the first step (whose flagging removes the
    sphere's volume from the fluid): (fluid, position, radius, velocity)."""
    W = lbmcore.Face.no_slip()
    f = lbmcore.Fluid(params((30, 30, 30), 0.8, faces={i: W for i in range(6)}, interpolated_bb=interpolated))
    pos = np.array([[10.3, 15.1, 15.2]]) * DX
    r = np.array([4.6 * DX])
    vel = np.array([[0.02, 0.0, 0.0]]) * DX / DT
    f.set_spheres(pos, r, vel=vel)
    f.step(1)
    return f, pos, r, vel


def _moving_sphere_mass_drift(move, steps=400, interpolated=False):
    """Relative change of the conserved fluid mass of _closed_box_with_sphere over `steps` steps,
    the sphere displaced or not."""
    f, pos, r, vel = _closed_box_with_sphere(interpolated)
    m0 = f.total_mass() - f.bfl_pending_mass()
    for _ in range(steps):
        if move:
            pos = pos + vel * DT
        f.set_spheres(pos, r, vel=vel)
        f.step(1)
    return (f.total_mass() - f.bfl_pending_mass() - m0) / m0


def test_mass_with_wall_velocity_only():
    # the moving-wall term of bounce-back alone (sphere given a velocity, not displaced) keeps
    # the mass to round-off (measured 7e-12 after 400 steps)
    assert abs(_moving_sphere_mass_drift(False)) < 1e-9 * ROUNDOFF


def test_mass_with_moving_sphere():
    # cover + refill keep the mass (refill.hpp balance_footprint_mass): measured 7e-12 after 400
    # steps (1.16e-4, growing linearly, before the balance: the covered nodes ahead hold
    # compressed fluid, rho ~ 1.02, the refilled ones behind get the local mean, ~0.99)
    assert abs(_moving_sphere_mass_drift(True)) < 1e-9 * ROUNDOFF


def test_mass_with_bfl_sphere():
    # BFL's interpolated populations are not mass neutral by themselves: before the per-sphere
    # balance (bfl_mass_balance.hpp) this box lost 1.7e-5 of its mass in 400 steps, growing
    # linearly, moving sphere or not. The balance takes out next step what a step put in, so the
    # mass less the one step's excess still pending is conserved to round-off (measured 3.0e-14 /
    # 2.8e-14 with / without displacement); the round-off bound as for half-way above.
    for move in (False, True):
        assert abs(_moving_sphere_mass_drift(move, interpolated=True)) < 1e-9 * ROUNDOFF, move


def test_bfl_pending_mass_stays_one_step():
    # the mass in the fluid itself differs from the conserved sum only by the pending excess of
    # one step, which does not grow: measured 1.1e-6 of the box in the first two steps (the
    # impulsive start of the wall velocity), then 2e-8 .. 1.8e-7, 6.6e-8 at step 400; the mass
    # itself changes by the same (without the balance: -1.7e-5 at step 400, growing linearly)
    f, pos, r, vel = _closed_box_with_sphere(True)
    m0 = f.total_mass()
    pend = []
    for n in range(400):
        pos = pos + vel * DT
        f.set_spheres(pos, r, vel=vel)
        f.step(1)
        pend.append(f.bfl_pending_mass() / m0)
    pend = np.abs(pend)
    assert pend.max() > 1e-7  # BFL did put mass in (the balance has work to do)
    assert pend[50:].max() < 5e-7, pend[50:].max()  # afterwards one step's excess, small
    assert abs(f.total_mass() - m0) / m0 < 3e-6  # 1.7e-5 without the balance
