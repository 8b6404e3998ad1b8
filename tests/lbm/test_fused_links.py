"""The sphere links evaluated inside the bulk kernel's sweep (LBM_FUSED_LINKS=1: a row block of layer k + 1
just ahead of the kernel's rows of layer k, the chunk-end layers in a separate pass before the
pressure faces) give the populations and forces of the separate pass over all layers
(the default) to round-off: the per-sphere sums are added in another order, nothing else
changes. Moving BFL spheres crossing the periodic faces and the chunk ends (16 layers), one
touching the constant-pressure top layer (its links must come before the face), body force."""
import os

import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DT, DX, ROUNDOFF, params


def _run(separate, top):
    old = os.environ.get("LBM_FUSED_LINKS")
    os.environ["LBM_FUSED_LINKS"] = "0" if separate else "1"
    try:
        faces = {4: lbmcore.Face.no_slip(),
                 5: lbmcore.Face.pressure_outlet(0.0) if top == "pressure" else lbmcore.Face.moving_wall(0.01 * DX / DT, 0, 0)}
        f = lbmcore.Fluid(params((30, 26, 40), 0.8, faces=faces, interpolated_bb=True,
                                 body_accel=[2e-5 * DX / DT ** 2, 0.0, -1e-5 * DX / DT ** 2]))
    finally:
        if old is None:
            del os.environ["LBM_FUSED_LINKS"]
        else:
            os.environ["LBM_FUSED_LINKS"] = old
    pos = np.array([[0.5, 10.0, 15.6], [20.0, 25.5, 31.0], [14.0, 13.0, 8.0], [6.0, 6.0, 24.0], [25.0, 18.0, 36.6]])
    r = np.array([3.6, 4.2, 5.1, 3.0, 3.2])  # sphere 4 reaches into the top layer (z = 39.5)
    vel = np.array([[0.03, -0.004, 0.0], [0.0, 0.02, 0.003], [-0.015, 0.0, 0.002], [0.0, 0.0, 0.01],
                    [0.01, 0.0, 0.0]])
    om = np.array([[0.0, 0.0, 0.002], [0.001, 0.0, 0.0], [0.0, 0.003, 0.0], [0.0, 0.0, 0.0], [0.0, 0.001, 0.0]])
    for it in range(30):
        f.set_spheres((pos + it * vel) * DX, r * DX, vel=vel * DX / DT, omega=om / DT)
        f.step(1)
    return f


@pytest.mark.parametrize("top", ["pressure", "wall"])
def test_links_in_the_sweep_equal_the_separate_pass(top):
    a, b = _run(False, top), _run(True, top)
    assert a.n_links() > 0 and a.n_links() == b.n_links()
    tol = 1e-13 * ROUNDOFF
    for get in ("forces", "torques"):
        x, y = getattr(a, get)(), getattr(b, get)()
        assert np.max(np.abs(x - y)) <= tol * np.max(np.abs(y)), get
    for get in ("density_field", "velocity_field"):
        x, y = getattr(a, get)(), getattr(b, get)()
        assert np.max(np.abs(x - y)) <= tol * np.max(np.abs(y)), get
    assert abs(a.total_mass() - a.bfl_pending_mass() - (b.total_mass() - b.bfl_pending_mass())) <= tol * b.total_mass()
