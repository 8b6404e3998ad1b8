"""immersed/runaway.py: the blow-up test on a grains table. Each case would catch a likely
mistake: a speed from one component only, NaN passing as slow, fixed grains skipped, the
last sample reported instead of the first."""
import math

import numpy as np
import pandas as pd
import pytest

from immersed import runaway


def table(rows):
    return pd.DataFrame(rows, columns=["t", "id", "vx", "vy", "vz", "fixed"])


def test_speed_limit_is_twice_free_fall():
    # paper-size cell: top of the fluid 0.02277 m above the floor
    assert runaway.speed_limit(9.81, 0.02277) == pytest.approx(2 * math.sqrt(2 * 9.81 * 0.02277))
    assert 1.3 < runaway.speed_limit(9.81, 0.02277) < 1.4
    with pytest.raises(ValueError, match="height"):
        runaway.speed_limit(9.81, 0.0)


def test_slow_grains_are_not_runaway():
    g = table([(0.0, 0, 0.0, 0.0, 0.0, False), (0.1, 0, 0.5, 0.5, 0.5, False), (0.1, 1, 0.0, 0.0, -0.9, True)])
    assert runaway.first_runaway(g, 1.0) is None          # |v| = 0.87 and 0.9 < 1


def test_first_sample_above_the_limit_with_its_largest_speed():
    g = table([(0.0, 0, 0.0, 0.0, 0.0, False),
               (0.2, 0, 0.0, 0.0, -3.0, False),          # only v_z is large: all components count
               (0.2, 1, 0.0, 2.0, 0.0, False),
               (0.3, 0, 50.0, 0.0, 0.0, False)])
    assert runaway.first_runaway(g, 1.0) == (0.2, 3.0)


def test_fixed_grains_and_nan_count():
    fixed = table([(0.0, 0, 0.0, 0.0, 0.0, False), (0.1, 5, 4.0, 0.0, 0.0, True)])
    assert runaway.first_runaway(fixed, 1.0) == (0.1, 4.0)
    nan = table([(0.0, 0, 0.0, 0.0, 0.0, False), (0.1, 0, np.nan, 0.0, 0.0, False)])
    t, s = runaway.first_runaway(nan, 1.0)
    assert t == 0.1 and s == math.inf


def test_runaway_speed_of_one_sample():
    assert runaway.runaway_speed([0.2, 0.9], 1.0) is None
    assert runaway.runaway_speed([0.2, 3.0, 1.5], 1.0) == 3.0
    assert runaway.runaway_speed([0.2, np.nan], 1.0) == 0.2          # NaN runs away; largest finite speed
    assert runaway.runaway_speed([np.nan], 1.0) == math.inf
