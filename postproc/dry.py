"""Dry controls: does a bed tilted at once, without fluid, avalanche or stand?

A dry control is the immersed run with the fluid removed (cases/yade/avalanche.py
--set fluid=none: same bed, relaxation, instantaneous tilt at t = 0, contact law, buoyant
weight, sampling), so that its outcome is compared with the immersed run's of the same
bed and angle. Its verdict uses the criterion of the dry tilting test (cases/yade/
repose.py): the hold after the tilt is cut into quarters, and the bed **avalanches** when
the mean downslope centre-of-mass speed |v_x^cm| over the last quarter exceeds
v_flow = 0.01 sqrt(g d) and is not smaller than over the quarter before (a bed that only
slips after the tilt slows down); otherwise it **stands**. The hold must be at least
MIN_HOLD_S (a transient slip of the tilt decays within ~0.1 s; shorter records are
"undecided").

    python -m postproc.dry DRY_RECORD [DRY_RECORD ...] [--immersed RECORDS_DIR --set-up TAG] --out BASE

writes BASE.csv and BASE.json (one row per control: nu_0, theta, contact law, verdict,
the grain-level drag factor (0: none), the quarter speeds, the outcome of the analysis the
immersed runs get (postproc.failure: fails / stops / undecided, from the record's
summary.json), peak and final v_x^cm, eps_zx and nu at the end, cost) and, with
--immersed, the immersed outcome of the same bed and angle beside it (its record
nu<nu0>_th<theta>_<set-up>: summary.json's outcome, peak and final v_x^cm, final p_f(0)).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys

import numpy as np
import pandas as pd

from immersed.bedio import write_json

V_FLOW = 0.01        # x sqrt(g d): the dry tilting test's flow threshold (repose.py's repose_v_flow)
MIN_HOLD_S = 0.4     # a shorter hold cannot tell a transient slip from an avalanche
NAME = re.compile(r"nu(?P<nu>\d\.\d+)_th(?P<th>\d+(?:\.\d+)?)_dry_(?P<tag>.+)$")


def quarter_speeds(t, vx_cm) -> list[float]:
    """Mean |v_x^cm| over each quarter of the record [m/s]."""
    t, v = np.asarray(t, float), np.abs(np.asarray(vx_cm, float))
    edges = np.linspace(t[0], t[-1], 5)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        m = (t >= a) & (t <= b)
        out.append(float(v[m].mean()) if m.any() else float("nan"))
    return out


def verdict(t, vx_cm, g: float, d: float) -> str:
    """'avalanches', 'stands' or 'undecided' (module docstring)."""
    t = np.asarray(t, float)
    if len(t) < 8 or t[-1] - t[0] < MIN_HOLD_S * (1 - 1e-9):   # a run's clock sums dt: 0.4 s ends at 0.39999...
        return "undecided"
    q = quarter_speeds(t, vx_cm)
    v_flow = V_FLOW * math.sqrt(g * d)
    return "avalanches" if q[-1] > v_flow and q[-1] >= q[-2] else "stands"


def law_of(run: dict) -> str:
    """The contact law and the weight the grains carry (buoyant: (1 - rho_f / rho_s) g; a
    control with rho_f ~ 0 carries its full weight, like the dry tilting test)."""
    P = run["parameters"]
    w = 1.0 - P.get("rho_f", 1000.0) / P.get("rho_s", 2600.0)
    law = f"kn {P['kn']:.3g} N/m, gamma_n {P['gamma_n']:.3g}, mu_s {P['mu_s']:g}, weight {w:.3g} g"
    if P.get("base", "grains") == "wall":   # a flat frictional floor (--set base=wall)
        law += ", flat base"
    if P.get("dry_drag", 0.0) > 0:   # a grain-level drag (cases/yade/avalanche.py --set dry_drag=F)
        law += f", drag {P['dry_drag']:g} x the bed's ({run['derived']['dry_drag_nu']:.3g} Pa s)"
    return law


def summarise(folder: str) -> dict:
    """One dry control record (postproc.records of a fluid=none run) as a row."""
    run = json.load(open(os.path.join(folder, "run.json")))
    if run["parameters"].get("fluid", "lbm") != "none":
        raise ValueError(f"{folder}: not a dry control (run.json parameters.fluid = "
                         f"{run['parameters'].get('fluid', 'lbm')!r}, want 'none')")
    ts = pd.read_csv(os.path.join(folder, "timeseries.csv"))
    P = run["parameters"]
    d = float(run["d_mean"])
    q = quarter_speeds(ts.t, ts.vx_cm)
    sp = os.path.join(folder, "summary.json")
    s = json.load(open(sp)) if os.path.exists(sp) else {}
    return {**creep_outcome(s), "record": folder, "nu_0": float(run["nu_0"]), "theta_deg": float(run["theta_deg"]), "law": law_of(run),
            "kn": float(P["kn"]), "dry_drag": float(P.get("dry_drag", 0.0)), "verdict": verdict(ts.t, ts.vx_cm, P["g"], d), "t_end": float(ts.t.iloc[-1]),
            "vx_cm_quarters": q, "vx_cm_peak": float(ts.vx_cm.abs().max()), "vx_cm_end": float(ts.vx_cm.iloc[-1]),
            "eps_zx_end": float(ts.eps_zx.iloc[-1]), "nu_end": float(ts.nu.iloc[-1]),
            "v_flow": V_FLOW * math.sqrt(P["g"] * d),
            "wall_per_simulated_s": run.get("wall_per_simulated_s"),
            "git_commit": run.get("versions", {}).get("git_commit")}


def outcome_of(fails) -> str:
    """The failure analysis' outcome (postproc.failure, summary.json 'fails': 1, 0 or None)."""
    if fails is None or (isinstance(fails, float) and math.isnan(fails)):
        return "undecided"
    return "fails" if fails else "stops"


def creep_outcome(summary: dict) -> dict:
    """The control analysed as the immersed runs are (postproc.failure on its record): fails,
    stops or undecided, with the trigger and stop times. This is the outcome to read for a
    control with a grain-level drag, whose speeds the drag caps below the dry verdict's
    v_flow: a bed creeping steadily under the drag is not standing."""
    if not summary:
        return {"creep_outcome": None}
    return {"creep_outcome": outcome_of(summary.get("fails")), "t_trig": summary.get("t_trig"),
            "t_stop": summary.get("t_stop")}


def immersed_row(records: str, set_up: str, nu_0: float, theta: float) -> dict:
    """The immersed record of the same bed and angle: its outcome and speeds (empty when absent)."""
    name = f"nu{nu_0:.2f}_th{theta:g}_{set_up}"
    folder = os.path.join(records, name)
    if not os.path.exists(os.path.join(folder, "summary.json")):
        return {"immersed_record": None}
    s = json.load(open(os.path.join(folder, "summary.json")))
    ts = pd.read_csv(os.path.join(folder, "timeseries.csv"))
    out = outcome_of(s.get("fails")).replace("stops", "arrests")
    return {"immersed_record": folder, "immersed_outcome": out, "immersed_t_end": float(ts.t.iloc[-1]),
            "immersed_vx_cm_peak": float(ts.vx_cm.abs().max()), "immersed_vx_cm_end": float(ts.vx_cm.iloc[-1]),
            "immersed_eps_zx_end": float(ts.eps_zx.iloc[-1]),
            "immersed_p_f0_end": float(ts.p_f0.iloc[-1]) if "p_f0" in ts else None}


def table(folders, immersed: str | None = None, set_up: str | None = None) -> pd.DataFrame:
    rows = []
    for f in folders:
        r = summarise(f)
        if immersed:
            r |= immersed_row(immersed, set_up, r["nu_0"], r["theta_deg"])
        rows.append(r)
    df = pd.DataFrame(rows)
    return df.sort_values(["kn", "theta_deg", "nu_0"], ignore_index=True) if len(df) else df


def dry_angles(df: pd.DataFrame) -> pd.DataFrame:
    """Per bed and contact law: the largest angle at which the instantaneous dry tilt stands
    and the smallest at which it avalanches (the instantaneous-tilt dry angle lies between)."""
    rows = []
    for (nu, law), g in df.groupby(["nu_0", "law"]):
        st = g[g.verdict == "stands"].theta_deg
        av = g[g.verdict == "avalanches"].theta_deg
        rows.append({"nu_0": nu, "law": law, "stands_up_to_deg": float(st.max()) if len(st) else None,
                     "avalanches_from_deg": float(av.min()) if len(av) else None})
    return pd.DataFrame(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m postproc.dry", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("records", nargs="+", help="dry control records (postproc.records of fluid=none runs)")
    ap.add_argument("--immersed", default=None, help="folder of the immersed records (e.g. records/paper/grid)")
    ap.add_argument("--set-up", default=None, help="the immersed records' set-up tag (e.g. eta0.0025_c6_rs0.03)")
    ap.add_argument("--out", required=True, help="output base: BASE.csv, BASE.json")
    a = ap.parse_args(argv)
    if a.immersed and not a.set_up:
        print("postproc.dry: error: --immersed needs --set-up", file=sys.stderr)
        return 2
    try:
        df = table(a.records, a.immersed, a.set_up)
    except (OSError, KeyError, ValueError) as e:
        print(f"postproc.dry: error: {e}", file=sys.stderr)
        return 2
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    flat = df.assign(vx_cm_quarters=df.vx_cm_quarters.map(lambda q: " ".join(f"{v:.4g}" for v in q)))
    flat.to_csv(a.out + ".csv", index=False)
    write_json(a.out + ".json", {"controls": json.loads(df.to_json(orient="records")),
                                 "dry_angles": json.loads(dry_angles(df).to_json(orient="records")),
                                 "criterion": __doc__.split("\n\n")[1].replace("\n", " ")})
    for r in df.itertuples():
        print(f"dry: nu_0 {r.nu_0:.3f} theta {r.theta_deg:g} ({r.law}): {r.verdict}, v_x^cm by quarter "
              + ", ".join(f"{v:.2e}" for v in r.vx_cm_quarters) + " m/s"
              + (f"; immersed: {r.immersed_outcome}" if "immersed_outcome" in df and isinstance(
                  getattr(r, "immersed_outcome", None), str) else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
