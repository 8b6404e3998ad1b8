"""Readers of the raw output schema (docs/physics.md section 5) into pandas, with validation.

Every backend (YADE, LIGGGHTS, ...) writes the same files into a run folder::

    run.json                 inputs (SI) + derived numbers + status
    grains.parquet           t, id, x, y, z, vx, vy, vz, wx, wy, wz, r, fixed
    contacts.parquet         t, id1, id2, nx, ny, nz, fn, ftx, fty, ftz, lx, ly, lz
    fluid_profiles.parquet   t, z, p_f, ux, uy, uz, solid_fraction

All quantities are SI. The readers check that the required columns are present and
that their dtypes are of the right kind (float / integer / bool), cast them to
float64 / int64 / bool, and raise :class:`SchemaError` with the file name and the
offending column otherwise. Extra columns are kept. The analysis code reads nothing
but these files, so it is identical for every backend.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

__all__ = [
    "SchemaError", "GRAINS", "CONTACTS", "FLUID", "RUN_REQUIRED", "BED_REQUIRED",
    "validate_frame", "read_grains", "read_contacts", "read_fluid_profiles",
    "read_run_json", "read_bed_json", "read_prep_history", "Run", "load_run", "raw_differences",
]


class SchemaError(ValueError):
    """A raw output file does not follow the schema of docs/physics.md section 5."""


# column -> kind: 'f' float64, 'i' int64, 'b' bool (the run contract: immersed.rawschema)
from immersed.rawschema import CONTACTS, FLUID, GRAINS  # noqa: E402
PREP = {"n_removed": "i", "nu": "f"}

# run.json keys postproc relies on (SI). See docs/schema.md.
RUN_REQUIRED = ("L_x", "L_y", "z_base", "H_s", "nu_0", "theta_deg", "d_mean",
                "rho_s", "rho_f", "eta", "g")
BED_REQUIRED = ("L_x", "L_y", "z_base", "H_s", "nu_0", "N_mobile", "N_fixed",
                "d_mean", "seed")


def validate_frame(df: pd.DataFrame, schema: dict[str, str], name: str) -> pd.DataFrame:
    """Check and normalise the columns of ``df`` against ``schema``.

    Returns a copy with the schema columns cast to float64 / int64 / bool (extra
    columns are kept unchanged). Raises :class:`SchemaError` naming ``name`` and the
    column for a missing column, a column of the wrong kind, non-finite floats in
    a required column, or a bool column holding values other than 0/1.
    """
    if not isinstance(df, pd.DataFrame):
        raise SchemaError(f"{name}: expected a pandas DataFrame, got {type(df).__name__}")
    missing = [c for c in schema if c not in df.columns]
    if missing:
        raise SchemaError(f"{name}: missing column(s) {missing}; required {list(schema)}, "
                          f"found {list(df.columns)}")
    out = df.copy()
    for col, kind in schema.items():
        s = out[col]
        dt = s.dtype
        if kind == "f":
            if not (pd.api.types.is_float_dtype(dt) or pd.api.types.is_integer_dtype(dt)):
                raise SchemaError(f"{name}: column '{col}' must be numeric (float), got {dt}")
            v = s.to_numpy(dtype=np.float64)
            if len(v) and not np.all(np.isfinite(v)):
                bad = int(np.flatnonzero(~np.isfinite(v))[0])
                raise SchemaError(f"{name}: column '{col}' holds a non-finite value "
                                  f"(first at row {bad})")
            out[col] = v
        elif kind == "i":
            if pd.api.types.is_bool_dtype(dt) or not pd.api.types.is_integer_dtype(dt):
                raise SchemaError(f"{name}: column '{col}' must be integer, got {dt}")
            out[col] = s.to_numpy(dtype=np.int64)
        elif kind == "b":
            if pd.api.types.is_bool_dtype(dt):
                out[col] = s.to_numpy(dtype=bool)
            elif pd.api.types.is_integer_dtype(dt):
                v = s.to_numpy()
                if len(v) and not np.all((v == 0) | (v == 1)):
                    raise SchemaError(f"{name}: column '{col}' must be bool or 0/1")
                out[col] = v.astype(bool)
            else:
                raise SchemaError(f"{name}: column '{col}' must be bool, got {dt}")
        else:  # pragma: no cover
            raise ValueError(kind)
    return out


def _read_table(path: str, schema: dict[str, str], name: str) -> pd.DataFrame:
    if not os.path.exists(path):
        raise SchemaError(f"{name}: file not found: {path}")
    if path.endswith(".csv"):
        df = pd.read_csv(path)
    else:
        df = pd.read_parquet(path)
    return validate_frame(df, schema, f"{name} ({path})")


def read_grains(path: str) -> pd.DataFrame:
    """grains.parquet -> DataFrame sorted by (t, id); x, y unwrapped (SI)."""
    df = _read_table(path, GRAINS, "grains")
    if df.duplicated(["t", "id"]).any():
        raise SchemaError(f"grains ({path}): duplicated (t, id) rows")
    if (df["r"] <= 0).any():
        raise SchemaError(f"grains ({path}): non-positive radius")
    return df.sort_values(["t", "id"], kind="stable").reset_index(drop=True)


def read_contacts(path: str) -> pd.DataFrame:
    """contacts.parquet -> DataFrame sorted by t. n unit normal 1->2, l branch 1->2,
    f = fn n + ft is the force exerted by grain 1 on grain 2 (fn > 0 repulsive)."""
    df = _read_table(path, CONTACTS, "contacts")
    nn = np.sqrt(df["nx"] ** 2 + df["ny"] ** 2 + df["nz"] ** 2)
    if len(df) and np.max(np.abs(nn - 1.0)) > 1e-6:
        raise SchemaError(f"contacts ({path}): normals (nx, ny, nz) are not unit vectors")
    return df.sort_values(["t"], kind="stable").reset_index(drop=True)


def read_fluid_profiles(path: str) -> pd.DataFrame:
    """fluid_profiles.parquet -> DataFrame sorted by (t, z)."""
    df = _read_table(path, FLUID, "fluid_profiles")
    return df.sort_values(["t", "z"], kind="stable").reset_index(drop=True)


def read_prep_history(path: str) -> pd.DataFrame:
    """Preparation record (Fig. 2): columns n_removed (int), nu (float)."""
    return _read_table(path, PREP, "prep_history")


def _read_json(path: str, required: tuple[str, ...], name: str) -> dict[str, Any]:
    if not os.path.exists(path):
        raise SchemaError(f"{name}: file not found: {path}")
    with open(path) as fh:
        meta = json.load(fh)
    missing = [k for k in required if k not in meta]
    if missing:
        raise SchemaError(f"{name} ({path}): missing key(s) {missing}; postproc needs "
                          f"{list(required)} (see docs/schema.md)")
    for k in required:
        try:
            float(meta[k])
        except (TypeError, ValueError):
            raise SchemaError(f"{name} ({path}): key '{k}' must be a number, got {meta[k]!r}")
    return meta


def read_run_json(path: str, required: tuple[str, ...] = RUN_REQUIRED) -> dict[str, Any]:
    """run.json -> dict; checks the keys postproc needs are present and numeric."""
    return _read_json(path, required, "run.json")


def read_bed_json(path: str) -> dict[str, Any]:
    return _read_json(path, BED_REQUIRED, "bed.json")


@dataclass
class Run:
    """One run folder: meta (run.json) and the raw tables (None when absent)."""
    path: str
    meta: dict[str, Any]
    grains: pd.DataFrame
    contacts: pd.DataFrame | None = None
    fluid: pd.DataFrame | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def d(self) -> float:
        return float(self.meta["d_mean"])

    @property
    def theta_deg(self) -> float:
        return float(self.meta["theta_deg"])

    @property
    def nu_0(self) -> float:
        return float(self.meta["nu_0"])


def load_run(folder: str, require_contacts: bool = False,
             require_fluid: bool = False) -> Run:
    """Read a run folder. grains.parquet and run.json are required; contacts and
    fluid profiles are read when present (or required by the flags)."""
    meta = read_run_json(os.path.join(folder, "run.json"))
    grains = read_grains(os.path.join(folder, "grains.parquet"))
    cpath = os.path.join(folder, "contacts.parquet")
    fpath = os.path.join(folder, "fluid_profiles.parquet")
    contacts = read_contacts(cpath) if (require_contacts or os.path.exists(cpath)) else None
    fluid = read_fluid_profiles(fpath) if (require_fluid or os.path.exists(fpath)) else None
    return Run(folder, meta, grains, contacts, fluid)


def raw_differences(folder_a: str, folder_b: str, approx,
                    tables=("grains", "fluid_profiles", "contacts"), check: bool = False) -> dict[str, float]:
    """Compare the raw tables of two runs of the same case (e.g. a resumed run against the
    uninterrupted one). Every table must have the same shape and columns in both folders,
    and every column not named in ``approx`` must be identical (sample times, ids, flags);
    returns the largest |a - b| of each column in ``approx`` over all tables. Raises
    :class:`SchemaError` naming the table and column that differ; with ``check``, ``approx``
    is a dict of tolerances and a column whose difference exceeds its tolerance also raises."""
    worst: dict[str, float] = {}
    names = set(approx)
    for name in tables:
        da = pd.read_parquet(os.path.join(folder_a, f"{name}.parquet"))
        db = pd.read_parquet(os.path.join(folder_b, f"{name}.parquet"))
        if da.shape != db.shape or list(da.columns) != list(db.columns):
            raise SchemaError(f"{name}: shape/columns {da.shape} {list(da.columns)} vs {db.shape} {list(db.columns)}")
        for col in da.columns:
            if col in names:
                worst[col] = max(worst.get(col, 0.0), float((da[col] - db[col]).abs().max()))
            elif not (da[col].to_numpy() == db[col].to_numpy()).all():
                raise SchemaError(f"{name}.{col}: differs between {folder_a} and {folder_b}")
    bad = {c: d for c, d in worst.items() if check and not d <= approx[c]}
    if bad:
        raise SchemaError("differences above tolerance: " + ", ".join(f"{c} {d:.3g} > {approx[c]:.3g}" for c, d in bad.items()))
    return worst
