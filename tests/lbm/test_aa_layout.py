"""In-place AA streaming: the populations alternate between two layouts (lattice.hpp). Every
operator that reads or writes them (fields, set_equilibrium, periodic copies incl. edges and
corners, walls, sphere links, pressure face) must give the same physics in both layouts.
The two-grid kernel this replaced gave bitwise the same fields (bench/compare_builds.py)."""
import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DT, DX, params, ROUNDOFF


def test_layout_alternates_and_fields_read_back():
    # equilibrium set in either layout is read back exactly (post-collision convention)
    f = lbmcore.Fluid(params((6, 5, 7), 0.8))
    rng = np.random.default_rng(1)
    v = rng.uniform(-0.02, 0.02, (6, 5, 7, 3)) * DX / DT
    pr = rng.uniform(-1.0, 1.0, (6, 5, 7)) * 1e-3 * 1000 * (DX / DT) ** 2
    for n in range(3):
        assert f.aa_swapped() == (n % 2 == 0)
        f.set_equilibrium(v, pr)
        np.testing.assert_allclose(f.velocity_field(), v, rtol=0, atol=1e-15 * ROUNDOFF * DX / DT)
        # p = c_s^2 (rho - 1): a few ulp of rho = 1 in SI, 1000/3 * 2.2e-16 Pa each
        np.testing.assert_allclose(f.pressure_field(), pr, rtol=0, atol=8 * 1000 / 3 * 2.3e-16 * ROUNDOFF)
        f.step(1)


@pytest.mark.parametrize("nsteps", [1, 2, 5])
def test_uniform_flow_stays_uniform_in_a_periodic_box(nsteps):
    # a uniform diagonal flow in a fully periodic box is an exact steady solution: any wrong
    # periodic copy (edge / corner ghosts, copy order of the layout) breaks uniformity
    f = lbmcore.Fluid(params((5, 4, 6), 0.7))
    u0 = np.array([0.03, -0.02, 0.025]) * DX / DT
    f.set_equilibrium(np.broadcast_to(u0, (5, 4, 6, 3)).copy(), None)
    f.step(nsteps)
    u = f.velocity_field()
    np.testing.assert_allclose(u, np.broadcast_to(u0, u.shape), rtol=0, atol=1e-15 * ROUNDOFF * DX / DT)


@pytest.mark.parametrize("nsteps", [7, 8])
def test_wall_channel_symmetric_in_both_layouts(nsteps):
    # x, y periodic, no-slip z walls, body force along x+y: the profile must be symmetric about
    # the channel centre and equal in x and y, after an odd and an even number of steps
    g = 2e-4 * DX / DT ** 2
    f = lbmcore.Fluid(params((3, 3, 10), 0.9, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.no_slip()},
                             body_accel=[g, g, 0.0]))
    f.step(nsteps)
    u = f.velocity_field()
    assert np.abs(u[..., 0]).max() > 0
    np.testing.assert_allclose(u[..., 0], u[..., 0][:, :, ::-1], rtol=1e-12, atol=1e-15 * ROUNDOFF * DX / DT)
    np.testing.assert_allclose(u[..., 0], u[..., 1], rtol=1e-12, atol=1e-15 * ROUNDOFF * DX / DT)
    np.testing.assert_allclose(u[..., 2], 0.0, atol=1e-15 * ROUNDOFF * DX / DT)  # round-off of sums of O(0.1) populations


def test_sphere_links_same_force_in_both_layouts():
    # a fixed sphere in a uniform stream: the force after the first step (streaming step, the
    # swapped layout) equals the force after one step started in the natural layout
    def force(pre_steps):
        f = lbmcore.Fluid(params((12, 12, 12), 0.8, interpolated_bb=True, average_forces=False))
        f.step(pre_steps)
        u0 = np.array([0.02, 0.01, -0.015]) * DX / DT
        f.set_spheres(np.array([[5.3, 6.1, 6.7]]) * DX, np.array([3.2 * DX]), fixed=np.array([1]))
        f.set_equilibrium(np.broadcast_to(u0, (12, 12, 12, 3)).copy(), None)
        swapped = f.aa_swapped()
        f.step(1)
        return f.forces()[0], swapped, f
    Fa, sa, fa = force(0)
    Fb, sb, fb = force(1)
    assert sa != sb
    assert np.abs(Fa).max() > 0
    np.testing.assert_array_equal(Fa, Fb)
    np.testing.assert_array_equal(fa.velocity_field(), fb.velocity_field())
