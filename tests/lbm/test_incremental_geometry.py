"""The incremental owner-field / link update (only rows where a moved sphere's chord changed,
lowest sphere index wins on overlaps) must give exactly the geometry of a fresh full flagging:
same solid nodes, same links, same owner of every solid node (seen through the forces of one
step from the same equilibrium state, which are computed link by link from the owners;
forces of that step alone: average_forces off)."""
import numpy as np

import lbmcore
from immersed.lbmcases import DT, DX, params


def _fresh(shape, faces, pos, r, vel, om):
    g = lbmcore.Fluid(params(shape, 1.0, faces=faces, interpolated_bb=True, average_forces=False))
    g.set_spheres(pos, r, vel=vel, omega=om)
    return g


def _assert_same_geometry(f, g, it, forces):
    """f (incremental) and g (fresh) have the same solid nodes and links; with forces, from the
    same equilibrium state one step without moving gives identical forces, torques and densities
    (they are computed link by link from the owners)."""
    assert np.array_equal(f.solid_field(), g.solid_field()), f"step {it}"
    assert f.n_links() == g.n_links(), f"step {it}"
    if forces:
        f.set_equilibrium()
        g.set_equilibrium()
        f.step(1)
        g.step(1)
        assert np.array_equal(f.forces(), g.forces()), f"step {it}"
        assert np.array_equal(f.torques(), g.torques()), f"step {it}"
        assert np.array_equal(f.density_field(), g.density_field()), f"step {it}"


def test_incremental_flagging_matches_full_flagging():
    shape = (24, 20, 28)
    faces = {4: lbmcore.Face.no_slip(), 5: lbmcore.Face.no_slip()}  # x, y periodic; z walls
    rng = np.random.default_rng(7)
    ns = 30
    L = np.array(shape, float)
    r = rng.uniform(2.2, 4.0, ns)
    pos = np.column_stack([rng.uniform(0, L[0], ns), rng.uniform(0, L[1], ns), rng.uniform(5, L[2] - 5, ns)])
    pos[0] = [0.3, 0.2, 14.0]  # sits on the periodic x/y edge
    pos[1] = [1.0, 10.0, 14.0]  # overlaps sphere 2 heavily
    pos[2] = [3.5, 10.5, 14.5]
    step_v = rng.normal(0, 0.35, (ns, 3))  # dx per step (a few spheres also jump)
    step_v[:, 2] *= 0.2
    step_v[0] = [-0.6, -0.45, 0.0]  # crosses the periodic faces
    vel = rng.normal(0, 0.01, (ns, 3)) * DX / DT
    om = rng.normal(0, 0.01, (ns, 3)) / DT
    f = lbmcore.Fluid(params(shape, 1.0, faces=faces, interpolated_bb=True, average_forces=False))
    f.set_spheres(pos * DX, r * DX, vel=vel, omega=om)
    f.step(1)
    for it in range(24):
        pos = pos + step_v
        if it == 10:
            pos[5] += [4.0, -3.0, 1.0]  # a jump of several spacings
            r[6] *= 1.15  # a radius change
        pos[:, 2] = np.clip(pos[:, 2], r + 0.6, L[2] - r - 0.6)
        f.set_spheres(pos * DX, r * DX, vel=vel, omega=om)  # unwrapped positions along x, y
        f.step(1)
        g = _fresh(shape, faces, pos * DX, r * DX, vel, om)
        g.step(1)
        _assert_same_geometry(f, g, it, it % 4 == 3)


def test_creeping_spheres_skip_flagging_and_match_full_flagging():
    """Spheres that move by less than their footprint margin are not re-flagged (a step in
    which no footprint changes does no flagging work), and the geometry stays that of a fresh
    full flagging at every step, also when the small moves add up past the margin."""
    shape = (24, 20, 28)
    faces = {4: lbmcore.Face.no_slip(), 5: lbmcore.Face.no_slip()}
    rng = np.random.default_rng(11)
    ns = 25
    L = np.array(shape, float)
    r = rng.uniform(2.2, 4.0, ns)
    pos = np.column_stack([rng.uniform(0, L[0], ns), rng.uniform(0, L[1], ns), rng.uniform(7, L[2] - 7, ns)])
    pos[0] = [0.3, 0.2, 14.0]  # on the periodic x/y edge
    creep = rng.normal(0, 0.004, (ns, 3))  # dx per step: a footprint changes every few steps
    vel = creep * DX / DT
    f = lbmcore.Fluid(params(shape, 1.0, faces=faces, interpolated_bb=True, average_forces=False))
    f.set_spheres(pos * DX, r * DX, vel=vel)
    f.step(1)
    f.reset_timings()
    f.set_spheres((pos + 1e-12) * DX, r * DX, vel=vel)  # moved, but far less than any margin
    f.step(1)
    assert f.timings()["spheres_reflagged"] == 0
    f.reset_timings()
    for it in range(40):
        pos = pos + creep
        f.set_spheres(pos * DX, r * DX, vel=vel)
        f.step(1)
        g = _fresh(shape, faces, pos * DX, r * DX, vel, None)
        g.step(1)
        _assert_same_geometry(f, g, it, it % 8 == 7)
    reflagged = f.timings()["spheres_reflagged"]
    assert 0 < reflagged < 0.8 * 40 * ns, reflagged
