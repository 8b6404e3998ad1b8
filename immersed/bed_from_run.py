"""A bed file from a snapshot of a run: the grains of a run's raw output (grains.parquet, any
backend) at one sampled time, written in the common bed format (bedio.py), so that a bed as a
run left it (crept, dilated) can be tilted dry (repose.py) or run again at another angle.

    python3 cases/yade/bed_from_run.py RUN_DIR --out DIR [--stem NAME] [--t T] [--keep-geometry]

RUN_DIR holds grains.parquet and run.json (whose `bed` names the bed the run started from: its
metadata are kept, with the preparation, and completed by `source_run`). The snapshot is the
sample nearest to T (default: the last one). x and y are wrapped into the periodic cell; H_s
becomes the height of the highest mobile centre above z_base (the bed has dilated) and nu_0
its packing fraction in the slab z_base .. z_base + H_s (bedio.bed_packing_fraction). Velocities
are not kept (a bed is at rest by definition: the case scripts relax it before tilting).
--keep-geometry keeps the original bed's H_s and z_surface instead (nu_0 is then the
packing fraction in that slab): with --t 0 the bed is the run's relaxed state at t = 0 in
the run's own fluid domain (the height of the fluid follows H_s), which another backend
started with --set pre_relax=false continues from the same state (figure S1).
Writes DIR/NAME.parquet and DIR/NAME.json atomically (NAME default: bed_<run folder>_t<T>).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from immersed import bedio


def snapshot_bed(grains, bed_meta, t=None, source=None, keep_geometry=False):
    """(table, meta) of the bed formed by the grains sampled nearest to time t (None: the last
    sample); keep_geometry: H_s and z_surface of bed_meta (else of the snapshot). Raises
    ValueError naming the problem (no samples, t outside the sampled range, a sample with
    another number of grains than the bed; write_bed's check_bed does the rest)."""
    if len(grains) == 0:
        raise ValueError("grains: no samples")
    times = np.unique(grains["t"].to_numpy())
    if t is None:
        ts = times[-1]
    else:
        half = 0.5 * (times[-1] - times[0]) / max(len(times) - 1, 1)
        if not (times[0] - half <= t <= times[-1] + half):
            raise ValueError(f"--t = {t} s is outside the sampled range [{times[0]}, {times[-1]}] s")
        ts = times[np.argmin(np.abs(times - t))]
    s = grains[grains["t"] == ts].sort_values("id").reset_index(drop=True)
    n = bed_meta["N_fixed"] + bed_meta["N_mobile"]
    if len(s) != n:
        raise ValueError(f"grains at t = {ts} s: {len(s)} grains, the bed has {n}")
    meta = dict(bed_meta)
    table = s[bedio.COLUMNS].copy()
    for c, L in (("x", meta["L_x"]), ("y", meta["L_y"])):
        v = np.mod(table[c].to_numpy(), L)
        table[c] = np.where(v >= L, 0.0, v)   # mod can round up to L itself
    if not keep_geometry:
        mob = ~table["fixed"].to_numpy(dtype=bool)
        meta["H_s"] = float(table["z"].to_numpy()[mob].max() - meta["z_base"])
        meta["z_surface"] = meta["z_base"] + meta["H_s"]
    meta["nu_0"] = bedio.bed_packing_fraction(table, meta)
    meta["source_run"] = {**(source or {}), "t": float(ts), "geometry": "kept" if keep_geometry else "snapshot"}
    return table, meta


def main(argv=None):
    ap = argparse.ArgumentParser(prog="bed_from_run.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", help="run folder (grains.parquet, run.json)")
    ap.add_argument("--out", required=True, help="output folder of the bed")
    ap.add_argument("--stem", help="file stem (default bed_<run folder>_t<T>)")
    ap.add_argument("--t", type=float, help="time of the snapshot [s] (default: the last sample)")
    ap.add_argument("--bed", help="the bed the run started from (default: run.json's `bed`)")
    ap.add_argument("--keep-geometry", action="store_true",
                    help="keep the bed's H_s and z_surface (a t = 0 state for another backend)")
    a = ap.parse_args(argv)

    def die(msg):
        print(f"bed_from_run.py: error: {msg}", file=sys.stderr)
        sys.exit(2)

    run = Path(a.run_dir)
    if not (run / "grains.parquet").is_file():
        die(f"{run / 'grains.parquet'} not found (a finished run's raw output)")
    bed_path = a.bed
    if bed_path is None:
        if not (run / "run.json").is_file():
            die(f"{run / 'run.json'} not found: give the original bed with --bed")
        bed_path = json.loads((run / "run.json").read_text()).get("bed")
    try:
        _, bed_meta = bedio.read_bed(bed_path)
    except (OSError, ValueError, TypeError) as e:
        die(f"bed {bed_path}: {e}")
    import pandas as pd
    grains = pd.read_parquet(run / "grains.parquet")
    try:
        table, meta = snapshot_bed(grains, bed_meta, a.t, {"run": str(run), "bed": str(bed_path)},
                                   keep_geometry=a.keep_geometry)
        stem = a.stem or f"bed_{run.name}_t{meta['source_run']['t']:.3f}"
        out = Path(a.out)
        out.mkdir(parents=True, exist_ok=True)
        p, j = bedio.write_bed(out, stem, table, meta)
    except ValueError as e:
        die(str(e))
    print(f"bed_from_run.py: {p} (t = {meta['source_run']['t']:.4f} s, nu_0 = {meta['nu_0']:.4f}, "
          f"H_s = {meta['H_s']:.6g} m)")


if __name__ == "__main__":
    main()
