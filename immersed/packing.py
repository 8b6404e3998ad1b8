"""Random periodic sphere packings for the permeability check.

`periodic_packing(phi, ...)` returns a random arrangement of non-overlapping spheres in a
periodic cube at exactly the solid fraction `phi`, with the project's size distribution
(diameters uniform in [d_min, d_ratio d_min], mean d_mean; immersed/profiles/prepare/paper.yaml).

Method (overlap removal with growing radii): the diameters are drawn until their volume
reaches phi L_d^3 d_mean^3 and the cube side L is then set so that the solid fraction is
phi exactly; the centres are uniform random; the radii are scaled by s, grown from s0 to 1
while overlaps are removed by Jacobi sweeps (each overlapping pair is pushed apart along
its line of centres by half its overlap, minimum-image convention), and the sweeps go on at
s = 1 until the largest overlap is below `tol` d_mean. Below jamming (phi_J ~ 0.65 for
this size ratio) this ends in a random, isotropic, contact-poor structure, the kind of
"random array" whose permeability van der Hoef, Beetstra & Kuipers (J. Fluid Mech. 528,
233, 2005) tabulate. Pure numpy, O(N^2) per sweep (N ~ 50-300 here).
"""
from __future__ import annotations

import numpy as np


def diameters(n_volume, d_mean, d_ratio, rng):
    """Diameters uniform in [d_min, d_ratio d_min] with mean d_mean, drawn until their
    total volume reaches n_volume [m^3]."""
    d_min = 2.0 * d_mean / (1.0 + d_ratio)
    out, vol = [], 0.0
    while vol < n_volume:
        d = rng.uniform(d_min, d_ratio * d_min)
        out.append(d)
        vol += np.pi / 6.0 * d ** 3
    return np.array(out)


def _overlaps(x, r, L):
    dx = x[:, None, :] - x[None, :, :]
    dx -= L * np.round(dx / L)
    dist = np.sqrt((dx ** 2).sum(-1))
    np.fill_diagonal(dist, np.inf)
    return dx, dist, r[:, None] + r[None, :] - dist


def max_overlap(x, r, L):
    """Largest pair overlap r_i + r_j - |x_i - x_j| (minimum image) [m]; <= 0: none."""
    return float(_overlaps(x, r, L)[2].max())


def periodic_packing(phi, L_d=4.0, d_mean=6.9e-4, d_ratio=1.33, seed=1, tol=1e-4, s0=0.5,
                     grow_sweeps=2000, max_sweeps=200000):
    """Returns (centres (N,3) [m] in [0, L)^3, radii (N,) [m], L [m]). Raises RuntimeError
    if the overlaps are not removed within max_sweeps (phi too close to jamming)."""
    if not 0.0 < phi < 0.66:
        raise ValueError(f"phi = {phi} out of range; allowed: 0 < phi < 0.66 (jamming ~0.65)")
    if not L_d >= 2.0:
        raise ValueError(f"L_d = {L_d} out of range; allowed: >= 2 (box side in mean diameters)")
    rng = np.random.default_rng(seed)
    d = diameters(phi * (L_d * d_mean) ** 3, d_mean, d_ratio, rng)
    L = (np.pi / 6.0 * (d ** 3).sum() / phi) ** (1.0 / 3.0)
    r = d / 2.0
    x = rng.uniform(0.0, L, size=(len(r), 3))
    for sweep in range(max_sweeps):
        s = min(1.0, s0 + (1.0 - s0) * sweep / grow_sweeps)
        dx, dist, ov = _overlaps(x, s * r, L)
        worst = ov.max()
        if s == 1.0 and worst < tol * d_mean:
            return np.mod(x, L), r, L
        push = np.where(ov > 0, 0.5 * ov / np.where(np.isfinite(dist), dist, 1.0), 0.0)
        # 0.5: each partner moves by half the overlap; a further 0.5 damps the Jacobi sweep
        x += 0.5 * (push[:, :, None] * dx).sum(1)
        x = np.mod(x, L)
    raise RuntimeError(f"periodic_packing: overlaps not removed after {max_sweeps} sweeps at phi = {phi} "
                       f"(largest {worst / d_mean:.2e} d_mean); phi too close to jamming")
