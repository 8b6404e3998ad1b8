"""Per-node sphere links (FluidParams.links_per_node / LBM_PER_NODE_LINKS=1): half-way bounce-back
node by node inside the bulk kernel's sweep on the rows being updated, solid nodes not updated
(plugins/lbm/include/lbm/per_node_links.hpp).

Against the separate half-way pass (the reference, links_per_node=False) on the same cases:
moving and rotating spheres crossing the periodic faces, re-flagged every step (refill,
footprint mass balance), one reaching into the top layer (a constant-pressure face: that layer
takes its links before the face) or a moving-wall top, body force, radius_shift 0.03. Also: the
momentum balance of fluid and spheres in a closed periodic box, determinism for a fixed thread
count, and that the environment variable and BFL fall back as documented. The physics of the
path (Galilean invariance, drag, torque, conservation) is the rest of tests/lbm run with
LBM_PER_NODE_LINKS=1.
"""
import os

import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DT, DX, ROUNDOFF, params


def _fluid(per_node, top="pressure", shape=(30, 26, 40), tau=0.8, **kw):
    faces = {4: lbmcore.Face.no_slip(),
             5: lbmcore.Face.pressure_outlet(0.0) if top == "pressure" else lbmcore.Face.moving_wall(0.01 * DX / DT, 0, 0)}
    if top == "periodic":
        faces = None
    kw.setdefault("body_accel", [2e-5 * DX / DT ** 2, 0.0, -1e-5 * DX / DT ** 2])
    old = os.environ.pop("LBM_PER_NODE_LINKS", None)  # the field decides here
    try:
        f = lbmcore.Fluid(params(shape, tau, faces=faces, links_per_node=per_node, **kw))
    finally:
        if old is not None:
            os.environ["LBM_PER_NODE_LINKS"] = old
    return f


POS = np.array([[0.5, 10.0, 15.6], [20.0, 25.5, 31.0], [14.0, 13.0, 8.0], [6.0, 6.0, 24.0], [25.0, 18.0, 36.6]])
R = np.array([3.6, 4.2, 5.1, 3.0, 3.2])  # sphere 4 reaches into the top layer (z = 39.5)
VEL = np.array([[0.03, -0.004, 0.0], [0.0, 0.02, 0.003], [-0.015, 0.0, 0.002], [0.0, 0.0, 0.01], [0.01, 0.0, 0.0]])
OM = np.array([[0.0, 0.0, 0.002], [0.001, 0.0, 0.0], [0.0, 0.003, 0.0], [0.0, 0.0, 0.0], [0.0, 0.001, 0.0]])


def _run(per_node, top, steps=30, radius_shift=0.03, spin=True):
    f = _fluid(per_node, top, radius_shift=radius_shift)
    om = OM if spin else 0 * OM
    for it in range(steps):
        f.set_spheres((POS + it * VEL) * DX, R * DX, vel=VEL * DX / DT, omega=om / DT)
        f.step(1)
    return f


def _rel(x, y):
    return np.max(np.abs(x - y)) / np.max(np.abs(y))


@pytest.mark.parametrize("top", ["pressure", "wall"])
@pytest.mark.parametrize("spin", [False, True])
def test_per_node_equals_the_separate_half_way_pass(top, spin):
    """Populations: the bounced value f*_q - 6 w_q c_q.u_w is the same at the link midpoint (per
    node) and at the true surface point (separate pass), c_q.(Omega x c_q) = 0: the fields at
    fluid nodes agree to round-off (1e-13 relative; measured 2e-16 of the density). Forces: the
    same expression for translating spheres (u_w = V on every link): round-off. Torques, and the
    forces of spinning spheres: the wall point enters the Galilean term -u_w (f*_q - f_qbar) and
    the lever arm, (qf - 1/2) c_q apart, terms of order w u^2 per link; tolerance 3e-3 of the
    largest value (measured: forces 5e-4, torques 1.6e-3 at wall speeds up to 0.04 c)."""
    a, b = _run(False, top, spin=spin), _run(True, top, spin=spin)
    assert not a.links_per_node() and b.links_per_node()
    assert "per node" in b.startup_log()
    assert a.n_links() > 0 and a.n_links() == b.n_links()
    fluid = a.solid_field() == 0
    assert np.array_equal(fluid, b.solid_field() == 0)
    tol = 1e-13 * ROUNDOFF  # float build: the rounding of the same values differs more
    for get in ("density_field", "velocity_field"):  # (the excess pressure is the density less rho0)
        x, y = getattr(a, get)(), getattr(b, get)()
        assert _rel(x[fluid], y[fluid]) <= tol, get
    assert abs(a.total_mass() - b.total_mass()) <= tol * b.total_mass()
    assert _rel(np.array(a.total_momentum()), np.array(b.total_momentum())) <= 1e-10 * ROUNDOFF
    assert _rel(a.forces(), b.forces()) <= (3e-3 if spin else tol), "forces"
    assert _rel(a.torques(), b.torques()) <= 3e-3, "torques"
    assert _rel(a.torques(), b.torques()) > tol  # the lever arms do differ (the check can fail)


def test_per_node_is_deterministic():
    a, b = _run(True, "pressure", steps=12), _run(True, "pressure", steps=12)
    assert np.array_equal(a.forces(), b.forces()) and np.array_equal(a.torques(), b.torques())
    assert np.array_equal(a.velocity_field(), b.velocity_field())


def test_per_node_momentum_balance():
    """Closed periodic box, fixed spheres, body force g on the fluid: per step the fluid's
    momentum changes by the body-force impulse M g dt less the impulse F dt the links hand to
    the spheres (half-way bounce-back at rest is mass neutral, so M is constant). Checks the
    per-node momentum exchange against the fluid's own momentum, not against the reference path."""
    n = 24
    g = 4e-5 * DX / DT ** 2
    f = _fluid(True, "periodic", shape=(n, n, n), body_accel=[g, 0.5 * g, 0.0], average_forces=False)
    pos = np.array([[7.0, 8.0, 9.0], [17.0, 15.5, 16.0], [3.0, 20.0, 20.5]])  # the last crosses x = 0
    f.set_spheres(pos * DX, np.array([3.7, 4.1, 3.3]) * DX, fixed=np.array([True, True, True]))
    assert f.links_per_node()
    f.step(1)
    P0, M = np.array(f.total_momentum()), f.total_mass()
    worst, scale = 0.0, 0.0
    for it in range(40):
        f.step(1)
        P1 = np.array(f.total_momentum())
        expect = (M * np.array([g, 0.5 * g, 0.0]) - f.forces().sum(axis=0)) * DT
        worst = max(worst, np.max(np.abs(P1 - P0 - expect)))
        scale = max(scale, np.max(np.abs(f.forces().sum(axis=0))) * DT)
        P0 = P1
    assert scale > 0
    assert abs(f.total_mass() - M) <= 1e-13 * ROUNDOFF * M
    assert worst <= 1e-9 * ROUNDOFF * scale, (worst, scale)


def test_environment_variable_and_bfl_fallback():
    old = os.environ.get("LBM_PER_NODE_LINKS")
    try:
        os.environ["LBM_PER_NODE_LINKS"] = "1"
        f = lbmcore.Fluid(params((8, 8, 8), 0.8))
        g = lbmcore.Fluid(params((8, 8, 8), 0.8, interpolated_bb=True))
        os.environ["LBM_PER_NODE_LINKS"] = "0"
        h = lbmcore.Fluid(params((8, 8, 8), 0.8, links_per_node=True))
    finally:
        if old is None:
            os.environ.pop("LBM_PER_NODE_LINKS", None)
        else:
            os.environ["LBM_PER_NODE_LINKS"] = old
    assert f.links_per_node()
    assert not g.links_per_node() and "not used with BFL" in g.startup_log()
    assert not h.links_per_node()
