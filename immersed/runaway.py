"""Runaway grains: a sign that a run has diverged numerically.

In an immersed bed driven by gravity no grain can move faster than a free fall over the
whole height of the cell, sqrt(2 g H) (H: base to the top of the fluid; drag and contacts
only slow grains down). A sample in which some grain exceeds twice that speed, or has a
non-finite velocity, comes from a numerical blow-up, not from the physics.

    speed_limit(g, height)        2 sqrt(2 g height) [m/s], g [m/s^2], height [m]
    runaway_speed(speed, limit)   the largest of these grain speeds if one runs away, else None
    first_runaway(grains, limit)  (t, speed) of the first sample with a grain above limit, else None

`grains` is the raw grains table (docs/physics.md section 5: t, vx, vy, vz in SI); every grain
counts, fixed ones included (a backend that holds them reports zero velocity)."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["speed_limit", "runaway_speed", "first_runaway"]


def speed_limit(g: float, height: float) -> float:
    """Twice the free-fall speed over `height` [m] under gravity g [m/s^2], in m/s."""
    if not (g > 0 and height > 0):
        raise ValueError(f"speed_limit: g = {g} m/s^2 and height = {height} m must be > 0")
    return 2.0 * math.sqrt(2.0 * g * height)


def runaway_speed(speed, limit: float) -> float | None:
    """For the grain speeds of one sample [m/s]: their largest (inf when none is finite) if
    any exceeds `limit` or is not finite, else None."""
    speed = np.asarray(speed, float)
    if (speed <= limit).all():                # NaN fails the test: it counts as runaway
        return None
    return float(np.nanmax(speed)) if np.isfinite(speed).any() else math.inf


def first_runaway(grains, limit: float) -> tuple[float, float] | None:
    """Time and largest speed [m/s] of the first sample in which a grain's speed exceeds
    `limit` or is not finite; None when no sample does."""
    speed = np.sqrt(grains["vx"].to_numpy(float) ** 2 + grains["vy"].to_numpy(float) ** 2
                    + grains["vz"].to_numpy(float) ** 2)
    bad = ~(speed <= limit)
    if not bad.any():
        return None
    t = grains["t"].to_numpy(float)
    t0 = float(t[bad].min())
    return t0, runaway_speed(speed[t == t0], limit)
