"""The common bed format of the project, and the geometry used to measure a bed.

Pure Python + numpy/pandas/pyarrow (no YADE import): every backend (YADE, LIGGGHTS,
OpenFOAM) and postproc reads beds with this module.

A bed is two files side by side, written atomically (temporary file + rename):

``bed_nu0.XX.parquet``  one row per grain, SI units, bed frame (flat floor at z = 0,
                        x and y wrapped into [0, L_x) and [0, L_y)):

    id     int64    0..N-1, fixed (base) grains first, then mobile grains by height
    x,y,z  float64  centre [m]
    r      float64  radius [m]
    fixed  bool     True for the immobile grains of the rough base

``bed_nu0.XX.json``     the bed's metadata; required keys (REQUIRED_KEYS):
    L_x, L_y [m]   periodic cell size; z_base [m] top of the rough layer (max z + r over
    fixed grains); H_s [m] bed thickness above z_base (bed surface z_surface = z_base + H_s,
    every mobile grain has its centre at or below z_surface and its top above z_base; a
    few mobile grains nestle in the hollows of the base with their centre below z_base); nu_0 packing fraction of the
    bed (solid volume of mobile grains in the slab z_base..z_surface, exact sphere-slab
    intersections, divided by L_x L_y H_s); N_mobile, N_fixed; d_mean [m]; seed;
    preparation {...} the parameters of the preparation; code_version (git describe).
"""
from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np

FORMAT = "immersed-avalanches-bed/1"
COLUMNS = ["id", "x", "y", "z", "r", "fixed"]
REQUIRED_KEYS = ["L_x", "L_y", "z_base", "H_s", "nu_0", "N_mobile", "N_fixed", "d_mean",
                 "seed", "preparation", "code_version"]


# ---------------------------------------------------------------- geometry
def volume_below(z, r, c):
    """Volume of the sphere(s) of centre height z and radius r lying below the plane
    z = c (exact spherical-cap formula V = pi h^2 (3 r - h) / 3, h = clip(c - z + r, 0, 2 r)).
    Vectorised over z, r (and c)."""
    z = np.asarray(z, dtype=float)
    r = np.asarray(r, dtype=float)
    h = np.clip(np.asarray(c, dtype=float) - (z - r), 0.0, 2.0 * r)
    return math.pi * h * h * (3.0 * r - h) / 3.0


def sphere_slab_volume(z, r, z_lo, z_hi):
    """Exact volume of each sphere (centre height z, radius r) inside the slab
    z_lo <= z' <= z_hi. Independent of x, y (the slab is unbounded laterally)."""
    if not z_hi >= z_lo:
        raise ValueError(f"sphere_slab_volume: z_hi = {z_hi} must be >= z_lo = {z_lo}")
    return volume_below(z, r, z_hi) - volume_below(z, r, z_lo)


def slab_packing_fraction(z, r, L_x, L_y, z_lo, z_hi):
    """Solid fraction of the slab z_lo..z_hi of a periodic L_x x L_y cell holding the
    spheres (z, r): sum of exact sphere-slab volumes / (L_x L_y (z_hi - z_lo))."""
    if not z_hi > z_lo:
        raise ValueError(f"slab_packing_fraction: z_hi = {z_hi} must be > z_lo = {z_lo}")
    return float(np.sum(sphere_slab_volume(z, r, z_lo, z_hi)) / (L_x * L_y * (z_hi - z_lo)))


def bed_packing_fraction(grains, meta):
    """Packing fraction of a bed: mobile grains only, slab z_base .. z_base + H_s."""
    mob = grains[~grains["fixed"].to_numpy(dtype=bool)]
    return slab_packing_fraction(mob["z"].to_numpy(), mob["r"].to_numpy(), meta["L_x"], meta["L_y"],
                                 meta["z_base"], meta["z_base"] + meta["H_s"])


# ---------------------------------------------------------------- names
def bed_stem(nu_0):
    """File stem of the bed of target packing fraction nu_0: bed_nu0.56, bed_nu0.625
    (two decimals, three where the third is not zero)."""
    s = f"{nu_0:.3f}"
    return "bed_nu" + (s[:-1] if s.endswith("0") else s)


# ---------------------------------------------------------------- atomic writes
def atomic_write(path, write):
    """Write `path` atomically: `write(tmp)` writes a temporary file in the same folder,
    which is renamed onto `path` only if `write` returns; on any error the temporary
    file is removed and `path` is left untouched."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".tmp-{path.name}-")
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_json(path, obj):
    def w(tmp):
        with open(tmp, "w") as f:
            json.dump(obj, f, indent=1, sort_keys=False)
            f.write("\n")
    atomic_write(path, w)


def write_text(path, text):
    """A text file, atomically."""
    def w(tmp):
        with open(tmp, "w") as f:
            f.write(text)
    atomic_write(path, w)


def write_table(path, df):
    """DataFrame -> parquet (or csv, by suffix), atomically."""
    path = Path(path)
    if path.suffix == ".csv":
        atomic_write(path, lambda tmp: df.to_csv(tmp, index=False))
    else:
        atomic_write(path, lambda tmp: df.to_parquet(tmp, index=False))


# ---------------------------------------------------------------- bed files
def _grains_frame(grains):
    import pandas as pd
    df = pd.DataFrame({c: grains[c] for c in COLUMNS}) if not isinstance(grains, pd.DataFrame) else grains[COLUMNS].copy()
    df["id"] = df["id"].astype("int64")
    for c in "xyzr":
        df[c] = df[c].astype("float64")
    df["fixed"] = _fixed_flags(df["fixed"])
    return df


def _fixed_flags(col):
    """The fixed column as booleans: bool, 0/1 or true/false (any case); any other value (e.g.
    'yes', which pandas' astype(bool) would take as True) raises ValueError naming it."""
    import pandas as pd
    if col.dtype == bool:
        return col
    if pd.api.types.is_numeric_dtype(col):
        bad, flags = ~col.isin([0, 1]), col == 1
    else:
        low = col.astype(str).str.strip().str.lower()
        bad, flags = ~low.isin(["0", "1", "true", "false"]), low.isin(["1", "true"])
    if bad.any():
        k = int(bad.to_numpy().argmax())
        v = col.iloc[k]
        raise ValueError(f"bed: column fixed holds {v.item() if hasattr(v, 'item') else v!r} (row {k}): "
                         f"must be true/false or 1/0")
    return flags.astype(bool)


def check_bed(grains, meta):
    """Raise ValueError naming the first inconsistency of a bed (columns, keys, counts,
    ids, radii, grains outside the cell or the bed)."""
    missing = [c for c in COLUMNS if c not in grains.columns]
    if missing:
        raise ValueError(f"bed: missing columns {missing} (need {COLUMNS})")
    if not isinstance(meta, dict):
        raise ValueError(f"bed: the json must be an object with keys {REQUIRED_KEYS}, got {type(meta).__name__}")
    missing = [k for k in REQUIRED_KEYS if k not in meta]
    if missing:
        raise ValueError(f"bed: missing json keys {missing} (need {REQUIRED_KEYS})")
    for k in ("L_x", "L_y", "z_base", "H_s", "nu_0", "d_mean"):
        v = meta[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
            raise ValueError(f"bed: json key {k} must be a finite number, got {v!r}")
    for k in ("N_mobile", "N_fixed"):
        if isinstance(meta[k], bool) or not isinstance(meta[k], int):
            raise ValueError(f"bed: json key {k} must be an integer, got {meta[k]!r}")
    if "format" in meta and meta["format"] != FORMAT:
        raise ValueError(f"bed: format {meta['format']!r} is not {FORMAT!r}")
    for c in ("x", "y", "z", "r"):
        if not np.all(np.isfinite(grains[c].to_numpy(dtype=float))):
            raise ValueError(f"bed: column {c} holds a non-finite value (row {int(np.argmin(np.isfinite(grains[c])))})")
    fixed = grains["fixed"].to_numpy(dtype=bool)
    if int(fixed.sum()) != meta["N_fixed"] or int((~fixed).sum()) != meta["N_mobile"]:
        raise ValueError(f"bed: N_fixed/N_mobile = {meta['N_fixed']}/{meta['N_mobile']} but the table has "
                         f"{int(fixed.sum())}/{int((~fixed).sum())}")
    if not np.array_equal(np.sort(grains["id"].to_numpy()), np.arange(len(grains))):
        raise ValueError("bed: ids must be 0..N-1, each once")
    if not (grains["r"] > 0).all():
        raise ValueError("bed: every radius r must be > 0")
    for c, L in (("x", meta["L_x"]), ("y", meta["L_y"])):
        v = grains[c].to_numpy()
        if not ((v >= 0) & (v < L)).all():
            raise ValueError(f"bed: {c} must lie in [0, {L}) (wrapped into the periodic cell)")
    zm, rm = grains["z"].to_numpy()[~fixed], grains["r"].to_numpy()[~fixed]
    if zm.size and (zm.max() > (meta["z_base"] + meta["H_s"]) * (1 + 1e-12)):
        raise ValueError(f"bed: mobile grain centres must lie at or below z_base + H_s = {meta['z_base'] + meta['H_s']}")
    if zm.size and (zm + rm).min() <= meta["z_base"]:
        raise ValueError(f"bed: a mobile grain lies wholly below z_base = {meta['z_base']} (fell through the base)")


def check_nu_0(grains, meta, tol=1e-6):
    """The json's nu_0 must be the packing fraction of its own grains (bed_packing_fraction,
    to `tol`): a json copied from another bed, or cell sizes L_x, L_y, H_s that are not the
    grains' (a cell twice too wide holds the grains in half of it), give another value.
    Raises ValueError naming both numbers."""
    nu = bed_packing_fraction(grains, meta)
    if not abs(nu - float(meta["nu_0"])) <= tol:
        raise ValueError(f"bed: json nu_0 = {float(meta['nu_0']):.6f} but its grains fill {nu:.6f} of the slab "
                         f"L_x x L_y x H_s = {meta['L_x']:.4g} x {meta['L_y']:.4g} x {meta['H_s']:.4g} m "
                         f"(the json does not describe these grains)")


def write_bed(folder, stem, grains, meta):
    """Write `<folder>/<stem>.parquet` and `<folder>/<stem>.json` atomically (the table
    first, the json last: a json is present only if its table is complete)."""
    folder = Path(folder)
    df = _grains_frame(grains)
    meta = dict(meta)
    meta.setdefault("format", FORMAT)
    check_bed(df, meta)
    write_table(folder / f"{stem}.parquet", df)
    write_json(folder / f"{stem}.json", meta)
    return folder / f"{stem}.parquet", folder / f"{stem}.json"


def read_bed(path):
    """Read a bed from its .parquet, .csv or .json path (or stem); returns (grains, meta)."""
    import pandas as pd
    p = Path(path)
    stem = p.with_suffix("") if p.suffix in (".parquet", ".csv", ".json") else p
    meta = json.loads(Path(f"{stem}.json").read_text())
    if Path(f"{stem}.parquet").exists():
        df = pd.read_parquet(f"{stem}.parquet")
    elif Path(f"{stem}.csv").exists():
        df = pd.read_csv(f"{stem}.csv")
    else:
        raise FileNotFoundError(f"bed: no {stem}.parquet or {stem}.csv next to {stem}.json")
    df = _grains_frame(df)
    check_bed(df, meta)
    return df, meta
