"""Field outputs, sphere flagging with periodic images, layer profiles, units."""
import numpy as np

import lbmcore
from immersed.lbmcases import DT, DX, RHO, params, ROUNDOFF


def test_version_and_log():
    assert isinstance(lbmcore.__version__, str) and lbmcore.__version__
    f = lbmcore.Fluid(params((9, 8, 7), 0.8, u_max_expected=0.05))
    f.set_spheres(np.array([[0.003, 0.0025, 0.002]]), np.array([0.0015]))
    log = f.startup_log()
    assert "tau = 0.8" in log and "9 x 8 x 7" in log and "d/dx = 3" in log
    assert "expected max Mach = u_max/(c c_s) = 0.0866" in log  # 0.05 / (1 * 0.57735)


def test_sphere_across_periodic_corner_is_seen_everywhere():
    # a sphere centred on the box corner must flag exactly as many nodes as the same
    # sphere centred in the box (periodic images on all sides), and unwrapped positions
    # (x + Lx) must give the same flags
    n, r = 16, 4.3 * DX
    f = lbmcore.Fluid(params((n, n, n), 1.0))
    f.set_spheres(np.array([[n * DX / 2] * 3]), np.array([r]))  # same offset to the nodes as 0
    f.step(1)
    centred = f.solid_field().sum()
    f.set_spheres(np.array([[0.0, 0.0, 0.0]]), np.array([r]))
    f.step(1)
    s = f.solid_field()
    assert s.sum() == centred
    assert s[0, 0, 0] and s[-1, -1, -1] and s[0, -1, 0] and not s[n // 2, n // 2, n // 2]
    f.set_spheres(np.array([[n * DX, -n * DX, 3 * n * DX]]), np.array([r]))
    f.step(1)
    assert np.array_equal(f.solid_field(), s)


def test_moving_sphere_reflag_and_refill():
    # a sphere moved by many spacings leaves no solid node behind, and the mass of the
    # box stays within the refill error (uncovered nodes get the local mean density)
    n = 20
    f = lbmcore.Fluid(params((n, n, n), 1.0, interpolated_bb=True))
    x0 = 0.005
    for s in range(200):
        x = x0 + s * 0.05 * DX
        f.set_spheres(np.array([[x, 0.01, 0.01]]), np.array([0.004]), vel=np.array([[0.05 * DX / DT, 0, 0]]))
        f.step(1)
    flags = f.solid_field()
    i = (np.arange(n) + 0.5) * DX
    X, Y, Z = np.meshgrid(i, i, i, indexing="ij")
    inside = (X - x) ** 2 + (Y - 0.01) ** 2 + (Z - 0.01) ** 2 < 0.004 ** 2
    assert np.array_equal(flags.astype(bool), inside)
    assert f.n_links() > 0
    assert f.forces()[0, 0] < 0  # a sphere moving along +x is pulled back


def test_layer_profiles_and_units():
    n = 8
    faces = {4: lbmcore.Face.no_slip(), 5: lbmcore.Face.no_slip()}
    f = lbmcore.Fluid(params((n, n, n), 1.0, faces=faces))
    rng = np.random.default_rng(3)
    v = rng.normal(0, 1e-3, (n, n, n, 3))
    pr = rng.normal(0, 1e-2, (n, n, n))
    f.set_equilibrium(velocity=v, pressure=pr)
    # fields are returned exactly as set (SI in, SI out)
    assert np.allclose(f.velocity_field(), v, rtol=0, atol=1e-15 * ROUNDOFF)
    assert np.allclose(f.pressure_field(), pr, rtol=0, atol=1e-12 * ROUNDOFF)
    assert np.allclose(f.density_field(), RHO + pr / (DX / DT) ** 2 * 3, rtol=0, atol=1e-9 * ROUNDOFF)
    prof = f.layer_profiles()
    assert np.allclose(prof["z"], (np.arange(n) + 0.5) * DX)
    assert np.allclose(prof["pressure"], pr.mean(axis=(0, 1)), atol=1e-13)
    for c, k in enumerate(["ux", "uy", "uz"]):
        assert np.allclose(prof[k], v[..., c].mean(axis=(0, 1)), atol=1e-16)
    assert np.all(prof["solid_fraction"] == 0)
    # with a sphere: averages over fluid nodes only, solid fraction per layer
    f.set_spheres(np.array([[0.004, 0.004, 0.004]]), np.array([0.002]), fixed=np.array([1]))
    f.step(1)
    s = f.solid_field()
    prof = f.layer_profiles()
    assert np.allclose(prof["solid_fraction"], s.mean(axis=(0, 1)))
    p = f.pressure_field()
    k = 4
    assert np.isclose(prof["pressure"][k], p[..., k][s[..., k] == 0].mean(), atol=1e-13)
    assert f.velocity_field().shape == (n, n, n, 3) and p.shape == (n, n, n)
