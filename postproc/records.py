"""Reduced per-run records: what the analysis of a run needs, small enough to commit
(a few MB per run), made from its raw outputs (docs/schema.md).

    python -m postproc.records RUN_DIR OUT_DIR

OUT_DIR gets, atomically (temporary folder renamed at the end):

| file | content |
| --- | --- |
| `run.json` | the run's run.json, unchanged (inputs, derived numbers, versions) |
| `timeseries.csv` | run_summary.analyse's time series: t, eps_dot_zx, eps_dot_zz, eps_zx, eps_zz, tan_psi, vx_cm, vx_mid, nu, h_surface, p_f0, I_mid, I_top (a record without I_top: run_summary.I_top_series from I_mid and z_top) |
| `summary.json` | run_summary.summary (regime, outcome, t_trig, t_fail, tan psi+, <R>, t_c, Eq. 23 check, ...) and the failure rules' parameters |
| `grain_profiles.parquet` | observables.profiles on 4 d slices every d: t, z, z_mean, nu, vx, vy, vz |
| `fluid_profiles.parquet` | the raw fluid profiles (one row per lattice layer per sample), values in single precision |
| `contact_series.csv` | per contact sample: t, Z, n_contacts, a_c, theta_c, theta_sigma, mu, sigma_zz |
| `snapshot.parquet` | Fig. 3's numbers at its default time (figures.fig03.snapshot): every grain, the strongest contacts, p_f(z) |

The raw grains and contacts files (every grain and contact at every sample) are not kept.

    python -m postproc.records --refresh RECORD_DIR [RECORD_DIR ...]

rewrites the summary.json of existing records from their own files with the current
failure rules (after a change of postproc/failure.py: the figures and the report always
recompute the analysis on load, the summary.json beside them then agrees with them).

`load_record(OUT_DIR)` reads a record back as a `schema.Run` whose analysis is the
record's: the time series, the failure analysis recomputed from it, the slice profiles
and the contact series. The figures accept it wherever they accept a run folder
(`figures._common.as_run`); Fig. 3 at its default time only (the record's snapshot).
"""
from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile

import numpy as np

from immersed.bedio import write_json

from . import failure, run_summary, schema
from . import observables as ob

__all__ = ["reduce_run", "refresh_summary", "is_record", "load_record", "load_any", "RECORD_FILES"]

RECORD_FILES = ("run.json", "timeseries.csv", "summary.json", "grain_profiles.parquet")   # always written


def _clean(x):
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return float(x) if np.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


def _fluid_single(fluid):
    """The fluid profiles with their values (p_f, velocities, solid fraction) in single
    precision (7 significant digits; t and z stay double, they are the keys): a third less
    to commit, the largest part of a record."""
    keys = ("t", "z")
    return fluid.astype({c: np.float32 for c in fluid.columns if c not in keys
                         and np.issubdtype(fluid[c].dtype, np.floating)})


def reduce_run(run_dir: str, out_dir: str) -> dict:
    """Write the reduced record of run_dir into out_dir (module docstring); returns the summary."""
    run = schema.load_run(run_dir)
    ts, _ = run_summary.analyse(run)
    summ = _summary(run, os.path.abspath(run_dir))
    parent = os.path.dirname(os.path.abspath(out_dir))
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=".record.", dir=parent)
    try:
        shutil.copyfile(os.path.join(run_dir, "run.json"), os.path.join(tmp, "run.json"))
        ts.to_csv(os.path.join(tmp, "timeseries.csv"), index=False)
        write_json(os.path.join(tmp, "summary.json"), _clean(summ))
        from .figures import _common, fig03
        _common.fine_profiles(run).to_parquet(os.path.join(tmp, "grain_profiles.parquet"), index=False)
        if run.fluid is not None:
            _fluid_single(run.fluid).to_parquet(os.path.join(tmp, "fluid_profiles.parquet"), index=False,
                                                compression="zstd")
        if run.contacts is not None and len(run.contacts):
            ob.contact_series(run.contacts, run.grains, run.meta).to_csv(os.path.join(tmp, "contact_series.csv"),
                                                                        index=False)
        fig03.snapshot(run).to_parquet(os.path.join(tmp, "snapshot.parquet"), index=False)
        if os.path.isdir(out_dir):
            shutil.rmtree(out_dir)
        os.replace(tmp, out_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return summ


def refresh_summary(folder: str) -> dict:
    """Rewrite the summary.json of the record ``folder`` from its files with the current
    failure rules (the 'source' it names is kept); returns the new summary."""
    path = os.path.join(folder, "summary.json")
    run = load_record(folder)
    with open(path) as fh:
        source = json.load(fh).get("source")
    summ = _summary(run, source)
    write_json(path, _clean(summ))
    return summ


def _summary(run, source) -> dict:
    """summary.json's content: run_summary.summary, the failure rules and the raw run's folder."""
    return run_summary.summary(run) | {"rules": failure.RULES.as_dict(), "source": source}


def is_record(folder: str) -> bool:
    """A reduced record (its files, no raw grains file)."""
    return all(os.path.isfile(os.path.join(folder, f)) for f in RECORD_FILES) and \
        not os.path.exists(os.path.join(folder, "grains.parquet"))


def load_record(folder: str) -> schema.Run:
    """A record as a Run without raw grains or contacts (grains = contacts = None); its
    analysis cache holds the record's time series and the failure analysis of it
    (run_summary.analyse returns them), the slice profiles (every d) and the contact series."""
    import pandas as pd
    if not is_record(folder):
        raise FileNotFoundError(f"{folder}: not a reduced record (needs {', '.join(RECORD_FILES)}, no grains.parquet)")
    meta = schema.read_run_json(os.path.join(folder, "run.json"))
    fpath = os.path.join(folder, "fluid_profiles.parquet")
    fluid = schema.read_fluid_profiles(fpath) if os.path.exists(fpath) else None
    run = schema.Run(folder, meta, None, None, fluid)
    ts = pd.read_csv(os.path.join(folder, "timeseries.csv"))
    run.extra["_analysis"] = {"ts": ts, "info": failure.analyse_failure(ts, meta, failure.RULES)}
    cpath = os.path.join(folder, "contact_series.csv")
    spath = os.path.join(folder, "snapshot.parquet")
    run.extra["record"] = {"grain_profiles": pd.read_parquet(os.path.join(folder, "grain_profiles.parquet")),
                           "contact_series": pd.read_csv(cpath) if os.path.exists(cpath) else None,
                           "snapshot": pd.read_parquet(spath) if os.path.exists(spath) else None}
    return run


def load_any(folder: str) -> schema.Run:
    """A run folder with raw outputs (schema.load_run) or a reduced record (load_record)."""
    return load_record(folder) if is_record(folder) else schema.load_run(folder)


def _report(folder: str, s: dict) -> None:
    print(f"records: {folder}: regime {s['regime']}, fails {s['fails']}, t_trig {s['t_trig']}, t_fail {s['t_fail']}")


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["--refresh"] and len(args) > 1:
        for folder in args[1:]:
            _report(folder, refresh_summary(folder))
        sys.exit(0)
    if len(args) != 2 or args[0].startswith("-"):
        print("usage: python -m postproc.records RUN_DIR OUT_DIR | --refresh RECORD_DIR [RECORD_DIR ...]",
              file=sys.stderr)
        sys.exit(2)
    _report(args[1], reduce_run(args[0], args[1]))
