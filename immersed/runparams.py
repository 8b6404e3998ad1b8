"""Run parameters of every backend: a profile file plus --set overrides, range-checked.

    P = runparams.load("smoke", ["t_end=0.05"], die, extra=REPOSE_DEFAULTS)

Profiles are immersed/profiles/run/<profile>.yaml (paper = the paper's values; quick,
smoke = documented scalings); the preparation profiles are in profiles/prepare, the
OpenFOAM backend's own parameters in profiles/openfoam. `extra` adds script-specific parameters with their defaults (e.g.
the tilting protocol of repose.py); they may be overridden by --set like the others.
Every error goes through `die(message)` (one line, names the parameter and its range).
"""
import argparse
import math
from pathlib import Path

import yaml

PROFILES = Path(__file__).resolve().parent / "profiles"   # prepare/, run/, openfoam/
RUN_PROFILES = PROFILES / "run"

# parameter: (low, high, inclusive low) -- physical ranges, SI
RANGES = {
    "d_over_dx": (1, 100, False), "lattice_velocity": (0, math.inf, False), "H_f_extra_d": (0, 1000, False),
    "rho_f": (0, math.inf, False), "eta": (0, math.inf, False), "rho_s": (0, math.inf, False),
    "g": (0, math.inf, True), "mu_s": (0, 10, True), "kn": (0, math.inf, False), "gamma_n": (0, math.inf, True),
    "kt_over_kn": (0, 10, True), "gamma_t": (0, math.inf, True), "dt_dem": (0, 1, False), "t_end": (0, 1e3, False),
    "sample_grains": (0, 1e3, False), "sample_fluid": (0, 1e3, False),
    "sample_contacts": (0, 1e3, False), "checkpoint_every": (0, 1e3, False),
    "progress_wall_s": (0, 1e9, False), "threads": (1, 1024, True), "radius_shift_dx": (-0.5, 0.5, True),
    "dry_drag": (0, 1e3, True)}


def known_profiles():
    return sorted(p.stem for p in RUN_PROFILES.glob("*.yaml"))


INT_KEYS = ("threads",)      # parameters that must be whole numbers


def _convert(k, old, v, die):
    """--set value v of parameter k, whose profile value is `old`: booleans only as true/false,
    numbers finite (1e400 is refused, not taken as inf), INT_KEYS whole numbers."""
    if isinstance(old, bool):
        if v.strip().lower() not in ("true", "false"):
            die(f"--set {k}={v}: {k} must be true or false")
        return v.strip().lower() == "true"
    if isinstance(old, (int, float)):
        try:
            new = float(v)
        except (TypeError, ValueError):
            die(f"--set {k}={v}: {k} must be a number")
        if not math.isfinite(new):
            die(f"--set {k}={v}: {k} must be a finite number")
        if k in INT_KEYS and not new.is_integer():
            die(f"--set {k}={v}: {k} must be a whole number")
        return int(new) if isinstance(old, int) and new.is_integer() else new
    return yaml.safe_load(v)


def require_lbm_fluid(P, die):
    """The LIGGGHTS and OpenFOAM drivers: the dry control (fluid none, and with it a flat
    base or a grain-level drag) is a YADE run."""
    if P["fluid"] != "lbm":
        die(f"fluid = {P['fluid']}: the dry control (fluid none) runs in YADE only (cases/yade/avalanche.py)")


def load(profile, sets, die, extra=None, ranges=None):
    """Parameters of `profile` with the KEY=VALUE overrides `sets`, checked against RANGES
    (and `ranges` for the `extra` parameters)."""
    prof_file = RUN_PROFILES / f"{profile}.yaml"
    if not prof_file.exists():
        die(f"--profile = '{profile}' is not one of {known_profiles()}")
    P = dict(extra or {})
    P.update(yaml.safe_load(prof_file.read_text()))
    for kv in sets:
        if "=" not in kv:
            die(f"--set '{kv}' must be KEY=VALUE")
        k, v = kv.split("=", 1)
        if k not in P:
            die(f"--set: unknown parameter '{k}' (known: {', '.join(sorted(P))})")
        P[k] = _convert(k, P[k], v, die)
    for k, (lo, hi, incl) in {**RANGES, **(ranges or {})}.items():
        v = P[k]
        if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                and (v >= lo if incl else v > lo) and v <= hi):
            die(f"{k} = {v} must be in {'[' if incl else '('}{lo}, {hi}]")
    if P.get("fluid", "lbm") not in ("lbm", "none"):
        die(f"fluid = {P['fluid']} must be lbm (the LBM fluid) or none (a dry control)")
    if P.get("dry_drag", 0.0) > 0 and P.get("fluid", "lbm") != "none":
        die(f"dry_drag = {P['dry_drag']:g} needs fluid = none (the grain-level drag of a dry control); "
            f"with fluid = {P.get('fluid', 'lbm')} it must be 0")
    if P.get("base", "grains") not in ("grains", "wall"):
        die(f"base = {P['base']} must be grains (the bed's fixed grains) or wall (a flat frictional floor)")
    if P.get("base", "grains") == "wall" and P.get("fluid", "lbm") != "none":
        die(f"base = wall needs fluid = none (a dry control): the fluid's no-slip floor is the bed's floor under "
            f"its fixed grains; with fluid = {P.get('fluid', 'lbm')} the base must be grains")
    if P["collision"] not in ("TRT", "BGK"):
        die(f"collision = {P['collision']} must be TRT or BGK")
    if P.get("links_per_node") and P.get("interpolated"):
        die("links_per_node = true needs interpolated = false (the per-node links are half-way bounce-back; "
            "BFL runs in the separate pass)")
    return P


def avalanche_args(doc, argv, die, resume_help="continue from the last checkpoint in --out"):
    """The command line every backend's avalanche.py shares (--bed --profile --theta --out
    --set --resume), parsed from argv; --theta checked to lie in [0, 45) deg."""
    ap = argparse.ArgumentParser(prog="avalanche.py", description=doc,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bed", required=True, help="bed file (.parquet, .csv or .json of the common bed format)")
    ap.add_argument("--profile", default="smoke", help="parameter set: paper, quick or smoke")
    ap.add_argument("--theta", type=float, required=True, help="tilt angle [deg], 0 <= theta < 45")
    ap.add_argument("--out", required=True, help="run folder")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a profile parameter")
    ap.add_argument("--resume", action="store_true", help=resume_help)
    args = ap.parse_args(argv)
    if not 0 <= args.theta < 45:
        die(f"--theta = {args.theta} must be in [0, 45) degrees")
    return args
