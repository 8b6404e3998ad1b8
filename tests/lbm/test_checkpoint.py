"""Checkpoint: 2N steps == N steps + save + load (new Fluid) + N steps, bitwise, with the
split after an even and after an odd number of steps (the two AA layouts of the populations)."""
import os

import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import DT, DX, params


def make():
    faces = {4: lbmcore.Face.no_slip(), 5: lbmcore.Face.pressure_outlet(0.0)}
    p = params((16, 12, 20), 0.9, faces=faces, interpolated_bb=True, body_accel=[0.05, 0.0, -0.02])
    return lbmcore.Fluid(p)


def spheres_at(n):
    # two moving spheres (one crossing the periodic x face) and one fixed base grain
    t = n * DT
    pos = np.array([[0.015 + 0.004 * t / 0.05, 0.006, 0.008],
                    [0.008, 0.006 + 0.003 * np.sin(t * 40), 0.012],
                    [0.004, 0.004, 0.0025]])
    vel = np.array([[0.004 / 0.05, 0, 0], [0, 0.003 * 40 * np.cos(t * 40), 0], [0, 0, 0]])
    om = np.array([[0, 0, 3.0], [1.0, 0, 0], [0, 0, 0]])
    return pos, np.array([0.003, 0.0025, 0.002]), vel, om, np.array([0, 0, 1])


def advance(f, n):
    for _ in range(n):
        pos, r, vel, om, fixed = spheres_at(f.time_step_count())
        f.set_spheres(pos, r, vel=vel, omega=om, fixed=fixed)
        f.step(1)


def state(f):
    return (f.pressure_field(), f.velocity_field(), f.solid_field(), f.forces(), f.torques(),
            f.time_step_count(), f.max_mach_seen())


@pytest.mark.parametrize("N", [60, 61])
def test_restart_is_bitwise_identical(tmp_path, N):
    a = make()
    advance(a, 2 * N)
    ref = state(a)

    b = make()
    advance(b, N)
    path = str(tmp_path / "fluid.ckpt")
    b.save(path)
    assert os.listdir(tmp_path) == ["fluid.ckpt"]  # no tmp file left behind
    c = make()
    c.load(path)
    assert c.time_step_count() == N
    assert c.aa_swapped() == b.aa_swapped() == (N % 2 == 0)  # the layout is restored
    assert np.array_equal(c.forces(), b.forces())
    advance(c, N)
    got = state(c)
    for x, y in zip(ref, got):
        assert np.array_equal(np.asarray(x), np.asarray(y))  # bitwise, not approximately
    assert np.abs(ref[3]).max() > 0  # the spheres did feel forces


def test_load_refuses_mismatch_and_corruption(tmp_path):
    a = make()
    advance(a, 5)
    path = str(tmp_path / "a.ckpt")
    a.save(path)
    other = lbmcore.Fluid(params((16, 12, 21), 0.9))
    with pytest.raises(RuntimeError, match="16x12x20 lattice, this fluid is 16x12x21"):
        other.load(path)
    p = params((16, 12, 20), 0.8, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.pressure_outlet(0.0)},
               interpolated_bb=True)
    with pytest.raises(RuntimeError, match="parameter eta"):
        lbmcore.Fluid(p).load(path)
    # truncated file: size check
    data = open(path, "rb").read()
    bad = str(tmp_path / "bad.ckpt")
    open(bad, "wb").write(data[:-8])
    b = make()
    advance(b, 3)
    before = state(b)
    with pytest.raises(RuntimeError, match="truncated or corrupt"):
        b.load(bad)
    # flipped byte in the populations: checksum
    flipped = bytearray(data)
    flipped[-1000] ^= 0x01
    open(bad, "wb").write(bytes(flipped))
    with pytest.raises(RuntimeError, match="checksum"):
        b.load(bad)
    with pytest.raises(RuntimeError, match="bad magic"):
        open(bad, "wb").write(b"x" * 100)
        b.load(bad)
    # the failed loads left the fluid untouched
    for x, y in zip(before, state(b)):
        assert np.array_equal(np.asarray(x), np.asarray(y))


def test_save_to_missing_directory_writes_nothing(tmp_path):
    a = make()
    with pytest.raises(RuntimeError, match="cannot open"):
        a.save(str(tmp_path / "no" / "such" / "dir.ckpt"))
    assert os.listdir(tmp_path) == []
