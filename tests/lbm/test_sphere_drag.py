"""Drag on a fixed sphere in a periodic cubic box (simple cubic array) against the
Hasimoto / Sangani-Acrivos series.

Definitions (also in plugins/lbm/README.md): K = F_SA / (6 pi eta a U_s) with
  U_s  = superficial velocity = (sum of u_x over fluid nodes) / (all nodes),
  F_SA = F * N_all / N_fluid = rho g V_cell, the force of the equivalent pressure-driven
         problem (the body force on the fluid replaces -grad p; the series' force includes
         the mean-gradient force on the solid volume, which the body force does not give),
  a    = the nominal (input) radius, no hydrodynamic-radius calibration.
The full error table is produced by bench/drag_table.py (table and tolerances: docs/validation.md)."""
import numpy as np
import pytest

from immersed.lbmcases import K_sangani_acrivos, fixed_sphere_drag


def test_series_coefficients_against_zick_homsy():
    # the truncated series must reproduce Zick & Homsy's (1982) SC-array values
    # (2.008, 2.810, 4.292 at c = 0.027, 0.064, 0.125) to 0.1 %: checks the coefficients
    for c, K in [(0.027, 2.008), (0.064, 2.810), (0.125, 4.292)]:
        assert abs(K_sangani_acrivos(c) / K - 1) < 1e-3, (c, K_sangani_acrivos(c))


@pytest.mark.parametrize("a,L,bfl,tol", [
    # interpolated bounce-back, a/dx = 6: target 3 % (measured -2.5 % at c = 0.098)
    (6, 21, True, 0.03),
    # a/dx = 4 with BFL: the O((dx/a)^2) error is ~(6/4)^2 larger than at a = 6 in principle;
    # measured -2.1 % (c = 0.098) and -1.4 % (c = 0.034): allow 4 %
    (4, 14, True, 0.04),
    (4, 20, True, 0.04),
    # half-way bounce-back (staircase sphere): first-order in dx/a, measured +4.8 % at a = 4
    # and +0.3 % at a = 6: allow 6 %
    (4, 14, False, 0.06),
])
def test_drag_fixed_sphere_fast(a, L, bfl, tol):
    r = fixed_sphere_drag(a, L, bfl)
    assert r["c"] <= 0.1
    # momentum balance of the steady state: the force on the sphere equals the body force
    # on the fluid (to the steadiness tolerance 1e-6 of run_to_steady, x10 margin)
    assert abs(r["F"] / r["F_body"] - 1) < 1e-5, r
    assert abs(r["err"]) < tol, r


# Known limitation (strict xfail: it fails the suite once it passes, so that the note is
# updated): at tau = 1.6 and c = 0.098 the BFL drag is -4.14 % off (the wall position of
# BFL + TRT with a fixed Lambda still depends on tau here); the run profiles use tau = 0.86
# (paper, quick, smoke: eta 0.025 Pa s, dx = d/10, c = 3 m/s), inside the validated range.
_TAU16 = pytest.param(6, 21, 1.6, marks=pytest.mark.xfail(strict=True, reason="BFL+TRT: -4.14 % at tau 1.6, c 0.098"))


@pytest.mark.slow
@pytest.mark.parametrize("a,L,tau", [(6, 30, 1.0), (8, 28, 1.0), (8, 40, 1.0), (6, 21, 0.7), (6, 21, 0.86), _TAU16])
def test_drag_fixed_sphere_slow(a, L, tau):
    r = fixed_sphere_drag(a, L, True, tau=tau)
    assert r["c"] <= 0.1
    assert abs(r["err"]) < 0.03, r  # target 3 % at a/dx >= 6 with BFL
