"""The permeability check (cases/permeability): the packing generator, the definition of
the permeability against an analytic array, and the reference correlation."""
import math

import numpy as np
import pytest

from immersed import packing
from immersed import permeability as perm


@pytest.mark.parametrize("phi", [0.55, 0.63])
def test_packing_is_at_phi_without_overlaps(phi):
    x, r, L = packing.periodic_packing(phi, L_d=4.0, seed=2)
    assert 4.0 / 3.0 * np.pi * (r ** 3).sum() / L ** 3 == pytest.approx(phi, rel=1e-12)
    assert packing.max_overlap(x, r, L) < 1e-4 * 6.9e-4
    d_min = 2 * 6.9e-4 / 2.33
    assert (2 * r >= d_min * (1 - 1e-12)).all() and (2 * r <= 1.33 * d_min * (1 + 1e-12)).all()
    assert ((x >= 0) & (x < L)).all()


def test_overlap_uses_the_minimum_image():
    # two spheres touching across the periodic face: an overlap a naive distance misses
    L = 1.0
    x = np.array([[0.01, 0.5, 0.5], [0.97, 0.5, 0.5]])
    assert packing.max_overlap(x, np.array([0.03, 0.03]), L) == pytest.approx(0.02, abs=1e-12)


def test_packing_refuses_jammed_fractions():
    with pytest.raises(ValueError, match="phi"):
        packing.periodic_packing(0.70)


def test_reference_is_carman_kozeny_180_when_dense():
    # van der Hoef et al.: F = 10 phi/(1-phi)^2 + (1-phi)^2 (1 + 1.5 sqrt(phi)); dilute limit 1
    # (Stokes drag), dense limit Carman-Kozeny k = d^2 (1-phi)^3 / (180 phi^2): at phi = 0.63
    # the correction term is 0.65 % of F; a wrong (1 - phi) factor in k_from_F is 37 % off
    assert perm.F_van_der_hoef(1e-12) == pytest.approx(1.0, rel=1e-5)
    phi, d = 0.63, 1e-3
    k_ck = d * d * (1 - phi) ** 3 / (180 * phi ** 2)
    assert perm.k_from_F(perm.F_van_der_hoef(phi), phi, d) == pytest.approx(k_ck, rel=0.01)


def test_permeability_of_a_simple_cubic_array():
    # one sphere of radius a = 6 dx in a periodic cube of side 21 dx (c = 0.098): Darcy's k of
    # the simple cubic array is V / (6 pi a K), K the Sangani-Acrivos drag (Zick & Homsy
    # 1982 values; the lbm drag tests measure BFL at -2.5 % of K here). A k built from the
    # intrinsic instead of the superficial velocity is 10 % off; one that omits the
    # pressure-gradient force on the solid (F_SA) shifts K by c = 10 %.
    dx, n, a = 1e-4, 21, 6
    L, r = n * dx, a * dx
    d_mean = 12 * dx                      # so that round(L / d_mean * 12) = 21 cells
    rho, c = 1000.0, 1.0
    eta = rho * dx * c / 6.0              # tau = 1
    row = perm.permeability(np.array([[L / 2] * 3]), np.array([r]), L, d_mean, 12.0, "bfl", eta, c, rho=rho,
                            Re=0.01, rtol=1e-7)
    assert row["n_cells"] == n and row["tau"] == pytest.approx(1.0)
    cfrac = 4 / 3 * math.pi * a ** 3 / n ** 3
    chi = cfrac ** (1 / 3)
    K = 1 / (1 - 1.7601 * chi + cfrac - 1.5593 * cfrac ** 2 + 3.9799 * cfrac ** (8 / 3) - 3.0734 * cfrac ** (10 / 3))
    k_exact = L ** 3 / (6 * math.pi * r * K)
    assert row["k"] / k_exact - 1 == pytest.approx(0.0, abs=0.04)
    # steady momentum balance: drag on the sphere = body force on the fluid nodes
    assert row["force_balance"] == pytest.approx(1.0, abs=1e-4)
    assert row["Re"] < 0.02
