"""Numerical checks of the production set-up: a check run against the run it differs from
in one numerical choice (lattice velocity, resolution, contact stiffness, ...), on the time
window both cover.

    python -m postproc.checks records/paper/checks/pairs.yaml --out results/paper/checks/checks

The pairs file lists ``check``, ``baseline`` (run folders or reduced records, relative to the
file's folder) and ``what`` (a sentence). Per pair, over t in [0, T], T the shorter of the two
t_end: the deepest base pore pressure min p_f(z=0) and its time, the largest centre-of-mass
velocity max v_x^cm, and at T the shear strain eps_zx and the change of packing fraction
nu(T) - nu(0); each as check, baseline and the relative difference (check - baseline) /
|baseline|. ``differs`` names the run parameters that differ (physics and numerics; not
t_end, sampling, checkpointing or threads), so a pair that differs in more than it says shows.

Outputs: OUT.csv (one row per pair and quantity) and OUT.md (the same as a table).
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np
import pandas as pd
import yaml

from immersed.bedio import atomic_write, write_text

from . import run_summary
from .records import load_any

__all__ = ["window_numbers", "differing_parameters", "compare", "main", "NOT_COMPARED"]

# run parameters that do not change the physics of the window
NOT_COMPARED = {"t_end", "sample_grains", "sample_fluid", "sample_contacts", "checkpoint_every",
                "checkpoint_wall_s", "progress_wall_s", "threads"}
QUANTITIES = [("p_f0_min_Pa", "min p_f(z=0) (Pa)"), ("t_p_f0_min_s", "time of min p_f(z=0) (s)"),
              ("vx_cm_max_m_s", "max v_x^cm (m/s)"), ("eps_zx_T", "eps_zx at T"), ("dnu_T", "nu(T) - nu(0)")]


def window_numbers(ts: pd.DataFrame, T: float) -> dict:
    """The compared numbers of one time series (postproc.run_summary.analyse's) over t <= T."""
    w = ts[ts["t"] <= T + 1e-9]
    out = {"vx_cm_max_m_s": float(w["vx_cm"].max()), "eps_zx_T": float(w["eps_zx"].iloc[-1]),
           "dnu_T": float(w["nu"].iloc[-1] - w["nu"].iloc[0])}
    if "p_f0" in w:
        k = int(np.argmin(w["p_f0"].to_numpy(float)))
        out |= {"p_f0_min_Pa": float(w["p_f0"].iloc[k]), "t_p_f0_min_s": float(w["t"].iloc[k])}
    else:
        out |= {"p_f0_min_Pa": np.nan, "t_p_f0_min_s": np.nan}
    return out


def differing_parameters(a: dict, b: dict) -> dict:
    """{name: (a's value, b's value)} of the run parameters (run.json 'parameters') that
    differ, NOT_COMPARED left out; a parameter one run lacks reads as its value before it
    existed (immersed.runident.ADDED_PARAMETERS), else None."""
    from immersed.runident import ADDED_PARAMETERS
    pa, pb = ({**ADDED_PARAMETERS, **r.get("parameters", {})} for r in (a, b))
    return {k: (pa.get(k), pb.get(k)) for k in sorted(set(pa) | set(pb))
            if k not in NOT_COMPARED and pa.get(k) != pb.get(k)}


def compare(check, baseline, what: str = "") -> pd.DataFrame:
    """One row per quantity (QUANTITIES) of a check run against its baseline (Run objects)."""
    ts_c, _ = run_summary.analyse(check)
    ts_b, _ = run_summary.analyse(baseline)
    T = float(min(ts_c["t"].iloc[-1], ts_b["t"].iloc[-1]))
    c, b = window_numbers(ts_c, T), window_numbers(ts_b, T)
    diff = "; ".join(f"{k} {u} vs {v}" for k, (u, v) in differing_parameters(check.meta, baseline.meta).items())
    rows = []
    for key, label in QUANTITIES:
        rel = (c[key] - b[key]) / abs(b[key]) if b[key] != 0 and np.isfinite(b[key]) else np.nan
        rows.append({"check": os.path.basename(os.path.normpath(check.path)),
                     "baseline": os.path.basename(os.path.normpath(baseline.path)), "what": what, "T_s": T,
                     "quantity": key, "label": label, "check_value": c[key], "baseline_value": b[key],
                     "rel_diff": rel, "differs": diff})
    return pd.DataFrame(rows)


def markdown(tab: pd.DataFrame) -> str:
    L = ["| check | against | window | quantity | check | baseline | (check - baseline) / abs(baseline) |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in tab.itertuples():
        rel = f"{100 * r.rel_diff:+.0f} %" if np.isfinite(r.rel_diff) else "-"
        L.append(f"| {r.what} | {r.baseline} | 0-{r.T_s:.3g} s | {r.label} | {r.check_value:.4g} | "
                 f"{r.baseline_value:.4g} | {rel} |")
    L += [""] + [f"- {w}: the runs differ in {d}" for w, d in tab.groupby("what", sort=False)["differs"].first().items()]
    return "\n".join(L) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m postproc.checks", description=__doc__.split("\n\n")[0])
    ap.add_argument("pairs", help="YAML list of {check, baseline, what}")
    ap.add_argument("--out", required=True, help="output base: OUT.csv and OUT.md")
    a = ap.parse_args(argv)
    try:
        with open(a.pairs) as fh:
            pairs = yaml.safe_load(fh)
        if not isinstance(pairs, list) or not all(isinstance(p, dict) and {"check", "baseline"} <= set(p)
                                                  for p in pairs):
            raise ValueError("must be a list of mappings with keys check, baseline (and what)")
    except (OSError, ValueError, yaml.YAMLError) as e:
        print(f"checks: error: {a.pairs}: {str(e).splitlines()[0]}", file=sys.stderr)
        return 2
    base = os.path.dirname(os.path.abspath(a.pairs))
    tabs = []
    for p in pairs:
        c, b = (os.path.normpath(os.path.join(base, p[k])) for k in ("check", "baseline"))
        missing = [f for f in (c, b) if not os.path.isdir(f)]
        if missing:
            print(f"checks: {p.get('what', p['check'])}: skipped, no run folder {missing[0]}", file=sys.stderr)
            continue
        tabs.append(compare(load_any(c), load_any(b), p.get("what", "")))
    if not tabs:
        print(f"checks: error: {a.pairs}: none of its pairs has both run folders", file=sys.stderr)
        return 2
    tab = pd.concat(tabs, ignore_index=True)
    d = os.path.dirname(a.out)
    if d:
        os.makedirs(d, exist_ok=True)
    atomic_write(a.out + ".csv", lambda tmp: tab.to_csv(tmp, index=False))
    md = markdown(tab)
    write_text(a.out + ".md", md)
    print(md, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
