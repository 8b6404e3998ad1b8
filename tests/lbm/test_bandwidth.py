"""The kernel-shaped bandwidth test used for the benchmark roofline."""
import pytest

import lbmcore


def test_bandwidth_test_runs():
    for pattern in ("kernel", "stream", "inplace"):
        gbs = lbmcore.bandwidth_test(20000, 1, 2, pattern)
        assert gbs > 0.0
    with pytest.raises(ValueError):
        lbmcore.bandwidth_test(20000, 1, 2, "random")
