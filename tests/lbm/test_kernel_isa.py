"""Run-time choice of the bulk kernel's instruction set (kernel_isa.hpp): every path the CPU
supports (x86-64-v2 SSE, v3 AVX2+FMA, v4 AVX-512) must compute the same physics. Each path
runs in its own process (the choice is made once per process, capped by LBM_ISA): a forced
channel with moving spheres, BFL links and a row length that is not a multiple of any vector
width (scalar tails). The paths differ only by floating-point contraction (FMA) and the
order of nothing else, so fields and forces agree to round-off (1e-12 relative)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import lbmcore

CASE = r"""
import json, sys
import numpy as np
import lbmcore
from immersed.lbmcases import DT, DX, params
f = lbmcore.Fluid(params((13, 10, 12), 0.8, faces={4: lbmcore.Face.no_slip(), 5: lbmcore.Face.no_slip()},
                         body_accel=[2e-4 * DX / DT ** 2, 0.0, 0.0], interpolated_bb=True))
pos = np.array([[4.3, 5.1, 4.2], [9.6, 4.4, 7.7]]) * DX
r = np.array([2.6, 2.2]) * DX
vel = np.array([[1e-3, 0, 2e-4], [-5e-4, 3e-4, 0]]) * DX / DT
for n in range(30):
    f.set_spheres(pos + n * vel * DT, r, vel=vel)
    f.step(1)
print(json.dumps({"isa": lbmcore.kernel_isa(), "u": f.velocity_field().ravel().tolist(),
                  "p": f.pressure_field().ravel().tolist(), "F": np.asarray(f.forces()).ravel().tolist()}))
"""


def _run(isa):
    env = dict(os.environ, LBM_ISA=isa, OMP_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", CASE], env=env,
                         capture_output=True, text=True, timeout=300)
    return out


def _supported():
    best = lbmcore.kernel_isa_best()
    top = int(best.split("-v")[1][0])
    return ["v%d" % v for v in range(2, top + 1)]


def test_default_is_widest_supported():
    if "LBM_ISA" in os.environ:
        pytest.skip("LBM_ISA set in the environment")
    assert lbmcore.kernel_isa() == lbmcore.kernel_isa_best()


def test_every_supported_path_gives_the_same_physics():
    res = {}
    for isa in _supported():
        out = _run(isa)
        assert out.returncode == 0, out.stderr
        res[isa] = json.loads(out.stdout.strip().splitlines()[-1])
        assert res[isa]["isa"].startswith("x86-64-" + isa)
    ref = res["v2"]
    scale_u = np.abs(ref["u"]).max()
    scale_p = np.abs(ref["p"]).max()
    scale_f = np.abs(ref["F"]).max()
    assert scale_u > 0 and scale_f > 0
    for isa, r in res.items():
        np.testing.assert_allclose(r["u"], ref["u"], rtol=0, atol=1e-12 * scale_u, err_msg=isa)
        np.testing.assert_allclose(r["p"], ref["p"], rtol=0, atol=1e-12 * scale_p, err_msg=isa)
        np.testing.assert_allclose(r["F"], ref["F"], rtol=0, atol=1e-12 * scale_f, err_msg=isa)


@pytest.mark.parametrize("bad", ["avx9", "v5"])
def test_bad_isa_is_a_clear_error(bad):
    out = _run(bad)
    assert out.returncode != 0
    assert "LBM_ISA" in out.stderr
