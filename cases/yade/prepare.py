"""Dry preparation of the beds of the study (docs/physics.md section 4), YADE.

    yade -n -x cases/yade/prepare.py --profile quick --out results/quick/beds \
         [--nu0 0.56 0.57 ... 0.63] [--seed 1] [--set margin_d=7 ...]

1. Periodic cell L_x = L_y = L, a flat floor (z = 0) carrying one layer of immobile grains
   (a random dense 2D packing, area fraction `base_area_fraction`, each grain touching
   the floor). A gas of grains (diameters uniform in [d_min, 1.33 d_min], mean d_mean)
   falls under gravity with ZERO friction onto the base -> dense packing. The drop lasts at
   least `drop_min_time` (a frictionless packing keeps compacting for several fall times:
   smoke bulk nu 0.629 at t = 0.2 s, 0.637 from t = 0.25 s on), then until the MEAN
   unbalanced-force ratio < `drop_tol` (the max ratio of a frictionless packing never
   settles: surface grains keep rolling).
2. Friction mu_s is switched on (grain-grain, grain-base, also on existing contacts), the
   packing relaxed; then, repeatedly, one randomly chosen mobile grain with its centre in
   the bed slab (z_base, z_base + H_s] is removed and the packing relaxed to equilibrium.
   Equilibrium criterion: max over grains of |resultant force incl. gravity| / mean contact
   force (YADE unbalancedForce(useMaxForce=True)) < `relax_tol`, tested every
   `check_every` steps after at least `relax_min_steps` steps (a removal makes the
   neighbours of the hole lose a contact, so the criterion sees every perturbation
   immediately; the mean-based ratio would not). After `relax_max_steps` the step is
   taken as it is and flagged converged = False in the removal curve.
   The packing fraction nu (bed cut at the nominal H_s, see below) is recorded against
   the number of grains removed: removal_curve.parquet / .csv.
3. For each requested nu_0, the bed is the state at the removal step where nu reaches
   nu_0, with every mobile grain whose centre is above z_base + H_s removed. Because one
   grain is a step of ~V_grain / (L^2 H_s) in nu (0.0007 at paper size, several 1e-3 at
   smoke size), H_s may be moved by at most `H_s_tol_d` d around the nominal value, and
   the neighbouring removal steps considered, to bring the bed's nu within `nu_accuracy`
   of nu_0 (the bed of the removal step closest to the crossing and the smallest shift of
   H_s is taken among those within accuracy); a bed further than `nu_tolerance` from its
   target is an error.

Contact law: linear spring-dashpot (docs/physics.md section 2) = YADE ViscElMat + Law2_ScGeom_ViscElPhys_Basic,
per-material kn, ks, cn, cs are twice the per-contact values (YADE combines materials in
series). Preparation is dry and quasi-static: the per-contact stiffness kn is scaled down
from the paper's 1e6 N/m with kappa = kn / (sigma_zz d_mean) >= 1e4 checked (sigma_zz =
dry weight stress of the dropped packing at the base, the largest in the preparation),
gamma_n scaled with sqrt(kn) (same restitution as the paper's pair), kt = 0.8 kn,
gamma_t = 0. dt = contact duration of the lightest pair / `dt_per_contact`. NewtonIntegrator
(Cundall) damping `damping_drop` during the drop, `damping_relax` during the relaxations.

Bad input (unknown profile, nu_0 outside the profile's range or not reached, negative
seed, output parent missing, ...) -> one line `prepare.py: error: ...` on stderr, exit 2,
nothing written. All outputs are written at the end, atomically.
"""
import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

from immersed import bedio, provenance
from immersed.runparams import PROFILES

import numpy as np  # noqa: E402
if os.environ.get("PREP_DUMP"):   # diagnostics: dump the Python stacks and exit after PREP_DUMP s
    import faulthandler
    faulthandler.dump_traceback_later(int(os.environ["PREP_DUMP"]), exit=True)

PROG = "prepare.py"
PROFILE_DIR = PROFILES / "prepare"
PROFILE_KEYS = {  # key: (type, check, meaning)
    "L_d": (float, lambda v: 2 <= v <= 40, "cell side L / d_mean, 2..40"),
    "H_s_d": (float, lambda v: 2 <= v <= 200, "bed thickness H_s / d_mean, 2..200"),
    "H_s_tol_d": (float, lambda v: 0 <= v <= 2, "allowed shift of H_s / d_mean, 0..2"),
    "margin_d": (float, lambda v: 1 <= v <= 200, "packing height dropped above z_base + H_s / d_mean, 1..200"),
    "d_mean": (float, lambda v: v > 0, "mean diameter [m], > 0"),
    "d_ratio": (float, lambda v: 1 <= v <= 3, "d_max / d_min, 1..3"),
    "rho_s": (float, lambda v: v > 0, "grain density [kg/m3], > 0"),
    "g": (float, lambda v: v > 0, "gravity [m/s2], > 0"),
    "mu_s": (float, lambda v: 0 <= v <= 2, "friction coefficient, 0..2"),
    "kn": (float, lambda v: v > 0, "per-contact normal stiffness [N/m], > 0"),
    "kt_over_kn": (float, lambda v: 0 <= v <= 2, "k_t / k_n, 0..2"),
    "kn_paper": (float, lambda v: v > 0, "paper k_n [N/m] for the damping scaling"),
    "gamma_n_paper": (float, lambda v: v >= 0, "paper gamma_n [N s/m] at kn_paper"),
    "kappa_min": (float, lambda v: v > 0, "smallest allowed kappa"),
    "dt_per_contact": (float, lambda v: v >= 10, "contact duration / dt, >= 10"),
    "damping_drop": (float, lambda v: 0 <= v < 1, "Newton damping during the drop, 0..1"),
    "damping_relax": (float, lambda v: 0 <= v < 1, "Newton damping during relaxations, 0..1"),
    "base_area_fraction": (float, lambda v: 0.3 <= v <= 0.84, "2D area fraction of the base layer, 0.3..0.84"),
    "gas_spacing": (float, lambda v: 1.01 <= v <= 3, "gas lattice spacing / d_max, 1.01..3"),
    "nu_guess": (float, lambda v: 0.4 <= v <= 0.74, "packing fraction used to size the drop"),
    "relax_tol": (float, lambda v: 0 < v < 1, "max unbalanced-force ratio at equilibrium"),
    "check_every": (int, lambda v: v >= 1, "steps between equilibrium checks, >= 1"),
    "relax_min_steps": (int, lambda v: v >= 0, "steps before the first check, >= 0"),
    "relax_max_steps": (int, lambda v: v >= 1, "cap of the steps of one relaxation"),
    "drop_max_steps": (int, lambda v: v >= 1, "cap of the steps of the drop"),
    "drop_min_time": (float, lambda v: v >= 0, "shortest frictionless drop [s] (compaction goes on after the fall)"),
    "drop_tol": (float, lambda v: 0 < v < 1, "end of the drop: mean unbalanced-force ratio"),
    "nu_stop": (float, lambda v: 0.3 <= v <= 0.7, "removal stops once nu <= nu_stop"),
    "max_removals": (int, lambda v: v >= 1, "cap of the number of removals"),
    "nu_range": (list, lambda v: len(v) == 2 and 0.3 <= v[0] < v[1] <= 0.74, "[lo, hi] of allowed targets"),
    "nu_default": (list, lambda v: len(v) >= 1, "default targets"),
    "nu_accuracy": (float, lambda v: 0 < v <= 0.01, "wanted |nu - nu_0|"),
    "nu_tolerance": (float, lambda v: 0 < v <= 0.02, "largest accepted |nu - nu_0|"),
}


LOCKED = []   # the --out folder once this process holds its lock (fail() removes it if nothing else is in it)


def fail(msg):
    sys.stderr.write(f"{PROG}: error: {msg}\n")
    sys.stderr.flush()
    for folder in LOCKED:
        if set(os.listdir(folder)) <= {".lock"}:
            import shutil
            shutil.rmtree(folder, ignore_errors=True)
    sys.exit(2)


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage block
        fail(message)


def available_profiles():
    return sorted(p.stem for p in PROFILE_DIR.glob("*.yaml"))


def load_profile(name, overrides=()):
    """The profile's parameters, with --set KEY=VALUE overrides applied before the checks."""
    import yaml
    path = PROFILE_DIR / f"{name}.yaml"
    if not path.is_file():
        fail(f"--profile = {name!r} unknown; allowed: {', '.join(available_profiles())}")
    prof = yaml.safe_load(path.read_text()) or {}
    for item in overrides:
        k, eq, v = item.partition("=")
        if not eq or k not in PROFILE_KEYS:
            fail(f"--set {item!r}: unknown parameter {k!r}; allowed: KEY=VALUE with KEY one of "
                 f"{', '.join(PROFILE_KEYS)}")
        prof[k] = yaml.safe_load(v)
    for k, (typ, ok, meaning) in PROFILE_KEYS.items():
        if k not in prof:
            fail(f"profile {name}: key {k} missing ({meaning})")
        v = prof[k]
        try:
            v = [float(x) for x in v] if typ is list else typ(v)
        except (TypeError, ValueError, OverflowError):
            fail(f"profile {name}: {k} = {prof[k]!r} is not a {typ.__name__} ({meaning})")
        if typ in (float, int, list) and not all(math.isfinite(x) for x in (v if typ is list else [v])):
            fail(f"profile {name}: {k} = {prof[k]!r} must be a finite number ({meaning})")
        if not ok(v):
            fail(f"profile {name}: {k} = {v} out of range; allowed: {meaning}")
        prof[k] = v
    prof["name"] = name
    return prof




# ----------------------------------------------------------------- arguments
ap = Parser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--profile", default="quick", help=f"parameter set ({', '.join(available_profiles())})")
ap.add_argument("--out", required=True, help="output folder (created; its parent must exist)")
ap.add_argument("--nu0", type=float, nargs="+", default=None, help="target packing fractions (default: the profile's)")
ap.add_argument("--seed", type=int, default=1, help="random seed, >= 0")
ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                help="override a parameter of the profile (repeatable), e.g. --set margin_d=7")
ap.add_argument("--quiet", action="store_true", help="less progress output")
ap.add_argument("--trace", type=int, default=0, help="print the relaxation state every TRACE steps (diagnostics)")
args = ap.parse_args(sys.argv[1:])

P = load_profile(args.profile, args.set)
if args.seed < 0:
    fail(f"--seed = {args.seed} must be >= 0")
targets = sorted(set(round(v, 6) for v in (args.nu0 if args.nu0 is not None else P["nu_default"])))
lo, hi = P["nu_range"]
for v in targets:
    if not lo <= v <= hi:
        fail(f"--nu0 = {v} outside the allowed range [{lo}, {hi}] of profile {P['name']}")
    if abs(round(v, 3) - v) > 1e-9:
        fail(f"--nu0 = {v} has more than 3 decimals; allowed: at most 3 (beds are named by nu_0, "
             f"{bedio.bed_stem(v)} would hold another target's name)")
out = Path(args.out)
if not out.parent.is_dir():
    fail(f"--out = {args.out}: parent folder {out.parent} does not exist")
if out.exists() and not out.is_dir():
    fail(f"--out = {args.out} exists and is not a folder")
if P["nu_stop"] > min(targets) - P["nu_accuracy"] and P["nu_stop"] > lo:
    pass  # nu_stop is lowered below to min(targets) - margin when needed
# one preparation at a time per folder (a second one, e.g. another seed into the same folder,
# fails at once naming the holder's pid instead of overwriting its beds)
from immersed import runident  # noqa: E402
created = not out.exists()
runident.lock_folder(out, fail)
if created:
    LOCKED.append(out)

# ----------------------------------------------------------------- derived numbers
d = P["d_mean"]
d_min = 2 * d / (1 + P["d_ratio"])
d_max = P["d_ratio"] * d_min
r_min, r_max = d_min / 2, d_max / 2
d3_mean = (d_max ** 4 - d_min ** 4) / (4 * (d_max - d_min)) if d_max > d_min else d ** 3
V_mean = math.pi / 6 * d3_mean
L = P["L_d"] * d
H_s = P["H_s_d"] * d
H_tol = P["H_s_tol_d"] * d
rho = P["rho_s"]
g = P["g"]
kn = P["kn"]
kt = P["kt_over_kn"] * kn
gamma_n = P["gamma_n_paper"] * math.sqrt(kn / P["kn_paper"])
m_min = rho * math.pi / 6 * d_min ** 3
m_red = m_min / 2
omega2 = kn / m_red - (gamma_n / (2 * m_red)) ** 2
if omega2 <= 0:
    fail(f"profile {P['name']}: gamma_n = {gamma_n} overdamps the lightest pair (kn = {kn})")
t_contact = math.pi / math.sqrt(omega2)
dt = t_contact / P["dt_per_contact"]
nu_stop = min(P["nu_stop"], min(targets) - 2 * P["nu_tolerance"])
rng = np.random.default_rng(args.seed)

# Drop sizing: enough grains to fill z_base .. z_base + H_s + margin at nu_guess.
N_drop = int(math.ceil(P["nu_guess"] * L * L * (H_s + P["margin_d"] * d) / V_mean))
sigma_zz = N_drop * rho * V_mean * g / (L * L)   # dry weight stress at the base
kappa = kn / (sigma_zz * d)
if kappa < P["kappa_min"]:
    fail(f"profile {P['name']}: kappa = kn/(sigma_zz d) = {kappa:.3g} < kappa_min = {P['kappa_min']:g}; raise kn")


def log(*a):
    if not args.quiet:
        print(*a, flush=True)


# ----------------------------------------------------------------- rough base (numpy)
def base_layer():
    """Random dense 2D packing of disks in the periodic L x L square (overlap removal by
    repeated pairwise pushes), radii from the grain distribution."""
    phi = P["base_area_fraction"]
    r2_mean = (r_max ** 3 - r_min ** 3) / (3 * (r_max - r_min)) if r_max > r_min else r_min ** 2
    n = max(1, int(round(phi * L * L / (math.pi * r2_mean))))
    r = rng.uniform(r_min, r_max, n)
    # a few dozen disks can draw an area fraction well above phi, up to 2D jamming (~0.84: the
    # smoke profile's seed 4 drew 0.842 and never separated): drop the last disks while it exceeds
    # phi by more than half a mean disk. Draws that did not exceed it are unchanged (the paper
    # beds of seeds 1 and 2 drew 0.802 and 0.788).
    while len(r) > 1 and (math.pi * (r ** 2).sum() - phi * L * L) > 0.5 * math.pi * r2_mean:
        r = r[:-1]
    n = len(r)
    xy = rng.uniform(0, L, (n, 2))
    for it in range(20000):
        dxy = xy[:, None, :] - xy[None, :, :]
        dxy -= L * np.round(dxy / L)
        dist = np.sqrt((dxy ** 2).sum(-1))
        np.fill_diagonal(dist, np.inf)
        ov = (r[:, None] + r[None, :]) - dist
        if ov.max() <= 1e-9 * d:
            break
        ov = np.where(ov > 0, ov, 0.0)
        push = (ov / (2 * dist) * 1.05)[:, :, None] * dxy
        xy = (xy + push.sum(1)) % L
    else:
        fail(f"profile {P['name']}: base_area_fraction = {phi} too dense for a 2D random packing; lower it")
    return xy, r


def gas(n_grains, z0):
    """Grains on a jittered cubic lattice of spacing >= gas_spacing d_max above z0."""
    a = P["gas_spacing"] * d_max
    nxy = max(1, int(L // a))
    s = L / nxy
    out = []
    slack_xy, slack_z = max(0.0, s - d_max), max(0.0, a - d_max)
    for k in range(n_grains):
        i, j, l = k % nxy, (k // nxy) % nxy, k // (nxy * nxy)
        x = (i + 0.5) * s + rng.uniform(-0.5, 0.5) * slack_xy
        y = (j + 0.5) * s + rng.uniform(-0.5, 0.5) * slack_xy
        z = z0 + (l + 0.5) * a + rng.uniform(-0.5, 0.5) * slack_z
        out.append(((x % L, y % L, z), rng.uniform(r_min, r_max)))
    return out, z0 + (n_grains // (nxy * nxy) + 1) * a


# ----------------------------------------------------------------- YADE scene
from yade import O, utils
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Box_Aabb,
                          InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ig2_Box_Sphere_ScGeom,
                          Ip2_ViscElMat_ViscElMat_ViscElPhys, Law2_ScGeom_ViscElPhys_Basic,
                          NewtonIntegrator, ViscElMat, Sphere)

t_wall0 = time.time()
base_xy, base_r = base_layer()
z_base = float((2 * base_r).max())          # top of the rough layer (floor at z = 0)
gas_list, z_gas_top = gas(N_drop, z_base + 0.5 * d_max)

O.reset()
O.periodic = True
O.cell.setBox(L, L, z_gas_top + 4 * d_max)
# per-material values = 2 x per-contact values (series combination in ViscElMat)
mat = O.materials.append(ViscElMat(density=rho, kn=2 * kn, ks=2 * kt, cn=2 * gamma_n, cs=0.0,
                                   frictionAngle=0.0, label="grain"))
nt = 3   # the flat floor: 3 x 3 thin fixed boxes (a periodic cell refuses bodies > L/2)
for a in range(nt):
    for b in range(nt):
        O.bodies.append(utils.box(((a + 0.5) * L / nt, (b + 0.5) * L / nt, -0.05 * d),
                                  (0.4999 * L / nt, 0.4999 * L / nt, 0.05 * d), fixed=True, material=mat))
base_ids = [O.bodies.append(utils.sphere((float(x), float(y), float(rr)), float(rr), fixed=True, material=mat))
            for (x, y), rr in zip(base_xy, base_r)]
mob_ids = [O.bodies.append(utils.sphere(c, float(rr), material=mat)) for c, rr in gas_list]
newton = NewtonIntegrator(damping=P["damping_drop"], gravity=(0, 0, -g))
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                    [Ip2_ViscElMat_ViscElMat_ViscElPhys()], [Law2_ScGeom_ViscElPhys_Basic()]),
    newton,
]
O.dt = dt
log(f"{PROG}: profile {P['name']}, L = {P['L_d']} d, H_s = {P['H_s_d']} d, {len(base_ids)} base grains, "
    f"{N_drop} dropped, kn = {kn:g} N/m (kappa = {kappa:.3g}), dt = {dt:.3g} s, seed {args.seed}")


def relax(min_steps, max_steps, tol=None, use_max=True):
    """Run until the unbalanced-force ratio (max over grains if use_max, else mean) < tol
    (checked every check_every steps after min_steps); returns (steps, ratio, converged)."""
    tol = P["relax_tol"] if tol is None else tol
    n = 0
    if min_steps:
        O.run(min_steps, True)
        n = min_steps
    while True:
        ratio = utils.unbalancedForce(use_max)
        if ratio < tol and n >= min_steps:
            return n, ratio, True
        if n >= max_steps:
            return n, ratio, False
        O.run(P["check_every"], True)
        n += P["check_every"]
        if args.trace and n % args.trace < P["check_every"]:
            dyn = [b for b in O.bodies if b is not None and b.dynamic]
            bv = max(dyn, key=lambda b: b.state.vel.norm())
            bf = max(dyn, key=lambda b: (O.forces.f(b.id) + b.state.mass * newton.gravity).norm())
            zmax = max(b.state.pos[2] for b in dyn)
            print(f"  trace: step {n} t = {O.time:.4f} s unbalanced max {ratio:.3g} mean "
                  f"{utils.unbalancedForce():.3g} vmax {bv.state.vel.norm():.3g} m/s at z = {(bv.state.pos[2] - z_base) / d:.2f} d "
                  f"({len(bv.intrs())} contacts), max force at z = {(bf.state.pos[2] - z_base) / d:.2f} d "
                  f"({len(bf.intrs())} contacts), ztop {(zmax - z_base) / d:.2f} d, nu/nu_bulk "
                  f"{'%.4f/%.4f' % measure(*state()[1:])[:2]}", flush=True)


def remove(bid):
    """Take a grain out of the packing. O.bodies.erase() in this periodic scene made YADE
    hang in O.run() now and then (smoke seed 3, removal ~5); the grain is instead parked
    at the top of the cell, fixed, with collision mask 0 (it never interacts again) and
    its interactions erased; state() skips it (not dynamic)."""
    b = O.bodies[bid]
    for i in list(b.intrs()):
        O.interactions.erase(i.id1, i.id2)
    b.mask = 0
    b.dynamic = False
    b.state.vel = (0, 0, 0)
    b.state.angVel = (0, 0, 0)
    b.state.pos = (b.state.pos[0] % L, b.state.pos[1] % L, O.cell.size[2] - d_max)


def state():
    """Mobile grains: ids, (x, y) wrapped into the cell, z, r as numpy arrays."""
    ids, pos, rad = [], [], []
    for b in O.bodies:
        if b is None or not isinstance(b.shape, Sphere) or not b.dynamic:
            continue
        ids.append(b.id)
        pos.append(tuple(b.state.pos))
        rad.append(b.shape.radius)
    pos = np.array(pos)
    pos[:, 0] %= L
    pos[:, 1] %= L
    return np.array(ids), pos, np.array(rad)


def measure(pos, rad, h=H_s):
    z, zs = pos[:, 2], z_base + h
    keep = z <= zs
    nu = bedio.slab_packing_fraction(z[keep], rad[keep], L, L, z_base, zs)
    lo_, hi_ = z_base + 2 * d, zs - 2 * d
    nu_bulk = bedio.slab_packing_fraction(z, rad, L, L, lo_, hi_) if hi_ > lo_ else float("nan")
    # lowest top of the packing over a grid of columns of side ~1.5 d
    nc = max(1, int(L // (1.5 * d)))
    col = (np.floor(pos[:, 0] / L * nc).astype(int) % nc) * nc + (np.floor(pos[:, 1] / L * nc).astype(int) % nc)
    tops = np.full(nc * nc, -np.inf)
    np.maximum.at(tops, col, z)
    return nu, nu_bulk, int(keep.sum()), float(tops.min())


# ----------------------------------------------------------------- 1. frictionless drop
t0 = time.time()
steps, ratio, conv = relax(max(P["relax_min_steps"], int(math.ceil(P["drop_min_time"] / dt))),
                           P["drop_max_steps"], tol=P["drop_tol"], use_max=False)
ids, pos, rad = state()
nu, nu_bulk, n_s, surf = measure(pos, rad)
log(f"drop (mu = 0): {steps} steps, t = {O.time:.4f} s, unbalanced {ratio:.3g} converged {conv}, "
    f"nu = {nu:.4f}, nu_bulk = {nu_bulk:.4f}, lowest top {(surf - z_base) / d:.2f} d, {time.time() - t0:.1f} s wall")
drop_state = (pos.copy(), rad.copy())
drop_info = {"steps": steps, "t_sim": O.time, "unbalanced": ratio, "converged": conv,
             "nu": nu, "nu_bulk": nu_bulk, "wall_s": time.time() - t0}

# ----------------------------------------------------------------- 2. friction on, removals
mat_obj = O.materials[mat]
mat_obj.frictionAngle = math.atan(P["mu_s"])
for i in O.interactions:
    if i.isReal:
        i.phys.tangensOfFrictionAngle = P["mu_s"]
newton.damping = P["damping_relax"]
rows, states = [], []
need_top = z_base + H_s + H_tol + r_max   # the packing must cover every cut height


def record(n_removed, removed, steps, ratio, conv, t_step):
    ids, pos, rad = state()
    nu, nu_bulk, n_s, surf = measure(pos, rad)
    rows.append({"n_removed": n_removed, "nu": nu, "nu_bulk": nu_bulk, "N_s": n_s, "N_mobile_total": len(ids),
                 "z_top_min": surf, "removed_id": removed, "relax_steps": steps, "unbalanced": ratio,
                 "converged": conv, "t_sim": O.time, "wall_s": t_step})
    states.append((pos.copy(), rad.copy()))
    return nu, surf


t0 = time.time()
steps, ratio, conv = relax(P["relax_min_steps"], P["relax_max_steps"])
nu, surf = record(0, -1, steps, ratio, conv, time.time() - t0)
log(f"friction mu_s = {P['mu_s']}: relaxed in {steps} steps, nu = {nu:.4f}")
if surf < need_top:
    fail(f"profile {P['name']}: the dropped packing (lowest top {(surf - z_base) / d:.2f} d) does not cover "
         f"H_s + H_s_tol + r_max = {(need_top - z_base) / d:.2f} d; raise margin_d")
stop_reason = "max_removals"
t_rem0 = time.time()
for k in range(1, P["max_removals"] + 1):
    cand = [b.id for b in O.bodies if b is not None and isinstance(b.shape, Sphere) and b.dynamic
            and z_base < b.state.pos[2] <= z_base + H_s]
    if not cand:
        stop_reason = "no grain left in the bed slab"
        break
    victim = int(cand[rng.integers(len(cand))])
    remove(victim)
    t0 = time.time()
    steps, ratio, conv = relax(P["relax_min_steps"], P["relax_max_steps"])
    nu, surf = record(k, victim, steps, ratio, conv, time.time() - t0)
    if k % 10 == 0 or nu <= nu_stop or not conv:
        log(f"removed {k}: nu = {nu:.4f} (N_s {rows[-1]['N_s']}), relax {steps} steps conv {conv}, "
            f"{(time.time() - t_rem0) / k:.2f} s/removal")
    if surf < need_top:
        stop_reason = "packing top reached the bed surface (raise margin_d)"
        break
    if nu <= nu_stop:
        stop_reason = f"nu <= nu_stop = {nu_stop}"
        break
removal_wall = time.time() - t_rem0
log(f"removals stopped after {len(rows) - 1}: {stop_reason}; {removal_wall:.1f} s wall")

# ----------------------------------------------------------------- 3. beds
import pandas as pd  # noqa: E402

curve = pd.DataFrame(rows)
nus = curve["nu"].to_numpy()
H_grid = H_s + np.linspace(-H_tol, H_tol, 81) if H_tol > 0 else np.array([H_s])
H_grid = H_grid[np.argsort(np.abs(H_grid - H_s), kind="stable")]
beds = []
for nu0 in targets:
    below = np.nonzero(nus <= nu0)[0]
    k_star = int(below[0]) if below.size else len(nus) - 1
    ks = [k for k in range(len(nus)) if abs(nus[k] - nu0) <= 0.02]
    ks.sort(key=lambda k: abs(k - k_star) if k <= k_star else abs(k - k_star) + 0.5)
    best = None
    for k in ks:
        pos, rad = states[k]
        for h in H_grid:
            z = pos[:, 2]
            keep = z <= z_base + h
            if not keep.any():
                continue
            v = bedio.slab_packing_fraction(z[keep], rad[keep], L, L, z_base, z_base + h)
            err = abs(v - nu0)
            key = (0 if err <= P["nu_accuracy"] else 1, 0 if err <= P["nu_accuracy"] else err)
            if best is None or key < best[0]:
                best = (key, k, float(h), v, err)
            if key[0] == 0:
                break
        if best is not None and best[0][0] == 0:
            break
    if best is None or best[4] > P["nu_tolerance"]:
        fail(f"--nu0 = {nu0} not reached: the removal curve spans nu = [{nus.min():.4f}, {nus.max():.4f}]"
             f"{'' if best is None else f' (closest bed {best[3]:.4f})'} for profile {P['name']}, seed {args.seed}")
    beds.append((nu0,) + best[1:])

# ----------------------------------------------------------------- write (atomic, all at the end)
version = provenance.code_version()
prep_params = {k: P[k] for k in PROFILE_KEYS}
prep_params.update({"profile": P["name"], "overrides": list(args.set), "d_min": d_min, "d_max": d_max, "L": L, "H_s_nominal": H_s,
                    "gamma_n": gamma_n, "kt": kt, "dt": dt, "t_contact_min_pair": t_contact,
                    "kappa": kappa, "sigma_zz_dry_base": sigma_zz, "N_drop": N_drop, "N_base": len(base_ids),
                    "relax_criterion": "max_i |F_i + m_i g| / mean |f_contact| < relax_tol (YADE unbalancedForce(True))",
                    "removal_region": "mobile grains with centre in (z_base, z_base + H_s_nominal]",
                    "floor": "flat, z = 0 (thin fixed boxes during preparation)",
                    "contact_law": "linear spring-dashpot, ViscElMat per-material = 2 x per-contact",
                    "yade_version": __import__("yade.config").config.version})
out.mkdir(exist_ok=True)
summary_beds = []
for nu0, k, h, v, err in beds:
    pos, rad = states[k]
    keep = pos[:, 2] <= z_base + h
    order = np.argsort(pos[keep, 2], kind="stable")
    mp, mr = pos[keep][order], rad[keep][order]
    nf = len(base_r)
    grains = pd.DataFrame({
        "id": np.arange(nf + len(mr), dtype=np.int64),
        "x": np.concatenate([base_xy[:, 0], mp[:, 0]]),
        "y": np.concatenate([base_xy[:, 1], mp[:, 1]]),
        "z": np.concatenate([base_r, mp[:, 2]]),
        "r": np.concatenate([base_r, mr]),
        "fixed": np.concatenate([np.ones(nf, bool), np.zeros(len(mr), bool)]),
    })
    meta = {"L_x": L, "L_y": L, "z_base": z_base, "H_s": h, "z_surface": z_base + h, "nu_0": v,
            "nu_0_target": nu0, "N_mobile": int(len(mr)), "N_fixed": int(nf), "d_mean": d,
            "d_min": d_min, "d_max": d_max, "rho_s": rho, "seed": args.seed, "removal_step": int(k),
            "n_removed": int(curve["n_removed"][k]), "profile": P["name"],
            "preparation": prep_params, "code_version": version}
    stem = bedio.bed_stem(nu0)
    bedio.write_bed(out, stem, grains, meta)
    summary_beds.append({"file": f"{stem}.parquet", "nu_0_target": nu0, "nu_0": v, "H_s_d": h / d,
                         "N_mobile": int(len(mr)), "removal_step": int(k)})
    log(f"bed {stem}: nu_0 = {v:.4f} (target {nu0}), H_s = {h / d:.3f} d, N_s = {len(mr)}, step {k}")
pos, rad = drop_state
nf = len(base_r)
bedio.write_table(out / "packing_drop.parquet", pd.DataFrame({
    "id": np.arange(nf + len(rad), dtype=np.int64), "x": np.concatenate([base_xy[:, 0], pos[:, 0]]),
    "y": np.concatenate([base_xy[:, 1], pos[:, 1]]), "z": np.concatenate([base_r, pos[:, 2]]),
    "r": np.concatenate([base_r, rad]), "fixed": np.concatenate([np.ones(nf, bool), np.zeros(len(rad), bool)])}))
bedio.write_table(out / "removal_curve.parquet", curve)
bedio.write_table(out / "removal_curve.csv", curve)
bedio.write_json(out / "prepare.json", {
    "profile": P["name"], "seed": args.seed, "targets": targets, "code_version": version,
    "drop": drop_info, "removals": int(len(rows) - 1), "stop_reason": stop_reason,
    "nu_range_reached": [float(nus.min()), float(nus.max())], "removal_wall_s": removal_wall,
    "wall_s_per_removal": removal_wall / max(1, len(rows) - 1), "wall_s": time.time() - t_wall0,
    "beds": summary_beds, "preparation": prep_params})
log(f"{PROG}: wrote {len(beds)} beds into {out} in {time.time() - t_wall0:.1f} s")
