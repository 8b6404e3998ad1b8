"""Every guard of docs/physics.md section 3: bad value in -> exception naming the parameter/range,
and nothing written (no file in the working directory; a failed step is not counted and the
fluid refuses to continue)."""
import os

import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DT, DX, RHO, eta_for_tau, params


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("tau", [0.5 + 1e-6, 0.5 + 5e-7, 0.5 + 1e-12])
def test_tau_refused(in_tmp, tau):
    # 0.5 < tau <= 0.5 + 1e-6 (tau exactly at the limit is refused too: "must be > ")
    p = params((4, 4, 4), 1.0)
    p.eta = eta_for_tau(tau)
    with pytest.raises(ValueError, match=r"tau = 0\.5\d* must be > 0\.500001 \(.*eta=.*dt=.*dx="):
        lbmcore.Fluid(p)
    assert os.listdir(in_tmp) == []


@pytest.mark.parametrize("eta", [0.0, -1e-3])
def test_tau_at_or_below_half_refused(in_tmp, eta):
    # tau <= 1/2 means eta <= 0, refused as such
    p = params((4, 4, 4), 1.0)
    p.eta = eta
    with pytest.raises(ValueError, match=r"eta = .* Pa s must be finite and > 0"):
        lbmcore.Fluid(p)
    assert os.listdir(in_tmp) == []


def test_tau_just_above_limit_accepted():
    p = params((4, 4, 4), 0.5 + 3e-6)
    assert lbmcore.Fluid(p).tau > 0.500001


def test_tau_message_names_values(in_tmp):
    p = params((4, 4, 4), 1.0)
    p.eta = 1e-7  # tau = 0.5 + 3e-7
    with pytest.raises(ValueError) as e:
        lbmcore.Fluid(p)
    msg = str(e.value)
    assert "tau = 0.5000003 must be > 0.500001" in msg and "eta=1e-07 Pa s" in msg, msg
    assert os.listdir(in_tmp) == []


@pytest.mark.parametrize("L,ok", [(10 * DX, True), (10 * DX * (1 + 5e-10), True), (10 * DX * (1 + 2e-9), False),
                                  (10.5 * DX, False), (0.3 * DX, False)])
def test_box_length_whole_number_of_spacings(in_tmp, L, ok):
    p = lbmcore.FluidParams(Lx=L, Ly=8 * DX, Lz=8 * DX, dx=DX, dt=DT, rho=RHO, eta=eta_for_tau(1.0))
    if ok:
        assert lbmcore.Fluid(p).nx == 10
    else:
        with pytest.raises(ValueError, match=r"Lx = .* m is not a whole number of lattice spacings: Lx/dx = .*within 1e-9 relative"):
            lbmcore.Fluid(p)
    assert os.listdir(in_tmp) == []


def test_mach_warning(in_tmp, capfd):
    # wall speed 0.07 dx/dt = Mach 0.12: warned at setup; the fluid next to it also
    # exceeds 0.1 after a while -> one run-time warning naming the time step
    U = 0.07 * DX / DT
    p = params((2, 2, 8), 1.0, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.moving_wall(U, 0, 0)})
    p.quiet = False
    f = lbmcore.Fluid(p)
    f.step(400)
    w = f.warnings()
    assert any("face z+ wall speed Mach = 0.12" in s for s in w), w
    assert any("Mach number" in s and "> 0.1" in s and "at time step" in s for s in w), w
    err = capfd.readouterr().err
    assert "Mach" in err  # printed to stderr as well
    assert os.listdir(in_tmp) == []


def test_mach_abort_names_node_and_step(in_tmp):
    # strong body force in a closed channel: the centre-line Mach passes 0.3 at some step
    p = params((2, 2, 8), 1.0, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.no_slip()},
               body_accel=[0.02 * DX / DT ** 2, 0, 0])
    f = lbmcore.Fluid(p)
    steps_done = 0
    with pytest.raises(RuntimeError) as e:
        for _ in range(10000):
            before = (f.pressure_field(), f.velocity_field(), f.time_step_count())
            f.step(1)
            steps_done += 1
    msg = str(e.value)
    assert "Mach number" in msg and "> 0.3" in msg, msg
    assert f"at time step {steps_done + 1}" in msg and "at node (" in msg, msg
    # the failed step is not counted; the populations are updated in place (AA pattern), so the
    # fluid is marked failed and refuses to go on, and no checkpoint of it can be written
    assert f.time_step_count() == before[2] == steps_done
    assert f.failed()
    assert not np.array_equal(f.velocity_field(), before[1])  # the in-place state moved on
    with pytest.raises(RuntimeError, match=f"aborted at time step {steps_done + 1} and cannot continue"):
        f.step(1)
    with pytest.raises(RuntimeError, match="not a valid LBM state"):
        f.save("ckpt.bin")
    assert f.time_step_count() == steps_done
    f.set_equilibrium(None, None)  # a complete new state: usable again
    assert not f.failed()
    f.step(1)
    assert os.listdir(in_tmp) == []


def test_nonfinite_abort_names_node(in_tmp):
    # a velocity of 1e155 m/s at node (2,1,3) overflows u^2 in the equilibrium -> inf
    # populations: the next step must stop on the non-finite value and name a node
    p = params((5, 4, 6), 1.0)
    f = lbmcore.Fluid(p)
    v = np.zeros((5, 4, 6, 3))
    v[2, 1, 3, 0] = 1e155
    f.set_equilibrium(velocity=v)
    with pytest.raises(RuntimeError, match=r"non-finite value at node \(\d+,\d+,\d+\) at time step 1 "):
        f.step(1)
    assert f.time_step_count() == 0
    assert os.listdir(in_tmp) == []


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_nonfinite_inputs_refused(in_tmp, bad):
    p = params((4, 4, 4), 1.0)
    p.dx = bad
    with pytest.raises(ValueError, match="dx = .* must be finite"):
        lbmcore.Fluid(p)
    f = lbmcore.Fluid(params((8, 8, 8), 1.0))
    with pytest.raises(ValueError, match="sphere 0: x = .* is not finite"):
        f.set_spheres(np.array([[bad, 0.004, 0.004]]), np.array([0.002]))
    with pytest.raises(ValueError, match=r"body_accel\[1\] = .* must be finite"):
        f.set_body_accel(0.0, bad, 0.0)
    v = np.zeros((8, 8, 8, 3))
    v[1, 2, 3, 2] = bad
    with pytest.raises(ValueError, match="velocity.*not finite"):
        f.set_equilibrium(velocity=v)
    assert os.listdir(in_tmp) == []


def test_other_parameter_errors():
    with pytest.raises(ValueError, match="periodic face needs a periodic opposite face"):
        lbmcore.Fluid(params((4, 4, 4), 1.0, faces={4: lbmcore.Face.no_slip()}))
    with pytest.raises(ValueError, match="Mach = .* must be <= 0.3"):
        lbmcore.Fluid(params((4, 4, 4), 1.0, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.moving_wall(0.2, 0, 0)}))
    f = lbmcore.Fluid(params((8, 8, 8), 1.0))
    with pytest.raises(ValueError, match="r = .* must be > 0"):
        f.set_spheres(np.array([[0.004, 0.004, 0.004]]), np.array([0.0]))
    with pytest.raises(ValueError, match="pos must have shape"):
        f.set_spheres(np.zeros((2, 2)), np.array([0.001, 0.001]))


def test_lattice_too_large_refused(in_tmp):
    # the sphere links hold node indices as 32-bit integers: (nx+2)(ny+2)(nz+2) <= 2^31 - 1,
    # refused before anything is allocated (2048^2 x 600 nodes would need ~380 GB)
    p = params((2046, 2046, 598), 1.0)
    with pytest.raises(ValueError, match=r"nx, ny, nz = 2046, 2046, 598: \(nx\+2\)\(ny\+2\)\(nz\+2\) = 2.5165824e\+09 "
                                         r"nodes must be <= 2\^31 - 1"):
        lbmcore.Fluid(p)
    assert os.listdir(in_tmp) == []


def test_sphere_through_a_non_periodic_face_refused(in_tmp):
    # z is bounded (no-slip floor, pressure top): a sphere must lie inside up to a contact
    # overlap of r/2 with a face (a soft grain pressed on the floor: tests/lbm/
    # test_contact_pressure.py uses 0.4 dx of 5.3 dx); x, y are periodic: wrapped
    f = lbmcore.Fluid(params((8, 8, 8), 1.0, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.pressure_outlet()}))
    r = 2e-3
    f.set_spheres(np.array([[0.0005, 0.004, r]]), np.array([r]))          # across x-/x+, on the floor
    f.set_spheres(np.array([[0.004, 0.004, 0.6 * r]]), np.array([r]))     # pressed 0.4 r into the floor
    for z in (0.45 * r, 8 * DX - 0.45 * r, -0.01, 0.5):
        with pytest.raises(ValueError, match=r"sphere 0: z = .* crosses a non-periodic face of the box by more than "
                                             r"r/2; allowed: r/2 <= z <= 0.008 m - r/2"):
            f.set_spheres(np.array([[0.004, 0.004, z]]), np.array([r]))
    f.step(1)
    assert os.listdir(in_tmp) == []


def test_radius_shift_is_the_hydrodynamic_radius(in_tmp):
    # the fluid sees r + radius_shift dx: the same solid nodes, links and forces as a sphere of
    # that radius without a shift (exactly); out of -0.5 .. 0.5 refused
    r, s = 3.3e-3, 0.3
    out = []
    for radius, shift in ((r, s), (r + s * DX, 0.0)):
        f = lbmcore.Fluid(params((16, 16, 16), 1.0, radius_shift=shift, body_accel=[1e-3, 0, 0]))
        f.set_spheres(np.array([[0.008, 0.008, 0.008]]), np.array([radius]), fixed=np.array([1], np.uint8))
        f.step(20)
        out.append((f.solid_field().copy(), f.forces().copy(), f.n_links()))
    assert (out[0][0] == out[1][0]).all() and out[0][2] == out[1][2]
    assert np.array_equal(out[0][1], out[1][1])
    f0 = lbmcore.Fluid(params((16, 16, 16), 1.0))
    f0.set_spheres(np.array([[0.008, 0.008, 0.008]]), np.array([r]))
    f0.step(1)
    assert (out[0][0] != 0).sum() > (f0.solid_field() != 0).sum()
    with pytest.raises(ValueError, match=r"radius_shift = 0.6 dx out of range; allowed: -0.5 .. 0.5"):
        lbmcore.Fluid(params((8, 8, 8), 1.0, radius_shift=0.6))
