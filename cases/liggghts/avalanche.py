"""Immersed granular avalanche (docs/physics.md section 5) in LIGGGHTS 3.8 with the project's LBM fluid
(fix lbm/fluid in build/bin/liggghts-lbm). The same run as cases/yade/avalanche.py, from
the same bed file, the same run profiles and the same command line, writing the same raw
outputs (docs/physics.md section 5) into --out: grains.parquet, contacts.parquet,
fluid_profiles.parquet and, last, run.json.

    python3 cases/liggghts/avalanche.py --bed BED.parquet --profile smoke --theta 26 --out DIR
    ... --set t_end=0.05 --set kn=2e4     override parameters of the profile
    ... --resume                          continue from the last checkpoint in DIR

Run inside the runtime (containers/run). Parameters: immersed/profiles/run/<profile>.yaml
(shared with YADE), overridden by --set key=value. --set pre_relax=false starts the bed as
given, without relax_block (for the same t = 0 state as a YADE run: its t = 0 grains as a
bed, cases/yade/bed_from_run.py RUN --t 0 --keep-geometry).

How: the bed becomes a LIGGGHTS data file (DIR/work/bed.data: type 1 mobile, type 2 the
fixed base grains, tag = bed id + 1); the script writes the input script and runs
liggghts-lbm in SEGMENTS of checkpoint_every simulated seconds (a whole number of fluid
steps; fixed in simulated time, so the results do not depend on the machine's speed or on
where a run was interrupted: every segment, in an uninterrupted run too, starts from the
restart files the previous one wrote). Each segment ends with
write_restart (the fix writes the fluid state beside it), then DIR/checkpoint/state.json
is written atomically: that is the commit point (a resumed run restarts from the last
committed segment and drops the samples written after it, so it repeats the uninterrupted
run; restart continuation is exact: tests/plugins/test_liggghts_restart.py). Samples:
dump custom (grains), compute pair/gran/local + dump local (contacts) and the fix's
`profiles` (fluid), one file per sample, converted at the end.

Model (identical to the YADE case): contacts pair gran hooke/stiffness with kn, kt =
kt_over_kn kn, gamman_abs = gamma_n, gammat_abs = gamma_t (absolute damping: per-contact
values, not per material), tangential history, Coulomb friction mu_s, limitForce on (no
tension, as YADE's ViscEl law); base-base pairs excluded (YADE does not collide two fixed
bodies). Gravity g (sin theta, 0, -cos theta) by fix gravity; buoyancy -rho_f V g on every
mobile grain by the fix; the fluid has no body force.

Conventions of the raw output (docs/schema.md): positions unwrapped in x, y (dump xu
yu); contact normal n from grain 1 to grain 2; fn > 0 repulsive; (fn n + ft) is the force
of grain 1 on grain 2; branch vector l from 1 to 2, periodic-corrected. Bed frame: the flat
floor z = 0 is the fluid's no-slip bottom; the fluid top (constant excess pressure 0) at
z_base + H_s + H_f_extra_d d, rounded up to a whole number of dx.
"""
import glob
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
BIN = Path(os.environ.get("IMMERSED_LIGGGHTS", ROOT / "build" / "bin" / "liggghts-lbm"))


def die(msg):
    print(f"avalanche.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


# ---------------------------------------------------------------- parameters (as cases/yade/avalanche.py)
from immersed import runparams  # noqa: E402  (CLI, profile + --set + ranges, shared by the backends)

args = runparams.avalanche_args(__doc__, None, die)
P = runparams.load(args.profile, args.set, die)
runparams.require_lbm_fluid(P, die)
if not BIN.exists():
    die(f"no LIGGGHTS driver at {BIN} (build it: make build-inside)")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from immersed import bedio, liggghtsinput, provenance, rawschema, runjson

from immersed import runsetup  # noqa: E402  (bed checks shared with the YADE case)

bed, meta = runsetup.load_bed(args.bed, die)
runsetup.check_time_step(bed, P, die)

G = runsetup.checked_geometry(meta, P, args.theta, die)
d_mean, dx, nz, z_top, th, gvec, nu0 = (G[k] for k in ("d_mean", "dx", "nz", "z_top", "theta_rad", "gvec", "nu0"))
sigma_zz, kappa = G["sigma_zz"], G["kappa"]
dt = P["dt_dem"]


def steps_of(period):
    """A sampling period [s] as a whole number of DEM steps, at least 1."""
    return max(1, int(round(period / dt)))


every_g, every_f, every_c = steps_of(P["sample_grains"]), steps_of(P["sample_fluid"]), steps_of(P["sample_contacts"])
n_end = int(round(P["t_end"] / dt))

# ---------------------------------------------------------------- lattice checks before any output
# The fix builds the same lbm::Fluid at its setup; building it here with the module of the
# same core (lbmcore) gives its checks (tau, whole numbers of dx, ...) before anything is written.
substeps = max(1, int(round(dx / P["lattice_velocity"] / dt)))
try:
    import lbmcore
    fp = lbmcore.FluidParams()
    fp.Lx, fp.Ly, fp.Lz, fp.dx, fp.dt = meta["L_x"], meta["L_y"], z_top, dx, substeps * dt
    fp.rho, fp.eta, fp.interpolated_bb, fp.quiet = P["rho_f"], P["eta"], bool(P["interpolated"]), True
    fp.collision = getattr(lbmcore.Collision, P["collision"])
    faces = [lbmcore.Face.periodic() for _ in range(4)] + [lbmcore.Face.no_slip(), lbmcore.Face.pressure_outlet(0.0)]
    fp.faces = faces
    lbmcore.Fluid(fp)   # built and dropped: only its checks matter here
except ImportError as e:
    die(f"the lbmcore module is missing ({e}); build the plugins (make build-inside)")
except Exception as e:  # noqa: BLE001  (ParameterError of the core)
    die(f"fluid: {e}")

# ---------------------------------------------------------------- folders, resume state
out = Path(args.out)
ckpt = out / "checkpoint"
work = out / "work"           # data file, input scripts, sample files, logs of the segments
from immersed import runident  # noqa: E402  (run identity, folder lock)
resume = args.resume and (ckpt / runident.STATE_FILE).exists()
if args.resume and not resume:
    print(f"avalanche.py: no checkpoint in {ckpt}, starting from the bed", file=sys.stderr)

ident = runident.identity(bed, meta, P, "liggghts", args.profile, args.theta)
runident.open_run_folder(out, ckpt, ident, resume, die)   # one writer; every input is checked above
if not resume:
    for f in (ckpt, work):
        if f.exists():
            shutil.rmtree(f)   # a stale attempt
    runident.clear_stale_outputs(out)
    runident.write_identity(ckpt, ident)
ckpt.mkdir(exist_ok=True)
(work / "samples").mkdir(parents=True, exist_ok=True)
state = {"step": 0, "wall": 0.0, "segments": 0, "time_fluid": 0.0, "time_coupling": 0.0, "time_output": 0.0,
         "max_mach": 0.0} | ({} if P["pre_relax"] else {"relax": dict(runsetup.NO_PRE_RELAX)})
def dump_rows(path):
    """(timestep, rows) of one dump file (custom or local)."""
    with open(path) as fh:
        head = [next(fh) for _ in range(9)]
        a = np.loadtxt(fh, ndmin=2)
    return int(head[1]), a


def sample_step(path):
    m = re.search(r"\.(\d+)\.(dump|txt)$", path)
    return int(m.group(1)) if m else -1


def checkpoint_files(N):
    """The files of the checkpoint at DEM step N, relative to the run folder (the manifest's
    base): the restart and fluid files, the bed data file and every sample written before N
    (grain and contact dumps of steps < N, the fluid profiles of the segments before N; the
    dumps of step N are written again by the next segment)."""
    samples = [f for f in glob.glob(str(work / "samples" / "*.dump")) if sample_step(f) < N]
    samples += [f for f in glob.glob(str(work / "samples" / "fluid.*.txt")) if sample_step(f) < N]
    return [f"checkpoint/restart.{N}", f"checkpoint/fluid.{N}.lbm", "work/bed.data",
            *(str(Path(f).relative_to(out)) for f in samples)]


if resume:
    def _check(s):
        if not (isinstance(s.get("step"), int) and s["step"] > 0):
            raise ValueError("no whole step count")
        for f in (f"checkpoint/restart.{s['step']}", f"checkpoint/fluid.{s['step']}.lbm"):
            if f not in s[runident.MANIFEST]:
                raise ValueError(f"the manifest does not list {f}")
    state = runident.read_state(ckpt, "avalanche.py", check=_check, base=out)
    if state["step"] > n_end:
        die(f"--resume: t_end = {P['t_end']:g} s is before the checkpoint's t = {state['step'] * dt:.6g} s "
            f"(continue to a later t_end; the finished part is in {ckpt})")
    # samples written after the committed checkpoint belong to the lost segment
    N = state["step"]
    for f in glob.glob(str(work / "samples" / "*.dump")):
        if sample_step(f) > N:
            os.unlink(f)
    for f in glob.glob(str(work / "samples" / "fluid.*.txt")):
        if sample_step(f) >= N:
            os.unlink(f)

# ---------------------------------------------------------------- the bed as a data file
if not resume:
    Path(work / "bed.data").write_text(liggghtsinput.data_file(
        bed, meta, P["rho_s"], z_top + 20 * d_mean, "LIGGGHTS data file: bed %s (cases/liggghts/avalanche.py)" % args.bed))

yn = "yes" if P["interpolated"] else "no"
LAW = liggghtsinput.contact_law(P)
G_FMT = "%d %d " + " ".join(["%.12g"] * 10)
C_FMT = " ".join(["%.12g"] * 12)   # compute columns are doubles (ids too)


def mean_mobile_mass():
    """Mean mass of the mobile grains [kg]."""
    return float(np.mean(P["rho_s"] * 4.0 / 3.0 * math.pi * bed.r[~bed.fixed].to_numpy() ** 3))


def relax_ke(speed):
    """Kinetic energy [J] of the mobile grains, every one at the mean mass moving at `speed` [m/s]."""
    return 0.5 * int((~bed.fixed).sum()) * mean_mobile_mass() * speed ** 2


def relax_ke_stop():
    """Kinetic energy [J] at which the pre-relaxation loop stops: rms grain speed 1e-6 m/s."""
    return relax_ke(1e-6)


def relax_ke_refuse():
    """Kinetic energy [J] at or above which a relaxation that ran out of steps is refused:
    rms grain speed 1e-3 m/s. Rattlers in a dense bed and the slow compaction of a loose one
    keep the loop from its target; YADE's criterion (unbalanced-force ratio < 0.01) hands
    the paper's beds on with rms grain speeds of ~2e-4 m/s (0.63) to ~1e-3 m/s (0.57), while
    a bed thrown apart by stored overlaps moves at 1e-2 m/s and more."""
    return relax_ke(1e-3)


def relax_block(n0):
    """First segment only: the bed brought to rest under this contact law and the buoyant
    weight, untilted, without fluid (as immersed/yadescene.py relax does in YADE): viscous
    damping with a time m_mean / b = 1000 dt until the rms grain speed < 1e-6 m/s
    (checked every 1000 steps, at most 200000 steps; a bed still above 1e-3 m/s then is
    refused, relax_ke_refuse); then every velocity zeroed and the
    clock reset to step 0 (LIGGGHTS 3.8 has no `set omega`: angular velocities, held by
    the contacts, are not zeroed). Nothing with pre_relax false (the bed starts as given)."""
    if n0 != 0 or not P["pre_relax"]:
        return ""
    m_mean = mean_mobile_mass()
    ke_stop = relax_ke_stop()
    geff = P["g"] * (P["rho_s"] - P["rho_f"]) / P["rho_s"]
    return f"""fix relaxg all gravity {geff!r} vector 0 0 -1
fix relaxv mobile viscous {m_mean / (1000 * dt)!r}
variable relaxke equal ke
variable relaxi loop 200
label relaxloop
run 1000
if "${{relaxke}} < {ke_stop!r}" then "jump SELF relaxdone"
next relaxi
jump SELF relaxloop
label relaxdone
variable relaxstep equal step
print "RELAXED step ${{relaxstep}} ke ${{relaxke}}"
unfix relaxv
unfix relaxg
velocity mobile set 0 0 0
reset_timestep 0
"""


def input_script(n0, nsteps, last):
    """Input of one segment: DEM steps n0 .. n0 + nsteps."""
    if n0 == 0:
        start = liggghtsinput.READ_BED
    else:
        start = f"read_restart ../checkpoint/restart.{n0}\n"
    resume_kw = f" resume ../checkpoint/fluid.{n0}.lbm" if n0 > 0 else ""
    end = "" if last else f"write_restart ../checkpoint/restart.{n0 + nsteps}\n"
    return f"""# generated by cases/liggghts/avalanche.py: segment from DEM step {n0}, {nsteps} steps
{liggghtsinput.SETUP}{start}{liggghtsinput.groups_and_neighbour(d_mean)}{LAW}
timestep {dt!r}
fix integr mobile nve/sphere
{relax_block(n0)}fix grav all gravity {P['g']!r} vector {math.sin(th)!r} 0 {-math.cos(th)!r}
fix fl all lbm/fluid dx {dx!r} z_bottom 0 z_top {z_top!r} rho {P['rho_f']!r} eta {P['eta']!r} &
    lattice_velocity {P['lattice_velocity']!r} collision {P['collision']} interpolated {yn} links_per_node {'yes' if P['links_per_node'] else 'no'} &
    radius_shift {P['radius_shift_dx']!r} top pressure &
    buoyancy yes fixed base profiles {every_f} samples/fluid.{n0}.txt checkpoint ../checkpoint/fluid.*.lbm{resume_kw}
compute cc all pair/gran/local pos id force
dump dg all custom {every_g} samples/grains.*.dump id type xu yu z vx vy vz omegax omegay omegaz radius
dump_modify dg sort id format "{G_FMT}"
dump dc all local {every_c} samples/contacts.*.dump c_cc[1] c_cc[2] c_cc[3] c_cc[4] c_cc[5] c_cc[6] c_cc[7] c_cc[8] c_cc[9] c_cc[10] c_cc[11] c_cc[12]
dump_modify dc format "{C_FMT}"
variable tfl equal f_fl[15]
variable tcp equal f_fl[16]
variable mach equal f_fl[8]
variable sub equal f_fl[11]
variable tau equal f_fl[9]
variable dtl equal f_fl[10]
thermo_style custom step atoms f_fl[7] f_fl[8] cpu
thermo {max(1, min(nsteps, every_f))}
thermo_modify flush yes
run {nsteps}
{end}print "LBMSTATS ${{tfl}} ${{tcp}} ${{mach}} ${{sub}} ${{tau}} ${{dtl}}"
"""


def _die_with_parent():
    """In the liggghts-lbm child, before exec: the kernel kills it when the driver dies (a
    killed driver must not leave an orphan writing into the run folder)."""
    import ctypes
    ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)     # 1 = PR_SET_PDEATHSIG


def run_segment(n0, nsteps, last):
    (work / f"in.seg{n0}").write_text(input_script(n0, nsteps, last))
    env = dict(os.environ, OMP_NUM_THREADS=str(P["threads"]))
    log = work / f"log.seg{n0}"
    with open(log, "w") as fh:
        p = subprocess.run([str(BIN), "-in", f"in.seg{n0}", "-log", "none", "-echo", "none"], cwd=work, env=env,
                           stdout=fh, stderr=subprocess.STDOUT, preexec_fn=_die_with_parent)
    text = log.read_text(errors="replace")
    err = [l for l in text.splitlines() if l.startswith("ERROR")]
    if p.returncode != 0 or err:
        reason = (err[0] if err else text[-500:].replace("\n", " ")).strip()
        # run.json says "failed" with the reason (the committed samples stay in checkpoint/)
        bedio.write_json(out / "run.json", {"status": "failed", "backend": "liggghts", "profile": args.profile,
                                            "bed": str(args.bed), "theta_deg": args.theta, "parameters": P,
                                            "t_end": n0 * dt, "error": reason})
        print(f"avalanche.py: error: liggghts-lbm failed in the segment from step {n0} (status {p.returncode}): "
              f"{reason} (log: {log})", file=sys.stderr)
        sys.exit(1)
    m = re.findall(r"^LBMSTATS (\S+) (\S+) (\S+) (\S+) (\S+) (\S+)$", text, re.M)[-1]
    loop = float(re.findall(r"^Loop time of (\S+)", text, re.M)[-1])
    outpt = re.findall(r"^Outpt\s+time \(%\) = (\S+)", text, re.M)
    return {"time_fluid": float(m[0]), "time_coupling": float(m[1]), "max_mach": float(m[2]), "substeps": int(float(m[3])),
            "tau": float(m[4]), "dt_LBM": float(m[5]), "loop": loop, "output": float(outpt[-1]) if outpt else 0.0,
            "text": text}


# ---------------------------------------------------------------- run, segment by segment
commit = provenance.code_version()
print(f"avalanche: bed {args.bed} (nu_0 = {nu0}, {meta['N_mobile']} mobile grains), theta = {args.theta} deg, "
      f"profile {args.profile}, lattice {meta['L_x'] / dx:.0f} x {meta['L_y'] / dx:.0f} x {nz}, kappa {kappa:.3g}, "
      f"{'resumed at step %d' % state['step'] if resume else 'from rest'}", flush=True)
t_run0 = time.time()
sub_steps = max(1, int(round(dx / P["lattice_velocity"] / dt)))   # DEM steps per fluid step (as the fix)
seg_steps = sub_steps * max(1, int(round(P["checkpoint_every"] / (dt * sub_steps))))
info = None
while state["step"] < n_end:
    n0 = state["step"]
    n = min(seg_steps, n_end - n0)
    last = n0 + n >= n_end
    t0 = time.time()
    info = run_segment(n0, n, last)
    wall = time.time() - t0
    for k in ("time_fluid", "time_coupling"):
        state[k] += info[k]
    state["time_output"] += info["output"]
    rel = re.findall(r"^RELAXED step (\S+) ke (\S+)$", info["text"], re.M)
    if rel:
        state["relax"] = {"steps": int(float(rel[-1][0])), "kinetic_energy_J": float(rel[-1][1])}
        ke, ke_refuse = state["relax"]["kinetic_energy_J"], relax_ke_refuse()

        def refuse_start(msg):   # this first segment's files go: a refused bed leaves no run
            for f in (ckpt, work):
                shutil.rmtree(f, ignore_errors=True)
            die(msg)
        if not ke < ke_refuse:   # the loop ran out (200000 steps) with the grains still moving
            refuse_start(f"pre-relaxation did not reach rest: kinetic energy {ke:.3g} J >= "
                f"{ke_refuse:.3g} J (rms grain speed 1e-3 m/s) after {state['relax']['steps']} steps "
                f"at kn = {P['kn']:.3g} N/m")
        # nu at t = 0 (the relaxed grains of the step-0 dump) against the bed's nu_0
        _, a0 = dump_rows(str(work / "samples" / "grains.0.dump"))
        mob0 = a0[a0[:, 1] == 1]
        state["relax"]["nu_start"] = runsetup.start_packing(mob0[:, 4], mob0[:, 11], meta, refuse_start)
    state["max_mach"] = max(state["max_mach"], info["max_mach"])
    state.update(substeps=info["substeps"], tau=info["tau"], dt_LBM=info["dt_LBM"])
    state["wall"] += wall
    state["segments"] += 1
    state["step"] = n0 + n
    if not last:
        runident.commit_state(ckpt, state, checkpoint_files(state["step"]), base=out)   # the commit point
        for f in glob.glob(str(ckpt / "restart.*")) + glob.glob(str(ckpt / "fluid.*.lbm")):
            if int(re.search(r"\.(\d+)(\.lbm)?$", f).group(1)) < state["step"]:
                os.unlink(f)
    done = state["step"] / n_end
    print(f"avalanche: t = {state['step'] * dt:.4f} / {P['t_end']} s ({100 * done:.1f} %), segment {wall:.0f} s wall, "
          f"max Mach {state['max_mach']:.3f}", flush=True)
wall_run = time.time() - t_run0

# ---------------------------------------------------------------- raw outputs
t_conv0 = time.time()
G_COLS, F_COLS, C_COLS = list(rawschema.GRAINS), list(rawschema.FLUID), list(rawschema.CONTACTS)
Lxy = np.array([meta["L_x"], meta["L_y"]])


gr = []
for f in sorted(glob.glob(str(work / "samples" / "grains.*.dump")), key=sample_step):
    step, a = dump_rows(f)
    if len(a) == 0:
        continue
    t = np.full(len(a), step * dt)
    gr.append(pd.DataFrame({"t": t, "id": a[:, 0].astype("int64") - 1, "x": a[:, 2], "y": a[:, 3], "z": a[:, 4],
                            "vx": a[:, 5], "vy": a[:, 6], "vz": a[:, 7], "wx": a[:, 8], "wy": a[:, 9], "wz": a[:, 10],
                            "r": a[:, 11], "fixed": a[:, 1] == 2}))
grains = pd.concat(gr, ignore_index=True) if gr else pd.DataFrame({c: [] for c in G_COLS})
grains = grains[G_COLS].sort_values(["t", "id"], kind="stable", ignore_index=True)

cr = []
for f in sorted(glob.glob(str(work / "samples" / "contacts.*.dump")), key=sample_step):
    step, a = dump_rows(f)
    if len(a) == 0:
        continue
    xi, xj, ti, tj, fi = a[:, 0:3], a[:, 3:6], a[:, 6].astype("int64"), a[:, 7].astype("int64"), a[:, 9:12]
    l = xj - xi
    l[:, :2] -= Lxy * np.round(l[:, :2] / Lxy)
    nrm = l / np.linalg.norm(l, axis=1)[:, None]
    f12 = -fi                                  # the force recorded is the one on atom i (grain 1), by j
    fn = np.einsum("ij,ij->i", f12, nrm)
    ft = f12 - fn[:, None] * nrm
    df = pd.DataFrame({"t": step * dt, "id1": ti - 1, "id2": tj - 1, "nx": nrm[:, 0], "ny": nrm[:, 1], "nz": nrm[:, 2],
                       "fn": fn, "ftx": ft[:, 0], "fty": ft[:, 1], "ftz": ft[:, 2], "lx": l[:, 0], "ly": l[:, 1],
                       "lz": l[:, 2]})
    # newton off: a pair across a periodic face is computed from both sides; keep one, id1 < id2
    swap = df.id1 > df.id2
    for c in ("nx", "ny", "nz", "lx", "ly", "lz", "ftx", "fty", "ftz"):
        df.loc[swap, c] = -df.loc[swap, c]
    df.loc[swap, ["id1", "id2"]] = df.loc[swap, ["id2", "id1"]].to_numpy()
    df = df.drop_duplicates(["id1", "id2"], keep="first")
    df = df[~((df.fn <= 0) & (np.hypot(np.hypot(df.ftx, df.fty), df.ftz) == 0))]
    cr.append(df)
contacts = pd.concat(cr, ignore_index=True) if cr else pd.DataFrame({c: [] for c in C_COLS})
contacts = contacts[C_COLS].astype({"id1": "int64", "id2": "int64"})
contacts = contacts.sort_values(["t", "id1", "id2"], kind="stable", ignore_index=True)

fl = []
for f in sorted(glob.glob(str(work / "samples" / "fluid.*.txt")), key=sample_step):
    a = np.loadtxt(f, ndmin=2)
    if len(a):
        fl.append(pd.DataFrame(a, columns=F_COLS))
fluid = pd.concat(fl, ignore_index=True) if fl else pd.DataFrame({c: [] for c in F_COLS})
fluid = fluid.drop_duplicates(["t", "z"], keep="last").sort_values(["t", "z"], kind="stable", ignore_index=True)
fluid["t"] = np.round(fluid["t"] / dt) * dt     # the fix prints %.10g

bedio.write_table(out / "grains.parquet", grains)
bedio.write_table(out / "contacts.parquet", contacts)
bedio.write_table(out / "fluid_profiles.parquet", fluid)
time_conv = time.time() - t_conv0

ver = re.search(r"LIGGGHTS \(Version ([^)]*)\)", info["text"]) if info else None
t_done = state["step"] * dt
wall_total = state["wall"] + time_conv   # every committed segment and the conversion of the outputs
run = runjson.make(
    "done", "liggghts", args.profile, args.bed, args.theta, nu0, meta | {"d_mean": d_mean}, P, gvec, t_done,
    derived={"dt_DEM": dt, "dt_LBM": state.get("dt_LBM"), "substeps": state.get("substeps"), "tau": state.get("tau"),
                "lattice": [int(round(meta["L_x"] / dx)), int(round(meta["L_y"] / dx)), nz], "dx": dx,
                "d_over_dx": d_mean / dx, "z_top_fluid": z_top, "kappa": kappa, "sigma_zz_base": sigma_zz,
                "max_mach_seen": state["max_mach"],
                "pre_relaxation": {"note": "dry, untilted, buoyant weight, run contact law, viscous damping "
                                   "(relax_block); then velocities zeroed and t = 0", **state.get("relax", {})}},
    versions={"git_commit": commit, "liggghts": ver.group(1) if ver else "unknown", "engine": "fix lbm/fluid " + commit},
) | {
    "wall_time_s": wall_total,
    "wall_split_s": {"total": wall_total, "fluid": state["time_fluid"],
                     "coupling": state["time_coupling"], "output": state["time_output"] + time_conv,
                     "dem": state["wall"] - state["time_fluid"] - state["time_coupling"] - state["time_output"],
                     "note": "all segments (a resumed run counts the committed ones too); dem includes the "
                             "start of each segment (read restart, rebuild the lattice)"},
    "wall_per_simulated_s": wall_total / max(t_done, 1e-300),
    "resumed": bool(resume), "segments": state["segments"],
}
bedio.write_json(out / "run.json", run)
print(f"avalanche: done, t = {t_done:.4f} s in {wall_run:.1f} s wall; outputs in {out}")
