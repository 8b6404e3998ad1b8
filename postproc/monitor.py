"""Progress of an avalanche run, running or finished: the observables of postproc (the same code
the workflow's analysis uses) from what the run has written so far.

    python3 cases/yade/monitor.py RUN_DIR [--every 0.05] [--csv FILE]

A finished run (RUN_DIR/run.json with status done, any backend) is read from its raw outputs.
A running or interrupted avalanche.py run is read from its checkpoint: checkpoint/run.json (the
inputs, written when the run starts) and the sample parts of checkpoint/parts/, which are
written at every checkpoint (every checkpoint_every simulated seconds), so the table ends at the
last checkpoint, not at the current time. A finished run resumed towards a later t_end is read
from its checkpoint as soon as that is ahead of the outputs.

Prints one line every --every simulated seconds (and the last sample): t [s], v_x^cm [m/s],
the centre-of-mass displacement x_cm [um], the packing fraction nu, the shear strain eps_zx,
tan psi and the excess pore pressure at the base p_f(0) [Pa]; then the creep regime, the
outcome (fails / arrests / undecided), t_trig, t_fail and tan psi+ (postproc.failure) and the
largest |p_f(0)|, all computed as the workflow's analyse_run computes them
(postproc.run_summary.analyse). On a run still going, read the outcome as provisional.
--csv FILE also writes the whole series.
"""
from __future__ import annotations

import argparse
import glob
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from immersed.bedio import atomic_write

from postproc import observables as O
from postproc import schema
from postproc.run_summary import analyse


class MonitorError(Exception):
    pass


def read_progress(run_dir):
    """(meta, grains, fluid or None, source) of a run folder; source 'outputs' (finished) or
    'checkpoint' (running / interrupted). Raises MonitorError naming what is missing."""
    run = Path(run_dir)
    if not run.is_dir():
        raise MonitorError(f"RUN_DIR {run}: not a folder")
    done = run / "run.json"
    if done.exists():
        fin = json.loads(done.read_text())
        state = run / "checkpoint" / "state.json"
        # a finished run resumed towards a later t_end: its checkpoint is ahead of the outputs
        resumed = state.exists() and float(json.loads(state.read_text()).get("t", 0.0)) > float(fin.get("t_end", 0.0)) + 1e-9
        if fin.get("status") == "done" and not resumed:
            r = schema.load_run(str(run))
            return r.meta, r.grains, r.fluid, "outputs"
    inputs = run / "checkpoint" / "run.json"
    if not inputs.exists():
        raise MonitorError(f"RUN_DIR {run}: neither run.json (status done) nor checkpoint/run.json "
                           "(written by avalanche.py when a run starts)")
    meta = schema.read_run_json(str(inputs))

    def parts(kind):
        files = sorted(glob.glob(str(run / "checkpoint" / "parts" / f"{kind}.*.parquet")))
        frames = [pd.read_parquet(f) for f in files]
        frames = [f for f in frames if len(f)]
        return pd.concat(frames, ignore_index=True) if frames else None

    grains = parts("grains")
    if grains is None or grains["t"].nunique() < 2:
        raise MonitorError(f"RUN_DIR {run}: fewer than 2 grain samples in checkpoint/parts/ "
                           "(parts are written at the first checkpoint: wait for checkpoint_every of simulated time)")
    return meta, grains, parts("fluid"), "checkpoint"


def progress(meta, grains, fluid, path=""):
    """Time series and trigger dict exactly as the workflow's analysis computes them
    (postproc.run_summary.analyse), plus x_cm_um, the mean downslope displacement of the
    mobile grains since the first sample (um)."""
    ts, trig = analyse(schema.Run(str(path), meta, grains, None, fluid))
    ts = ts.copy()
    xc = O.mobile(grains).groupby("t")["x"].mean()
    ts["x_cm_um"] = (np.interp(ts["t"], xc.index, xc.values) - xc.values[0]) * 1e6
    return ts, trig


def every_rows(ts, every):
    """Rows at multiples of `every` (the nearest sample to each) and the last row."""
    t = ts["t"].to_numpy()
    marks = np.arange(t[0], t[-1] + 0.5 * every, every)
    idx = sorted(set(int(np.argmin(np.abs(t - m))) for m in marks) | {len(t) - 1})
    return ts.iloc[idx]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--every", type=float, default=0.05, help="simulated seconds between printed lines (> 0)")
    ap.add_argument("--csv", default="", help="also write the whole time series here")
    a = ap.parse_args(argv)
    if not a.every > 0:
        print(f"monitor.py: error: --every = {a.every} s must be > 0", file=sys.stderr)
        return 2
    try:
        meta, grains, fluid, source = read_progress(a.run_dir)
    except (MonitorError, schema.SchemaError) as e:
        print(f"monitor.py: error: {e}", file=sys.stderr)
        return 2
    ts, trig = progress(meta, grains, fluid, a.run_dir)
    cols = ["t", "vx_cm", "x_cm_um", "nu", "eps_zx", "tan_psi"] + (["p_f0"] if "p_f0" in ts else [])
    print(f"{a.run_dir}: {source}, theta {meta['theta_deg']} deg, nu_0 {float(meta['nu_0']):.4f}, "
          f"eta {meta['eta']} Pa s, samples to t = {ts['t'].iloc[-1]:.4f} s of t_end {meta.get('t_end')}")
    print(every_rows(ts, a.every)[cols].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    pmax = f", max |p_f(0)| {np.abs(ts['p_f0']).max():.1f} Pa" if "p_f0" in ts else ""
    outcome = {1.0: "fails", 0.0: "arrests"}.get(trig["fails"], "undecided")
    print(f"regime {trig['regime']}, {outcome}: t_trig {trig['t_trig']:.4g} s, t_fail {trig['t_fail']:.4g} s, "
          f"tan_psi+ {trig['tan_psi_plus']:.3g}{pmax}")
    if a.csv:
        atomic_write(a.csv, lambda tmp: ts.to_csv(tmp, index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
