"""postproc: backend-independent analysis of the raw output schema (docs/physics.md section 5-8).

Modules: schema (readers + validation), slices (exact sphere-slab volumes),
observables (docs/physics.md section 6), model (docs/physics.md section 7 equations), fits (constants with errors),
figures (docs/physics.md section 8, one module per figure), synthetic (synthetic raw data for tests).
"""
from . import schema, slices, observables, model, fits  # noqa: F401

__all__ = ["schema", "slices", "observables", "model", "fits"]
