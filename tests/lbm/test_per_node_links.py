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
import contextlib
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DT, DX, ROUNDOFF, params


@contextlib.contextmanager
def _field_decides():
    """LBM_PER_NODE_LINKS unset while a Fluid is built (it overrides links_per_node)"""
    old = os.environ.pop("LBM_PER_NODE_LINKS", None)
    try:
        yield
    finally:
        if old is not None:
            os.environ["LBM_PER_NODE_LINKS"] = old


def _fluid(per_node, top="pressure", shape=(30, 26, 40), tau=0.8, **kw):
    faces = {4: lbmcore.Face.no_slip(),
             5: lbmcore.Face.pressure_outlet(0.0) if top == "pressure" else lbmcore.Face.moving_wall(0.01 * DX / DT, 0, 0)}
    if top == "periodic":
        faces = None
    kw.setdefault("body_accel", [2e-5 * DX / DT ** 2, 0.0, -1e-5 * DX / DT ** 2])
    with _field_decides():
        return lbmcore.Fluid(params(shape, tau, faces=faces, links_per_node=per_node, **kw))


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


# D3Q19 as in d3q19.hpp
_C = np.array([[0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1], [1, 1, 0], [-1, -1, 0],
               [1, -1, 0], [-1, 1, 0], [1, 0, 1], [-1, 0, -1], [1, 0, -1], [-1, 0, 1], [0, 1, 1], [0, -1, -1],
               [0, 1, -1], [0, -1, 1]])
_W = np.array([1 / 3] + [1 / 18] * 6 + [1 / 36] * 12)
_OPP = np.array([0, 2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11, 14, 13, 16, 15, 18, 17])


@pytest.mark.parametrize("steps_before", [3, 4])  # either AA layout at the checked step
def test_per_node_sums_equal_a_link_by_link_reference(tmp_path, steps_before):
    """The closed-form per-node sums (per_node_links.hpp) against the momentum exchange evaluated
    link by link here, from the populations of a checkpoint taken just before the step: wall at
    the link midpoint x + c_q/2, u_w = V + Omega x (d + c_q/2), f_qbar = f*_q - 6 w_q c_q.u_w,
    F = c_q (f*_q + f_qbar - 2 w_q) - u_w (f*_q - f_qbar), T = (d + c_q/2) x F. Spheres spinning
    and translating without moving their footprints (nothing re-flagged), one across x = 0,
    two in contact (nodes with links to both). Tolerance 1e-12 of the largest value."""
    n = (20, 18, 16)
    f = _fluid(True, "periodic", shape=n, body_accel=[1e-5 * DX / DT ** 2, 0.0, 0.0], average_forces=False)
    pos = np.array([[0.7, 6.0, 7.5], [12.0, 9.0, 8.0], [12.0, 9.0, 15.8 - 7.6]])
    pos[2] = [12.0, 16.6, 8.3]  # touches sphere 1 (centres 7.6 apart, radii 3.9 + 3.6)
    r = np.array([3.4, 3.9, 3.6])
    vel = np.array([[0.01, -0.02, 0.005], [-0.015, 0.01, 0.0], [0.0, 0.004, -0.012]])
    om = np.array([[0.004, -0.002, 0.003], [0.0, 0.005, -0.001], [-0.003, 0.0, 0.002]])
    set_ = lambda: f.set_spheres(pos * DX, r * DX, vel=vel * DX / DT, omega=om / DT)  # noqa: E731
    set_()
    f.step(steps_before)
    path = str(tmp_path / "c.ckpt")
    f.save(path)
    swapped = f.aa_swapped()
    set_()
    f.step(1)
    PX, PY, PZ = n[0] + 2, n[1] + 2, n[2] + 2
    N = PX * PY * PZ
    raw = open(path, "rb").read()
    fA = np.frombuffer(raw[len(raw) - 19 * N * 8:], dtype="<f8").reshape(19, N)
    own = np.frombuffer(raw[len(raw) - 19 * N * 8 - 4 * N:len(raw) - 19 * N * 8], dtype="<i4")
    off = _C[:, 0] + PX * (_C[:, 1] + PY * _C[:, 2])
    F = np.zeros((3, 3))
    T = np.zeros((3, 3))
    L = np.array(n, dtype=float)
    for k in range(n[2]):
        for j in range(n[1]):
            for i in range(n[0]):
                x = (i + 1) + PX * ((j + 1) + PY * (k + 1))
                if own[x] != -1:
                    continue
                for q in range(1, 19):
                    s = own[x + off[q]]
                    if s < 0:
                        continue
                    d = np.array([i + 0.5, j + 0.5, k + 0.5]) - pos[s]
                    d -= L * np.round(d / L)  # periodic box: minimum image
                    rb = d + 0.5 * _C[q]
                    uw = vel[s] + np.cross(om[s], rb)
                    fq = fA[_OPP[q], x] if swapped else fA[q, x + off[q]]  # post(x, q)
                    fin = fq - 6 * _W[q] * (_C[q] @ uw)
                    Fl = _C[q] * (fq + fin - 2 * _W[q]) - uw * (fq - fin)
                    F[s] += Fl
                    T[s] += np.cross(rb, Fl)
    fs, ts = DX ** 4 * 1000.0 / DT ** 2, DX ** 5 * 1000.0 / DT ** 2  # lattice -> SI (rho = 1000)
    assert np.max(np.abs(f.forces() - F * fs)) <= 1e-12 * ROUNDOFF * np.max(np.abs(F * fs))
    assert np.max(np.abs(f.torques() - T * ts)) <= 1e-12 * ROUNDOFF * np.max(np.abs(T * ts))


THREADS_CASE = r"""
import json, sys
import numpy as np
import lbmcore
from immersed.lbmcases import DT, DX, params
per_node = sys.argv[1] == "1"
# 36 x 30 x 40 = 43200 interior nodes: above the kernel's serial threshold (32768), so the
# layers are dealt to the threads; a sphere reaches into the pressure layer (separate pass)
f = lbmcore.Fluid(params((36, 30, 40), 0.8, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.pressure_outlet(0.0)},
                         body_accel=[2e-5 * DX / DT ** 2, 0.0, 0.0], links_per_node=per_node, radius_shift=0.03,
                         quiet=True))
rng = np.random.default_rng(3)
pos = np.array([[0.5, 10.0, 15.6], [20.0, 25.5, 31.0], [14.0, 13.0, 8.0], [6.0, 6.0, 24.0], [25.0, 18.0, 36.6],
                [30.0, 5.0, 20.0], [12.0, 22.0, 20.5], [28.0, 27.0, 9.0]])
r = np.array([3.6, 4.2, 5.1, 3.0, 3.2, 4.4, 3.8, 4.0])
vel = rng.normal(0, 0.01, pos.shape)
om = rng.normal(0, 0.002, pos.shape)
for n in range(24):
    f.set_spheres((pos + n * vel) * DX, r * DX, vel=vel * DX / DT, omega=om / DT)
    f.step(1)
fl = f.solid_field() == 0
print(json.dumps({"per_node": f.links_per_node(), "rho": f.density_field()[fl].tolist(),
                  "u": f.velocity_field()[fl].ravel().tolist(), "F": f.forces().ravel().tolist(),
                  "T": f.torques().ravel().tolist()}))
"""


def _threads_run(per_node, threads):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    env.pop("LBM_PER_NODE_LINKS", None)
    out = subprocess.run([sys.executable, "-c", THREADS_CASE, "1" if per_node else "0"], env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    return {k: np.array(v) for k, v in json.loads(out.stdout.strip().splitlines()[-1]).items()}


def test_per_node_with_threads():
    """The per-node links with 1 and 2 threads on a lattice large enough to run the kernel in
    parallel: every node's update and every link's bounced population are computed alike
    whichever thread takes the layer, so the fields at fluid nodes are bitwise those of 1 thread
    (a race between a link and the kernel, or a solid lane's store, would break this); the
    forces agree to round-off (per-thread sums); 2 threads twice: bitwise the same; and the
    fields equal the separate half-way pass with 2 threads to round-off."""
    a1, a2, b2 = _threads_run(True, 1), _threads_run(True, 2), _threads_run(True, 2)
    ref = _threads_run(False, 2)
    assert a1["per_node"] and a2["per_node"] and not ref["per_node"]
    for k in ("rho", "u"):
        assert np.array_equal(a1[k], a2[k]), k
        assert np.max(np.abs(a2[k] - ref[k])) <= 1e-13 * ROUNDOFF * np.max(np.abs(ref[k])), k
    for k in ("rho", "u", "F", "T"):
        assert np.array_equal(a2[k], b2[k]), k
    for k in ("F", "T"):
        assert np.max(np.abs(a1[k] - a2[k])) <= 1e-13 * ROUNDOFF * np.max(np.abs(a1[k])), k


def test_per_node_with_a_pressure_face_on_x():
    """A pressure face on x must see every layer's links before the kernel: all layers then take
    the links before the faces (same per-node expressions, solid nodes still not updated), and
    the fields equal the separate half-way pass to round-off, the forces of translating spheres too."""
    faces = {0: lbmcore.Face.pressure_outlet(0.02), 1: lbmcore.Face.pressure_outlet(0.0),
             4: lbmcore.Face.no_slip(), 5: lbmcore.Face.no_slip()}
    pos = np.array([[8.0, 10.0, 12.6], [20.0, 21.5, 20.0], [26.0, 6.0, 8.0]])
    r = np.array([3.6, 4.2, 3.1])
    vel = np.array([[0.01, -0.004, 0.0], [0.0, 0.02, 0.003], [-0.015, 0.0, 0.002]])
    res = []
    for per_node in (False, True):
        with _field_decides():
            f = lbmcore.Fluid(params((30, 26, 30), 0.8, faces=faces, links_per_node=per_node, radius_shift=0.03))
        for it in range(20):
            f.set_spheres((pos + it * vel) * DX, r * DX, vel=vel * DX / DT)
            f.step(1)
        res.append(f)
    a, b = res
    assert not a.links_per_node() and b.links_per_node()
    assert "in a separate pass (per-node mode" in b.startup_log()
    fl = a.solid_field() == 0
    tol = 1e-13 * ROUNDOFF
    for get in ("density_field", "velocity_field"):
        x, y = getattr(a, get)(), getattr(b, get)()
        assert _rel(x[fl], y[fl]) <= tol, get
    assert _rel(a.forces(), b.forces()) <= tol
