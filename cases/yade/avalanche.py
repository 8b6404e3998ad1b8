"""Immersed granular avalanche (docs/physics.md section 5) in YADE with the project's LBM fluid.

Loads a bed (common bed format, immersed/bedio.py), sets the paper's linear
spring-dashpot contact law, tilts gravity by theta at t = 0 (fluid and grains at rest)
and runs with LBMFluidEngine to t_end, writing the raw outputs of docs/physics.md section 5 into
--out: grains.parquet, contacts.parquet, fluid_profiles.parquet and, last, run.json.

    yade -n -x cases/yade/avalanche.py --bed BED.parquet --profile smoke --theta 26 --out DIR
    yade cases/yade/avalanche.py --bed BED.parquet --profile smoke --theta 26 --out DIR   # 3D view
    ... --set t_end=0.05 --set kn=2e4     override parameters of the profile
    ... --resume                          continue from the last checkpoint in DIR

Parameters: immersed/profiles/run/<profile>.yaml (paper = the paper's values; quick, smoke
= documented scalings), overridden by --set key=value. Checkpoints (scene + fluid +
samples so far) are written every checkpoint_every simulated seconds into DIR/checkpoint/,
at an iteration where a fluid step starts, and the run continues from what it wrote (the
scene and the fluid reloaded, as a resumed process does: loading rebuilds the collider's
lists, whose order sets the order in which contact forces are summed), so a resumed run is
bitwise identical to the uninterrupted one at the same thread count. --resume refuses
(exit 65, one line naming what differs) a checkpoint written for another bed, backend,
theta or physics parameter (immersed/runident.py: t_end, intervals
and threads may change). One process at a time writes DIR (a lock on DIR/.lock). Outputs are
written atomically (temporary file + rename), run.json last: a folder without run.json
(status done) is not a finished run; a run started from the bed removes an earlier attempt's
outputs first.

Conventions of the raw output (docs/schema.md): positions unwrapped in x, y; contact
normal n from grain 1 to grain 2; fn > 0 repulsive; (fn n + ft) is the force of grain 1
on grain 2; branch vector l from 1 to 2, periodic-corrected. Bed frame: the flat floor is
z = 0 and is the fluid's no-slip bottom; the fluid top (constant excess pressure 0) is at
z_base + H_s + H_f_extra_d d, rounded up to a whole number of dx.
Buoyancy: the fluid has no body force; the engine adds -rho_f V g to every grain.
Before t = 0 the bed is relaxed dry and untilted under the run's contact law and the
buoyant weight (yadescene.relax: the preparation used softer contacts; a law more than 10x
stiffer than the preparation's is reached in x10 stages, each relaxed), then all
velocities are zeroed and the clock reset; a bed that does not come to rest stops the run
(exit 2, one line) before anything is written. Dry control (--set fluid=none): the same run without the fluid: no LBMFluidEngine, the
grains under their buoyant weight (gravity scaled by (rho_s - rho_f) / rho_s), the same
relaxation, tilt, contact law, sampling, checkpoints and outputs (fluid_profiles.parquet
empty), so postproc analyses it like an immersed run; run.json's derived block has no
lattice numbers. With --set dry_drag=F as well, every mobile grain also feels a linear drag
F x the mean drag the fluid puts on a grain of the bed at nu_0, the fluid taken at rest
(YADE's LinearDragEngine, viscosity yadescene.bed_drag_viscosity, recorded as
derived.dry_drag_nu): does damping alone stop the bed?
With --set pre_relax=false the bed starts
as given (it must already be at rest under this law: e.g. another run's t = 0 grains,
cases/yade/bed_from_run.py --t 0 --keep-geometry).
"""
import math
import os
import sys
import time
from pathlib import Path



def die(msg):
    print(f"avalanche.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


# ---------------------------------------------------------------- parameters
from immersed import runparams

args = runparams.avalanche_args(__doc__, sys.argv[1:], die)
P = runparams.load(args.profile, args.set, die)

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from immersed import bedio, provenance, rawschema, runjson
from immersed import runsetup, yadescene

bed, meta = runsetup.load_bed(args.bed, die)
runsetup.check_time_step(bed, P, die)

G = runsetup.checked_geometry(meta, P, args.theta, die)
d_mean, dx, nz, z_top, th, gvec, nu0 = (G[k] for k in ("d_mean", "dx", "nz", "z_top", "theta_rad", "gvec", "nu0"))
sigma_zz, kappa = G["sigma_zz"], G["kappa"]

# ---------------------------------------------------------------- scene
from yade import O, utils
from yade import config as yade_config
from yade import runtime as yade_runtime
from yade.wrapper import *  # noqa: E402,F401,F403

from immersed import runident

O.periodic = True
out = Path(args.out)
ckpt = out / "checkpoint"
ident = runident.identity(bed, meta, P, "yade", args.profile, args.theta)
# A checkpoint is committed by writing state.json last (atomically); it names the scene
# and fluid files of that checkpoint and the number of sample parts written before it.
resume = args.resume and (ckpt / runident.STATE_FILE).exists()
if args.resume and not resume:
    print(f"avalanche.py: no checkpoint in {ckpt}, starting from the bed", file=sys.stderr)

DRY = P["fluid"] == "none"    # dry control: no fluid engine, grains under their buoyant weight
# Newton's gravity over the run's g: the fluid engine adds -rho_f V g itself; without it the
# grains carry their buoyant weight through Newton
NEWTON_G_SCALE = (P["rho_s"] - P["rho_f"]) / P["rho_s"] if DRY else 1.0
# dry control with a grain-level drag (dry_drag > 0): YADE's LinearDragEngine on every mobile
# grain, F = -6 pi nu r v with nu the bed's mean drag at nu_0 (yadescene.bed_drag_viscosity)
DRAG_NU = yadescene.bed_drag_viscosity(nu0, P["eta"], P["dry_drag"]) if DRY and P["dry_drag"] > 0 else 0.0
ENGINES = ["PyRunner", "ForceResetter", "InsertionSortCollider", "InteractionLoop",
           *([] if DRY else ["LBMFluidEngine"]), *(["LinearDragEngine"] if DRAG_NU else []), "NewtonIntegrator"]
WALL = P["base"] == "wall"    # a flat frictional floor instead of the bed's fixed grains (dry control)
FUNCTORS = yadescene.functor_names(*yadescene.contact_engines(P["base"]))   # what a checkpoint's scene must hold


def load_checked(scene_file, fluid_file, refuse):
    """O.load a checkpointed scene and its fluid state, refuse(one line) on a file that cannot
    be read or a scene whose engines are not exactly those this script builds: a checkpoint is
    data, and a planted PyRunner command (or any other engine) would run as code."""
    global fluid
    try:
        O.load(str(scene_file))
    except Exception as e:  # noqa: BLE001  (boost archive / gzip errors arrive as RuntimeError or others)
        refuse(f"{scene_file.name}: {str(e).splitlines()[0] if str(e) else type(e).__name__}")
    names = [type(e).__name__ for e in O.engines]
    if names != ENGINES or O.engines[0].command != "sampler()" or O.engines[0].iterPeriod != 1:
        refuse(f"{scene_file.name} holds engines {names} (PyRunner command "
               f"{getattr(O.engines[0], 'command', None)!r}), not the ones this script builds")
    col, loop = O.engines[2], O.engines[3]
    got = yadescene.functor_names(col, loop)
    if got != FUNCTORS:
        refuse(f"{scene_file.name} holds functors {got}, not the ones this script builds")
    # the scene must be the run its identity names (identity.json is checksummed in the
    # manifest; this catches a state whose manifest was rewritten with it)
    g = O.engines[-1].gravity
    th_scene = math.degrees(math.atan2(g[0], -g[2]))
    if abs(th_scene - args.theta) > 1e-6 or abs(g.norm() - NEWTON_G_SCALE * P["g"]) > 1e-9 * P["g"]:
        refuse(f"{scene_file.name} is tilted {th_scene:.6g} deg under |g| {g.norm():.6g} m/s2, the run "
               f"{args.theta:g} deg under {NEWTON_G_SCALE * P['g']:.6g}")
    if abs(O.materials[0].kn - 2 * P["kn"]) > 1e-9 * P["kn"]:
        refuse(f"{scene_file.name} has contact stiffness kn {O.materials[0].kn / 2:.6g} N/m, the run {P['kn']:.6g}")
    if DRAG_NU and abs(O.engines[4].nu - DRAG_NU) > 1e-12 * DRAG_NU:
        refuse(f"{scene_file.name} drags the grains with nu {O.engines[4].nu:.6g} Pa s, the run {DRAG_NU:.6g}")
    if DRY:
        return
    fluid = O.engines[4]
    if abs(fluid.eta - P["eta"]) > 1e-12 * P["eta"]:
        refuse(f"{scene_file.name} holds a fluid of eta {fluid.eta:.6g} Pa s, the run {P['eta']:.6g}")
    fluid.linksPerNode = bool(P["links_per_node"])   # not saved with the scene (read when the fluid is built)
    try:
        fluid.loadFluid(str(fluid_file))
    except Exception as e:  # noqa: BLE001
        refuse(f"{fluid_file.name}: {str(e).splitlines()[0] if str(e) else type(e).__name__}")


PART_TABLES = ("grains", "fluid", "contacts")


def part_names(n):
    """The sample part files of a checkpoint with n parts (relative to the checkpoint folder)."""
    return [f"parts/{t}.{k:05d}.parquet" for k in range(n) for t in PART_TABLES]


def check_state(s):
    """ValueError unless state.json's files are its manifest's: the scene, the fluid file
    (none in a dry run) and exactly the sample parts it counts."""
    man, n = s[runident.MANIFEST], int(s["parts"])
    want = {s["scene"], *([] if DRY else [s["fluid"]]), *part_names(n), runident.IDENTITY_FILE}
    if set(man) != want:
        raise ValueError(f"the manifest lists {sorted(set(man) - want)[:3]} beyond / lacks "
                         f"{sorted(want - set(man))[:3]} of the {n} parts, scene and fluid file the state names")


def run_meta(relax):
    """The bed's metadata as the run has it: with a flat base the slab z_base .. z_base + H_s
    moved down with the grains when they settled onto the floor (relax["z_base_shift"])."""
    return meta | {"z_base": meta["z_base"] + relax["z_base_shift"]} if "z_base_shift" in relax else meta


fluid = yadescene.NoFluid() if DRY else None   # the LBMFluidEngine: built below, or loaded with the scene
if resume:
    runident.open_run_folder(out, ckpt, ident, True, die)   # before anything in the folder is touched
    state = runident.read_state(ckpt, "avalanche.py", check=check_state)
    if P["t_end"] < float(state["t"]) - 0.5 * P["dt_dem"]:
        die(f"--resume: t_end = {P['t_end']:g} s is before the checkpoint's t = {float(state['t']):.6g} s "
            f"(continue to a later t_end; the finished part is in {ckpt})")
    scene_file, n_parts = ckpt / state["scene"], int(state["parts"])
    fluid_file = None if DRY else ckpt / state["fluid"]
    load_checked(scene_file, fluid_file, lambda what: runident.unreadable_checkpoint("avalanche.py", ckpt, what))
    for part in (ckpt / "parts").glob("*.parquet"):      # parts written after the checkpoint
        if int(part.name.split(".")[1]) >= n_parts:
            part.unlink()
else:
    z_wall = yadescene.build_scene(bed, meta, P, z_top + 20 * d_mean)   # z: no periodic contact
    # at rest under the run's contact law and buoyant weight before t = 0 (yadescene.relax)
    if P["pre_relax"]:
        relax_steps, relax_ub, relax_kn = yadescene.relax(P["g"] * (P["rho_s"] - P["rho_f"]) / P["rho_s"], P, die,
                                                          kn_from=meta.get("preparation", {}).get("kn"))
        relax_state = {"steps": relax_steps, "unbalanced": relax_ub, "kn_stages": relax_kn}
    else:
        relax_state = dict(runsetup.NO_PRE_RELAX)
    mob0 = [b for b in O.bodies if b.dynamic]                # nu at t = 0 checked before anything is written
    if WALL:   # the bed settled onto the flat floor: its slab moves down with the grains' mean displacement
        dz = float(np.mean([b.state.pos[2] for b in mob0]) - bed.z[~bed.fixed].mean())
        relax_state.update(base="wall", z_wall=z_wall, z_base_shift=dz)
    relax_state["nu_start"] = runsetup.start_packing([b.state.pos[2] for b in mob0], [b.shape.radius for b in mob0],
                                                     run_meta(relax_state), die)
    if not DRY:
        fluid = LBMFluidEngine(label="fluid", dx=dx, latticeVelocity=P["lattice_velocity"], zBottom=0.0, zTop=z_top,
                               rho=P["rho_f"], eta=P["eta"], collision=P["collision"],
                               interpolated=bool(P["interpolated"]), linksPerNode=bool(P["links_per_node"]),
                               radiusShift=P["radius_shift_dx"],
                               top="pressure", buoyancy=True)
    O.engines = [
        PyRunner(command="sampler()", iterPeriod=1, initRun=True, label="sampler_runner"),
        ForceResetter(),
        *yadescene.contact_engines(P["base"]),
        *([] if DRY else [fluid]),
        *([LinearDragEngine(ids=[b.id for b in O.bodies if b.dynamic], nu=DRAG_NU, label="drag")] if DRAG_NU else []),
        NewtonIntegrator(damping=0.0, gravity=tuple(NEWTON_G_SCALE * c for c in gvec), label="newton"),
    ]
    O.dt = P["dt_dem"]
    state = {"parts": 0, "wall": 0.0, "relax": relax_state}
fluid.threads = int(P["threads"])   # the fluid's OpenMP threads (YADE's DEM: yade -j, default 1)
try:
    fluid.build() if not resume else None   # all lattice checks (tau, whole dx, ...) before any output
except Exception as e:  # noqa: BLE001
    die(str(e).replace("LBMFluidEngine: ", "fluid: "))
O.dt = P["dt_dem"]
sub = fluid.substeps
ids = np.array(yadescene.sphere_ids())          # the grains (not a flat base's boxes)
is_fixed = np.array([not O.bodies[int(i)].dynamic for i in ids])
grain_set = set(int(i) for i in ids)


def steps_of(period):
    """A sampling period [s] as a whole number of DEM steps, at least 1."""
    return max(1, int(round(period / O.dt)))


every_g, every_f, every_c = steps_of(P["sample_grains"]), steps_of(P["sample_fluid"]), steps_of(P["sample_contacts"])
n_end = int(round(P["t_end"] / O.dt))

# ---------------------------------------------------------------- sampling
rows_g, rows_f, rows_c = [], [], []


def sample_grains():
    t = O.time
    a = np.empty((len(ids), 13))
    for k, i in enumerate(ids):
        b = O.bodies[int(i)]
        s = b.state
        a[k] = (t, b.id, s.pos[0], s.pos[1], s.pos[2], s.vel[0], s.vel[1], s.vel[2],
                s.angVel[0], s.angVel[1], s.angVel[2], b.shape.radius, 0.0)
    a[:, 12] = is_fixed
    rows_g.append(a)


def sample_fluid():
    if DRY:
        return
    p = fluid.profiles()
    n = len(p["z"])
    rows_f.append(np.column_stack([np.full(n, O.time), p["z"], p["p"], p["ux"], p["uy"], p["uz"], p["solidFraction"]]))


def sample_contacts():
    t = O.time
    H = O.cell.hSize
    rows = []
    for i in O.interactions:
        if not i.isReal or (WALL and (i.id1 not in grain_set or i.id2 not in grain_set)):
            continue   # grain-grain contacts only (a flat base's boxes are not grains)
        n = i.geom.normal
        fnv, ft = i.phys.normalForce, i.phys.shearForce
        fn = fnv.dot(n)
        if fn <= 0 and ft.norm() == 0:
            continue
        l = O.bodies[i.id2].state.pos + H * i.cellDist - O.bodies[i.id1].state.pos
        rows.append((t, i.id1, i.id2, n[0], n[1], n[2], fn, ft[0], ft[1], ft[2], l[0], l[1], l[2]))
    if rows:
        rows_c.append(np.array(rows))


G_COLS, F_COLS, C_COLS = list(rawschema.GRAINS), list(rawschema.FLUID), list(rawschema.CONTACTS)
INT_COLS = {"id", "id1", "id2"}


def frame(blocks, cols):
    a = np.concatenate(blocks) if blocks else np.empty((0, len(cols)))
    df = pd.DataFrame(a, columns=cols)
    for c in cols:
        if c in INT_COLS:
            df[c] = df[c].astype("int64")
    if "fixed" in df:
        df["fixed"] = df["fixed"].astype(bool)
    return df


def write_parts():
    """Samples since the last checkpoint, as numbered part files (atomic)."""
    k = state["parts"]
    (ckpt / "parts").mkdir(parents=True, exist_ok=True)
    for name, blocks, cols in (("grains", rows_g, G_COLS), ("fluid", rows_f, F_COLS), ("contacts", rows_c, C_COLS)):
        bedio.write_table(ckpt / "parts" / f"{name}.{k:05d}.parquet", frame(blocks, cols))
        blocks.clear()
    state["parts"] = k + 1


t_wall0 = time.time()
wall_before = state["wall"]   # wall time of the run before this (resumed) process
last_progress = time.time()


def checkpoint():
    """Between two O.run calls, at an iteration that starts with a fluid step and before its
    samples (the next O.run takes them, in this process or in a resumed one)."""
    old = (state.get("scene"), state.get("fluid"))
    write_parts()
    k = state["parts"]
    fluid_name = None if DRY else f"fluid.{k:05d}.lbm"
    if not DRY:
        fluid.saveFluid(str(ckpt / fluid_name))
    O.save(str(ckpt / f".scene.{k:05d}.yade.gz"))
    os.replace(ckpt / f".scene.{k:05d}.yade.gz", ckpt / f"scene.{k:05d}.yade.gz")
    state.update(scene=f"scene.{k:05d}.yade.gz", fluid=fluid_name, wall=wall_before + time.time() - t_wall0,
                 t=O.time, iter=O.iter)
    runident.commit_state(ckpt, state, [state["scene"], *([fluid_name] if fluid_name else []),
                                        *part_names(state["parts"])])   # the commit point
    for f in old:
        if f:
            (ckpt / f).unlink(missing_ok=True)


def reload():
    """Continue from the checkpoint just written, exactly as a resumed process does."""
    load_checked(ckpt / state["scene"], None if DRY else ckpt / state["fluid"], die)
    fluid.threads = int(P["threads"])


time_output = 0.0   # wall seconds spent sampling and writing checkpoints


def take_samples(it):
    """The samples due at DEM iteration `it`."""
    if it % every_g == 0:
        sample_grains()
    if it % every_f == 0:
        sample_fluid()
    if it % every_c == 0:
        sample_contacts()


def sampler():
    global last_progress, time_output
    it = O.iter
    now = time.time()
    take_samples(it)
    time_output += time.time() - now
    if now - last_progress >= P["progress_wall_s"]:
        last_progress = now
        done = O.time / P["t_end"]
        el = now - t_wall0
        eta = el * (1 - done) / max(done - start_frac, 1e-12) if done > start_frac else float("nan")
        print(f"avalanche: t = {O.time:.4f} / {P['t_end']} s ({100 * done:.1f} %), wall {el:.0f} s, "
              f"ETA {eta:.0f} s, max Mach {fluid.maxMach:.3f}", flush=True)


start_frac = O.time / P["t_end"]
if not resume:                        # every input checked: take the folder, clear an earlier attempt
    runident.lock_folder(out, die)
    if ckpt.exists():
        import shutil
        shutil.rmtree(ckpt)
    runident.clear_stale_outputs(out)
    runident.write_identity(ckpt, ident)
commit = provenance.code_version()


def run_inputs(status):
    """run.json without the wall times: every input in SI and the derived numbers (docs/physics.md section 5).
    Written as checkpoint/run.json when the run starts (status "running", t_end the planned
    end, for monitor.py), and completed into run.json when it ends."""
    return runjson.make(
        status, "yade", args.profile, args.bed, args.theta, nu0, run_meta(state["relax"]) | {"d_mean": d_mean}, P,
        gvec, P["t_end"],
        derived={"dt_DEM": O.dt, "dt_LBM": fluid.dtLBM, "substeps": sub, "tau": fluid.tau,
                    "lattice": list(fluid.latticeSize), "dx": dx, "d_over_dx": d_mean / dx,
                    "d_over_dx_grains": 2 * float(bed.r[~bed.fixed].mean()) / dx, "z_top_fluid": z_top,
                    "kappa": kappa, "sigma_zz_base": sigma_zz, "max_mach_seen": fluid.maxMach,
                    **({"dry_drag_nu": DRAG_NU} if DRAG_NU else {}),
                    "pre_relaxation": {"note": "dry, untilted, buoyant weight, run contact law (immersed/"
                                       "yadescene.py relax); then all velocities zeroed and t = 0", **state["relax"]}},
        versions={"git_commit": commit, "yade": yade_config.version, "engine": fluid.version})


ckpt.mkdir(parents=True, exist_ok=True)
bedio.write_json(ckpt / "run.json", run_inputs("running"))   # for monitor.py
print(fluid.startupLog())
print(f"avalanche: bed {args.bed} (nu_0 = {nu0}, {meta['N_mobile']} mobile grains), theta = {args.theta} deg, "
      f"profile {args.profile}, substeps {sub}, kappa {kappa:.3g}, {'resumed at t = %.4f s' % O.time if resume else 'from rest'}")

if os.environ.get("DISPLAY") and not yade_runtime.opts.nogui:
    try:
        from yade import qt
        qt.View()
    except Exception:  # noqa: BLE001  (no GUI in this YADE: stay in batch)
        pass

t_run0 = time.time()
fluid0, coupling0 = fluid.timeFluid, fluid.timeCoupling   # saved with the scene: a resumed run starts > 0


def assemble_outputs():
    """The raw tables from the checkpointed parts + the samples since (written atomically)."""
    write_parts()
    for name, final, cols in (("grains", "grains.parquet", G_COLS), ("fluid", "fluid_profiles.parquet", F_COLS),
                              ("contacts", "contacts.parquet", C_COLS)):
        parts = sorted((ckpt / "parts").glob(f"{name}.*.parquet"))
        df = pd.concat([pd.read_parquet(p) for p in parts], ignore_index=True) if parts else frame([], cols)
        if name == "contacts":   # deterministic row order (the interaction container's is not)
            df = df.sort_values(["t", "id1", "id2"], kind="stable", ignore_index=True)
        bedio.write_table(out / final, df)


# DEM steps between checkpoints: a whole number of fluid steps, fixed in simulated time
seg = sub * max(1, int(round(P["checkpoint_every"] / (O.dt * sub))))
try:
    while O.iter < n_end:
        O.run(min(n_end, (O.iter // seg + 1) * seg) - O.iter, True)
        if O.iter < n_end:
            checkpoint()
            reload()
except RuntimeError as e:
    # the fluid aborted (Mach above mach_abort, a non-finite value) or another engine failed:
    # the samples taken so far become the outputs (to see what went wrong), run.json says
    # "failed" with the reason (never left "running"), one line on stderr, exit status 1
    reason = str(e).replace("LBMFluidEngine: ", "fluid: ").splitlines()[0]
    assemble_outputs()
    bedio.write_json(out / "run.json", {**run_inputs("failed"), "t_end": O.time, "error": reason,
                                        "wall_time_s": wall_before + time.time() - t_run0, "resumed": bool(resume)})
    print(f"avalanche.py: error: the run failed at t = {O.time:.6g} s: {reason}", file=sys.stderr)
    sys.exit(1)
except OSError as e:
    # a checkpoint or sample part could not be written (disk full, folder removed): the last
    # committed checkpoint stays valid (state.json is written last, atomically); --resume goes on
    print(f"avalanche.py: error: cannot write in {out} at t = {O.time:.6g} s ({e.strerror}: {e.filename}); "
          f"the last checkpoint is intact, rerun with --resume", file=sys.stderr)
    sys.exit(1)
wall_run = time.time() - t_run0
time_fluid, time_coupling = fluid.timeFluid - fluid0, fluid.timeCoupling - coupling0

# final sample at t_end, then assemble the outputs: parts (checkpointed) + the rest
take_samples(O.iter)
assemble_outputs()

wall_total = wall_before + wall_run   # the whole run: the committed segments before this process too
run = {**run_inputs("done"), "t_end": O.time,
       "wall_time_s": wall_total,
       "wall_split_s": {"total": wall_run, "fluid": time_fluid, "coupling": time_coupling,
                        "output": time_output,
                        "dem": wall_run - time_fluid - time_coupling - time_output,
                        "note": "this process only (a resumed run counts from its restart)"},
       "wall_per_simulated_s": wall_total / max(O.time, 1e-300),
       "resumed": bool(resume)}
bedio.write_json(out / "run.json", run)
print(f"avalanche: done, t = {O.time:.4f} s in {wall_run:.1f} s wall; outputs in {out}")
