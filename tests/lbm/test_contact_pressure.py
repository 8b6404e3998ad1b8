"""Spheres in contact feel no force from the reference pressure.

Fluid at rest at the reference density (excess pressure 0 everywhere) exerts no net force
on any body, whatever the bodies touch. On the lattice, where two spheres overlap or a
sphere touches a wall, part of each surface has no links (hidden by the other solid);
the momentum exchange must therefore not include the reference pressure p0 = rho0 c_s^2,
or p0 pushes each sphere away from what it touches through the hidden patch (found on a
real bed: the vertical hydrodynamic force on 328 resting grains was -3.5x their buoyant
weight, so a loose bed could not fail). At rest f = w_q rho0 exactly, so the force must be
zero to round-off: tolerance 1e-12 of the reference-pressure force on a sphere's
cross-section, p0 pi a^2 (the size of the error without the correction: ~0.1-1).
"""
import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DX, RHO, params


@pytest.mark.parametrize("bfl", [True, False])
def test_touching_spheres_and_wall_contact_feel_no_reference_pressure(bfl):
    a, L = 5.3, 24
    faces = {4: lbmcore.Face.no_slip(), 5: lbmcore.Face.no_slip()}
    p = params((L, L, L), 0.8, faces=faces, interpolated_bb=bfl)
    f = lbmcore.Fluid(p)
    # sphere 0 rests on the bottom wall (overlapping it by 0.4 dx), sphere 1 rests on
    # sphere 0 (overlap 0.5 dx, inclined), sphere 2 is isolated
    c0 = np.array([8.0, 8.0, a - 0.4]) * DX
    n = np.array([0.3, 0.2, 1.0]) / np.linalg.norm([0.3, 0.2, 1.0])
    c1 = c0 + (2 * a - 0.5) * DX * n
    c2 = np.array([18.0, 17.0, 14.0]) * DX
    f.set_spheres(np.array([c0, c1, c2]), np.array([a, a, a]) * DX)
    f.step(20)
    F = f.forces()
    p0 = RHO * (DX / p.dt) ** 2 / 3.0
    scale = p0 * np.pi * (a * DX) ** 2
    assert np.abs(F).max() < 1e-12 * scale, (F / scale)
    assert np.abs(f.torques()).max() < 1e-12 * scale * a * DX
