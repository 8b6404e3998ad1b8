"""Poiseuille (body-force driven), Couette (moving wall) and pressure-face channel flows."""
import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DT, DX, RHO, params, poiseuille_channel, ROUNDOFF, SINGLE


def poiseuille_error(tau, nz, collision, g_lat=1e-5):
    """Max |u - u_exact| / max(u_exact) of the steady force-driven channel
    (lbmcases.poiseuille_channel, also Fig. S3's)."""
    _, u, exact = poiseuille_channel(nz, tau, collision, g_lat)
    # no transverse flow beyond round-off
    assert np.max(np.abs(u[..., 1:])) < 1e-11 * ROUNDOFF * np.max(np.abs(u[..., 0]))
    return np.max(np.abs(u[0, 0, :, 0] - exact)) / exact.max()


@pytest.mark.parametrize("tau", [0.55, 0.8, 1.0, 2.0, 3.5])
def test_poiseuille_trt_exact(tau):
    # TRT with Lambda = 3/16 and half-way bounce-back reproduces the parabola exactly for any
    # tau (Ginzburg); only round-off is left: ~1e-13 measured, 1e-11 allows the accumulation
    # over ~1e5 steps while a real discretisation error (1e-3 for BGK here) would fail.
    # Single-precision storage: the float round-off of ~(20 nz^2 / nu) steps accumulates:
    # measured 2.5e-5 (tau 0.55, 3e5 steps) .. 1.7e-7 (tau 3.5); 1e-4 still fails BGK's 1e-3.
    err = poiseuille_error(tau, 16, lbmcore.Collision.TRT)
    assert err < (1e-4 if SINGLE else 1e-11), err


def test_poiseuille_bgk_second_order():
    # BGK + bounce-back: the wall location depends on tau, error ~ (tau-dependent) / nz^2.
    errs = [poiseuille_error(1.5, nz, lbmcore.Collision.BGK) for nz in (8, 16, 32)]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    # second order: the observed order must be 2 within 0.15 (measured 2.00 and 2.00)
    assert np.all(np.abs(orders - 2.0) < 0.15), (errs, orders)
    # and the error is a real (non round-off) error at this tau, so the test can fail
    assert errs[0] > 1e-3


@pytest.mark.parametrize("collision", [lbmcore.Collision.TRT, lbmcore.Collision.BGK])
@pytest.mark.parametrize("tau", [0.7, 1.7])
def test_couette_exact(collision, tau):
    U = 0.01  # m/s = 0.01 lattice (Mach 0.017)
    nz = 16
    p = params((2, 2, nz), tau, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.moving_wall(U, 0.0, 0.0)},
               collision=collision)
    f = lbmcore.Fluid(p)
    f.step(int(40 * nz * nz / ((tau - 0.5) / 3)))  # 40 viscous times: transient ~exp(-400)
    z = (np.arange(nz) + 0.5) / nz
    u = f.velocity_field()[0, 0, :, 0]
    # linear profile is exact for bounce-back with the moving-wall term: round-off only
    # (measured <= 2e-11 relative at tau = 0.7 after 1e5 steps)
    assert np.max(np.abs(u - U * z)) / U < 1e-9 * ROUNDOFF


def test_pressure_face_zero_tangential_velocity():
    # moving bottom wall (z = 0), constant-pressure top face: the pressure face imposes
    # u_t = 0 at the centre of the last node layer z_top = (nz - 1/2) dx, so the steady
    # profile is u = U (1 - z/z_top) exactly, and the excess pressure is 0 everywhere.
    U, nz = 0.01, 16
    p = params((2, 2, nz), 1.0, faces={4: lbmcore.Face.moving_wall(U, 0, 0), 5: lbmcore.Face.pressure_outlet(0.0)})
    f = lbmcore.Fluid(p)
    f.step(8000)  # 48 viscous times
    z = np.arange(nz) + 0.5
    u = f.velocity_field()[0, 0, :, 0]
    assert np.max(np.abs(u - U * (1 - z / (nz - 0.5)))) / U < 1e-9 * ROUNDOFF  # round-off (measured 4e-14)
    assert np.max(np.abs(f.pressure_field())) < 1e-9 * ROUNDOFF  # Pa; round-off of p ~ 1e-13 Pa
    assert abs(u[-1]) < 1e-15


def test_pressure_face_hydrostatic():
    # gravity along -z in a column with a no-slip bottom and an open top at excess p = 0:
    # p(z) = rho g (z_top - z), z_top = (nz - 1/2) dx (where the pressure is imposed)
    g, nz = 1.0, 16
    p = params((3, 3, nz), 1.0, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.pressure_outlet(0.0)},
               body_accel=[0, 0, -g])
    f = lbmcore.Fluid(p)
    f.step(20000)
    z = np.arange(nz) + 0.5
    pz = f.pressure_field()[1, 1, :]
    # with the force density rho(z) g and the LBM equation of state p = cs^2 (rho - rho0),
    # dp/dz = -rho g gives rho = rho0 exp(g (z_top - z)/cs^2) (lattice units); the density
    # varies by 4.6 % over this column, so the linear law would be 2 % off: compare with
    # the exponential. Measured deviation 7.7e-7 relative; 1e-5 leaves room for round-off
    # while a wrong pressure location (half a spacing = 3 % of the bottom pressure) fails.
    gl, cs2 = g * DT ** 2 / DX, 1.0 / 3.0
    exact = cs2 * (np.exp(gl * (nz - 0.5 - z) / cs2) - 1.0) * RHO * DX ** 2 / DT ** 2
    assert np.max(np.abs(pz - exact)) < 1e-5 * exact.max(), (pz, exact)
    # at rest. The start (gravity switched on in a uniform fluid) excites the exact
    # staggered invariant of D3Q19 on a lattice with even nz (j_z alternating in space
    # and time, undamped by any collision or bounce-back; ~1.6e-5 m/s here). It cancels in
    # the mean of two consecutive steps, which must be at rest to 1e-9 m/s.
    u1 = f.velocity_field()
    f.step(1)
    u2 = f.velocity_field()
    assert np.max(np.abs(u1 + u2)) / 2 < 1e-9 * ROUNDOFF, np.max(np.abs(u1 + u2)) / 2


def test_pressure_face_lets_fluid_leave():
    # start at a smooth excess pressure p0 cos(pi z / (2 z_top)) in a closed-bottom column;
    # the open top lets the excess mass out until p = 0 everywhere and the mass equals rho V
    nx, nz = 4, 16
    p = params((nx, nx, nz), 1.0, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.pressure_outlet(0.0)})
    f = lbmcore.Fluid(p)
    z = np.arange(nz) + 0.5
    p0 = 0.05  # Pa (5e-5 in lattice units)
    pr = np.broadcast_to(p0 * np.cos(np.pi * z / (2 * (nz - 0.5))), (nx, nx, nz)).copy()
    f.set_equilibrium(pressure=pr)
    m0 = f.total_mass()
    f.step(20000)
    V = nx * nx * nz * DX ** 3
    assert m0 > RHO * V * (1 + 1e-6)
    # relative mass excess goes from 3e-5 to round-off
    assert abs(f.total_mass() - RHO * V) < 1e-10 * RHO * V
    assert np.max(np.abs(f.pressure_field())) < 1e-8
