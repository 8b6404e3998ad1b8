"""Dry tilting test: the start angle of a bed and the stop angle of the material (the
angle of repose theta_r of Eqs. 41/42).

The bed (common bed format) is loaded without fluid, with the contact law of the run
profile, and the gravity is rotated in steps of `repose_step_deg`, starting at
`repose_start_deg`. Each angle is held for `repose_hold_s`; the bed "flows" at an angle
when the mean speed of the mobile grains over the last quarter of the hold exceeds
`repose_v_flow` sqrt(g d) and is not slowing down (a bed that only settles after a step
slows down: creep after an increment decays within a few sqrt(d/g) ~ 8 ms; a hold that
ends above v_flow but slowing is extended by quarters until it stops or stops slowing).

1. Start angle (of this bed, its packing and history): the mid-point between the last
   angle at rest and the first flowing angle, half the step as its uncertainty
   (theta_start_deg, theta_start_err_deg).
2. Stop angle (of the material: a flowing bed has forgotten its preparation), with
   `repose_stop` true (default): the flowing bed is tilted `repose_stop_overshoot_deg`
   above its start angle and held `repose_stop_develop_s` so that the flow develops, then
   the slope is lowered by `repose_step_deg` per hold until the bed stops (the last quarter
   of a hold below v_flow). theta_stop_deg is the mid-point between the last flowing and
   the first stopped angle (half the step as its uncertainty); null when the bed still
   flows at `repose_stop_min_deg`.
theta_r_deg, the angle Eqs. 41/42 use, is the stop angle when it was measured, else the
start angle (``theta_r_from`` says which). Dry: grains carry their full weight (the angle
of repose of rigid frictional grains does not depend on g; the immersed runs use the
buoyant weight). Before the first tilt the bed is relaxed, untilted, under this contact
law (yadescene.relax), so that no stored overlap kicks the grains.

    yade -n -x cases/yade/repose.py --bed BED.parquet --profile quick --out DIR [--set repose_step_deg=0.5]

Writes DIR/repose.json (theta_r_deg, theta_r_err_deg, the history of every angle held,
parameters, versions) atomically; nothing else.
"""
import argparse
import math
import os
import sys
import time
from pathlib import Path



def die(msg):
    print(f"repose.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


ap = argparse.ArgumentParser(prog="repose.py", description=__doc__,
                             formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--bed", required=True, help="bed file (.parquet, .csv or .json of the common bed format)")
ap.add_argument("--profile", default="smoke", help="parameter set (immersed/profiles/run): contact law, dt")
ap.add_argument("--out", required=True, help="output folder (repose.json)")
ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a parameter")
args = ap.parse_args(sys.argv[1:])

from immersed import runparams

TILT = {"repose_start_deg": 10.0, "repose_step_deg": 1.0, "repose_max_deg": 40.0, "repose_hold_s": 0.1,
        "repose_v_flow": 0.01, "repose_stop": True, "repose_stop_overshoot_deg": 2.0,
        "repose_stop_develop_s": 0.2, "repose_stop_min_deg": 0.0}
TILT_RANGES = {"repose_start_deg": (0, 45, True), "repose_step_deg": (0, 10, False),
               "repose_max_deg": (0, 60, False), "repose_hold_s": (0, 100, False), "repose_v_flow": (0, 1, False),
               "repose_stop_overshoot_deg": (0, 20, True), "repose_stop_develop_s": (0, 100, True),
               "repose_stop_min_deg": (0, 45, True)}
P = runparams.load(args.profile, args.set, die, extra=TILT, ranges=TILT_RANGES)
if P["repose_max_deg"] <= P["repose_start_deg"]:
    die(f"repose_max_deg = {P['repose_max_deg']} must be > repose_start_deg = {P['repose_start_deg']}")

import numpy as np  # noqa: E402
from immersed import bedio, provenance
from immersed import runsetup, yadescene

bed, meta = runsetup.load_bed(args.bed, die)
runsetup.check_time_step(bed, P, die)
d = meta["d_mean"]
v_flow = P["repose_v_flow"] * math.sqrt(P["g"] * d)

from yade import O
from yade import config as yade_config
from yade.wrapper import ForceResetter, NewtonIntegrator

yadescene.build_scene(bed, meta, P, meta["z_base"] + meta["H_s"] + 40 * d)
newton = NewtonIntegrator(damping=0.0, gravity=(0, 0, -P["g"]))
O.engines = [ForceResetter(), *yadescene.contact_engines(), newton]
O.dt = P["dt_dem"]
relax_steps, relax_ub, relax_kn = yadescene.relax(P["g"], P, die, kn_from=meta.get("preparation", {}).get("kn"))   # at rest under this contact law before tilting
mobile = [b for b in O.bodies if b.dynamic]


def mean_speed():
    return float(np.mean([b.state.vel.norm() for b in mobile]))


def hold(theta_deg):
    """Hold the bed at theta for repose_hold_s; mean speeds per quarter of the hold. A hold
    that ends above v_flow but slowing down (an avalanche that may stop) is extended by
    quarters, up to 8 more, until the bed stops (< v_flow) or no longer slows down."""
    th = math.radians(theta_deg)
    newton.gravity = (P["g"] * math.sin(th), 0.0, -P["g"] * math.cos(th))
    n = max(4, int(round(P["repose_hold_s"] / O.dt)))
    q, speeds = n // 4, []

    def quarter():
        s = 0.0
        for _ in range(8):                     # 8 speed samples per quarter
            O.run(max(1, q // 8), True)
            s += mean_speed()
        speeds.append(s / 8)

    for _ in range(4):
        quarter()
    for _ in range(8):
        if not (v_flow < speeds[-1] < speeds[-2]):
            break
        quarter()
    return speeds


def flowing(q):
    """Sustained flow: the last quarter above v_flow and not slower than the one before."""
    return q[-1] > v_flow and q[-1] >= q[-2]


out = Path(args.out)
t0 = time.time()
history, theta_rest, theta_flow = [], None, None
theta = P["repose_start_deg"]
while theta <= P["repose_max_deg"] + 1e-9:
    q = hold(theta)
    flows = flowing(q)
    history.append({"theta_deg": theta, "mean_speed_quarters": q, "flows": bool(flows), "t": O.time})
    print(f"repose: theta = {theta:.2f} deg, mean speed by quarter {', '.join(f'{v:.2e}' for v in q)} m/s"
          f" -> {'flows' if flows else 'rest'} (v_flow {v_flow:.2e} m/s), wall {time.time() - t0:.0f} s", flush=True)
    if flows:
        theta_flow = theta
        break
    theta_rest = theta
    theta = round(theta + P["repose_step_deg"], 9)
if theta_flow is None:
    die(f"no sustained flow up to repose_max_deg = {P['repose_max_deg']} deg: raise it")
if theta_rest is None:
    die(f"the bed already flows at repose_start_deg = {P['repose_start_deg']} deg: lower it")

# 2. stop angle: develop the flow above the start angle, then lower the slope until it stops
theta_still, theta_stopped, stop_history = None, None, []
if P["repose_stop"]:
    theta = round(theta_flow + P["repose_stop_overshoot_deg"], 9)
    th = math.radians(theta)
    newton.gravity = (P["g"] * math.sin(th), 0.0, -P["g"] * math.cos(th))
    O.run(max(1, int(round(P["repose_stop_develop_s"] / O.dt))), True)
    stop_history.append({"theta_deg": theta, "develop_s": P["repose_stop_develop_s"], "mean_speed": mean_speed(),
                         "t": O.time})
    print(f"repose: flow developed at {theta:.2f} deg for {P['repose_stop_develop_s']} s, mean speed "
          f"{mean_speed():.2e} m/s", flush=True)
    while theta >= P["repose_stop_min_deg"] - 1e-9:
        q = hold(theta)
        stopped = q[-1] < v_flow
        stop_history.append({"theta_deg": theta, "mean_speed_quarters": q, "flows": not stopped, "t": O.time})
        print(f"repose: lowering, theta = {theta:.2f} deg, mean speed by quarter {', '.join(f'{v:.2e}' for v in q)}"
              f" m/s -> {'stopped' if stopped else 'flows'}, wall {time.time() - t0:.0f} s", flush=True)
        if stopped:
            theta_stopped = theta
            break
        theta_still = theta
        theta = round(theta - P["repose_step_deg"], 9)
stop_ok = theta_stopped is not None and theta_still is not None

commit = provenance.code_version()
res = {
    "status": "done", "bed": str(args.bed), "profile": args.profile, "nu_0": meta["nu_0"],
    "theta_start_deg": 0.5 * (theta_rest + theta_flow), "theta_start_err_deg": 0.5 * (theta_flow - theta_rest),
    "theta_rest_deg": theta_rest, "theta_flow_deg": theta_flow, "v_flow": v_flow,
    "theta_stop_deg": 0.5 * (theta_still + theta_stopped) if stop_ok else None,
    "theta_stop_err_deg": 0.5 * (theta_still - theta_stopped) if stop_ok else None,
    "theta_still_flowing_deg": theta_still, "theta_stopped_deg": theta_stopped,
    "stop_note": "" if stop_ok else ("repose_stop is false" if not P["repose_stop"] else
                                     "the flow stopped at the first lowered angle (raise repose_stop_overshoot_deg)"
                                     if theta_stopped is not None else
                                     f"still flowing at repose_stop_min_deg = {P['repose_stop_min_deg']} deg"),
    "criterion": "mean speed of mobile grains over the last quarter of the hold > repose_v_flow sqrt(g d) "
                 "and not smaller than over the quarter before (holds ending above v_flow but slowing down "
                 "are extended by up to 8 quarters)",
    "history": history, "stop_history": stop_history, "parameters": P, "dry": True,
    "pre_relaxation": {"steps": relax_steps, "unbalanced": relax_ub, "kn_stages": relax_kn},
    "versions": {"yade": yade_config.version, "git_commit": commit}, "wall_time_s": time.time() - t0,
}
res |= ({"theta_r_deg": res["theta_stop_deg"], "theta_r_err_deg": res["theta_stop_err_deg"], "theta_r_from": "stop"}
        if stop_ok else
        {"theta_r_deg": res["theta_start_deg"], "theta_r_err_deg": res["theta_start_err_deg"], "theta_r_from": "start"})
out.mkdir(parents=True, exist_ok=True)
bedio.write_json(out / "repose.json", res)
print(f"repose: start angle {res['theta_start_deg']:.2f} +- {res['theta_start_err_deg']:.2f} deg, stop angle "
      + (f"{res['theta_stop_deg']:.2f} +- {res['theta_stop_err_deg']:.2f} deg" if stop_ok else f"n/a ({res['stop_note']})")
      + f"; theta_r = {res['theta_r_deg']:.2f} deg ({res['theta_r_from']}) ({out / 'repose.json'})")
