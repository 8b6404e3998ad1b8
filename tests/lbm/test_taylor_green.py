"""Taylor-Green vortex: decay rate within 1 % and second-order convergence."""
import numpy as np
import pytest

import lbmcore
from immersed.lbmcases import tgv_rate_error  # also used by postproc/validation_data.py (Fig. S3)


@pytest.mark.parametrize("collision,tau", [(lbmcore.Collision.TRT, 0.6), (lbmcore.Collision.BGK, 0.8)])
def test_tgv_decay_and_convergence(collision, tau):
    errs = np.array([tgv_rate_error(N, tau, collision) for N in (16, 32, 64)])
    # target: decay rate within 1 % (measured |err| <= 0.9 % at N = 16, 0.06 % at N = 64)
    assert np.all(np.abs(errs) < 0.01), errs
    orders = np.log2(np.abs(errs[:-1] / errs[1:]))
    # second order: observed orders 1.95..2.22 measured; 0.3 margin for the fit noise.
    # (tau chosen away from the TRT tau ~ 0.8 where the k^2 dx^2 coefficient nearly
    # vanishes and the error is not dominated by its leading term)
    assert np.all(np.abs(orders - 2.0) < 0.3), (errs, orders)
