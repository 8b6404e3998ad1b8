"""Shared setup of the LBM core tests.

The module under test is found ONLY through ``import lbmcore`` (PYTHONPATH is set by the
harness). If it cannot be imported, collection fails with an error on purpose: CI must
never skip the solver's tests silently.
"""

import lbmcore  # noqa: F401  -- must fail loudly if missing

def pytest_configure(config):
    # the lead registers `slow` at top level; registering again here is harmless
    config.addinivalue_line("markers", "slow: long validation variants (not in the fast CI set)")

def pytest_report_header(config):
    return (f"lbmcore {lbmcore.__file__}: populations {lbmcore.population_storage}, "
            f"kernel {lbmcore.kernel_isa()}")
