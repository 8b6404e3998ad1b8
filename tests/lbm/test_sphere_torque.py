"""Torque on a sphere spinning in quiescent fluid vs 8 pi eta a^3 Omega.

Periodic correction (derived in plugins/lbm/README.md): in a periodic cubic box the mean
vorticity must vanish, which adds a uniform counter-rotation Omega_b = -T/(6 eta V_cell)
seen by the sphere; the cubic lattice sum of the image rotlets' gradients vanishes by
symmetry. Hence T = 8 pi eta a^3 Omega / (1 - c), c = (4/3) pi a^3 / L^3, with the next
corrections of higher order in c. The torque on the sphere opposes the rotation."""
import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DT, DX, params, run_to_steady, ROUNDOFF


def spin_torque_error(a, L, bfl, tau=1.0):
    p = params((L, L, L), tau, interpolated_bb=bfl)
    f = lbmcore.Fluid(p)
    c0 = L * DX / 2
    Om = 0.005 / a / DT  # surface speed 0.005 dx/dt (Mach 0.009)
    f.set_spheres(np.array([[c0, c0, c0]]), np.array([a * DX]), omega=np.array([[0.0, 0.0, Om]]))
    T = run_to_steady(f, lambda f: f.torques()[0, 2])
    c = 4.0 / 3.0 * np.pi * a ** 3 / L ** 3
    T_th = -8 * np.pi * p.eta * (a * DX) ** 3 * Om / (1 - c)
    # no net force and no torque about the other axes (symmetry), relative to T/a
    scale = abs(T) / (a * DX)
    assert np.max(np.abs(f.forces()[0])) < 1e-9 * ROUNDOFF * scale
    assert np.max(np.abs(f.torques()[0, :2])) < 1e-9 * ROUNDOFF * abs(T)
    return T / T_th - 1


@pytest.mark.parametrize("a,L,bfl,tol", [
    # BFL: measured -2.1 % (a=4) and -1.3 % (a=6); 3 % as for the drag
    (4, 24, True, 0.03),
    (6, 36, True, 0.03),
    # staircase sphere: measured +5.0 % (a=4), +2.9 % (a=6); allow 5 % at a = 6
    (6, 36, False, 0.05),
])
def test_spinning_sphere_torque(a, L, bfl, tol):
    err = spin_torque_error(a, L, bfl)
    assert abs(err) < tol, err


def test_periodic_correction_is_needed():
    # the same sphere in two box sizes: with the 1/(1-c) correction the two errors agree
    # to 0.2 % (measured 0.02 %), without it they would differ by c1 - c2 = 1.1 %
    e1 = spin_torque_error(4, 24, True)
    e2 = spin_torque_error(4, 32, True)
    assert abs(e1 - e2) < 0.002, (e1, e2)


@pytest.mark.slow
def test_spinning_sphere_torque_a8():
    assert abs(spin_torque_error(8, 48, True)) < 0.02  # BFL converges: 2 % at a = 8
