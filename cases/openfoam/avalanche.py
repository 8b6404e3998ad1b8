"""Immersed granular avalanche (docs/physics.md section 5) with OpenFOAM v1912's DPMFoam: an
unresolved CFD-DEM cross-check of the LBM runs on the same bed.

    python3 cases/openfoam/avalanche.py --bed BED.parquet --profile smoke --theta 26 --out DIR
    ... --set t_end=0.05 --set tile=2    override parameters of the profile
    ... --resume                         continue the DPMFoam run in DIR/case

Same command line as cases/yade/avalanche.py. Checks every input before anything is
written (bed file, profile, theta, mesh versus bed, every grain inside the mesh), writes
the OpenFOAM case into DIR/case (templates in cases/openfoam/templates, Allrun, Allclean),
runs it (blockMesh, DPMFoam inject stage, setgrains.py, DPMFoam run stage) and converts
its output into the raw schema of docs/physics.md section 5 in DIR: grains.parquet,
contacts.parquet (empty: DPMFoam does not write its contacts), fluid_profiles.parquet
and, last, run.json. Modelling choices (buoyancy, fixed grains, contact-law mismatch,
periodicity): cases/openfoam/README.md.

Parameters: the physical ones from immersed/profiles/run/<profile>.yaml (shared with
the YADE backend), the OpenFOAM ones from immersed/profiles/openfoam/<profile>.yaml;
--set key=value overrides either.
"""
from __future__ import annotations

import math
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path
from string import Template

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
# the project's own solvers (plugins/openfoam, built by `make build-inside` into build/openfoam/bin)
SOLVER_BIN = ROOT / "build" / "openfoam" / "bin"
SOLVERS = {"DPMFoamLayered": "layer-averaged void fraction (plugins/openfoam/DPMFoamLayered)",
           "DPMFoam": "the packaged v1912 solver: each grain's volume in the cell of its centre"}



def die(msg):
    print(f"avalanche.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


# ---------------------------------------------------------------- parameters
def parse_args(argv):
    from immersed import runparams
    return runparams.avalanche_args(__doc__, argv, die, resume_help="continue the DPMFoam run in --out")


# the physical parameters this backend uses from the shared (YADE) run profile
SHARED = ("H_f_extra_d", "rho_f", "eta", "rho_s", "g", "mu_s", "kn", "gamma_n", "kt_over_kn", "gamma_t",
          "dt_dem", "t_end", "sample_grains", "sample_fluid", "sample_contacts")
OF_RANGES = {  # the OpenFOAM parameters (immersed/profiles/openfoam): (low, high, inclusive low)
    "tile": (1, 10, True), "cells_per_L": (1, 100, True), "dz_d": (0, 100, False), "poisson": (-1, 0.5, False),
    "mu_wall": (0, 10, True), "dt_factor": (0, 1, False), "length_unit": (0, 1, True), "settle_time": (0, 10, True),
    "alphaMax": (0, 1, False), "mesh_L_x": (0, math.inf, True), "mesh_L_y": (0, math.inf, True),
    "mesh_z_top": (0, math.inf, True)}
INTEGER = ("tile", "cells_per_L")


def load_profile(name, sets):
    """The shared run profile (immersed/runparams.py: ranges, --set) with this backend's
    own parameters (immersed/profiles/openfoam/<name>.yaml) added; returns the SHARED
    physical parameters and the OpenFOAM ones."""
    import yaml
    from immersed import runparams
    fp = runparams.PROFILES / "openfoam" / f"{name}.yaml"
    if not fp.exists():
        known = sorted(set(p.stem for p in (runparams.PROFILES / "openfoam").glob("*.yaml")) & set(runparams.known_profiles()))
        die(f"--profile = '{name}' is not one of {known}")
    own = yaml.safe_load(fp.read_text())
    P = runparams.load(name, sets, die, extra=own, ranges=OF_RANGES)
    runparams.require_lbm_fluid(P, die)
    P = {k: P[k] for k in (*SHARED, *own)}
    if P.get("solver") not in SOLVERS:
        die(f"solver = {P.get('solver')} must be one of {', '.join(SOLVERS)} "
            f"({'; '.join(f'{k}: {v}' for k, v in SOLVERS.items())})")
    for k in INTEGER:
        if float(P[k]) != int(P[k]):
            die(f"{k} = {P[k]} must be a whole number")
        P[k] = int(P[k])
    return P


def check_bed(path, P):
    """Read and check the bed against the mesh it will get; returns (grains, meta, mesh)."""
    import numpy as np
    import pandas as pd
    p = Path(path)
    stem = p.with_suffix("") if p.suffix in (".parquet", ".csv", ".json") else p
    if not Path(f"{stem}.json").exists() or not (Path(f"{stem}.parquet").exists() or Path(f"{stem}.csv").exists()):
        die(f"--bed: no such bed file '{path}' (need {stem}.parquet or .csv and {stem}.json; "
            "prepare it with cases/yade/prepare.py)")
    try:
        meta = __import__("json").loads(Path(f"{stem}.json").read_text())
        raw = pd.read_parquet(f"{stem}.parquet") if Path(f"{stem}.parquet").exists() else pd.read_csv(f"{stem}.csv")
        for k in ("L_x", "L_y", "z_base", "H_s", "d_mean"):
            float(meta[k])
        for c in ("id", "x", "y", "z", "r"):
            raw[c].to_numpy(float)
    except (ValueError, KeyError, OSError) as e:
        die(f"--bed '{path}': unreadable bed ({type(e).__name__}: {e})")
    d = float(meta["d_mean"])
    tile = P["tile"]
    Lx, Ly = tile * float(meta["L_x"]), tile * float(meta["L_y"])
    for ax, L, key in (("x", Lx, "mesh_L_x"), ("y", Ly, "mesh_L_y")):
        m = P[key]
        if m > 0 and abs(m - L) > 1e-9 * L:
            what = "wider than" if L > m else "narrower than"
            die(f"--bed '{path}': the bed ({tile} x L_{ax} = {L:.6g} m) is {what} the mesh ({key} = {m:.6g} m); "
                f"the periodic mesh must be exactly tile x L_{ax} of the bed")
    z_top_auto = float(meta["z_base"]) + float(meta["H_s"]) + P["H_f_extra_d"] * d
    z_top = P["mesh_z_top"] if P["mesh_z_top"] > 0 else z_top_auto
    nz = max(1, int(math.ceil(z_top / (P["dz_d"] * d) - 1e-9)))
    if P["mesh_z_top"] > 0:          # given: cells of height close to dz_d d, exactly z_top
        nz = max(1, int(round(z_top / (P["dz_d"] * d))))
    else:
        z_top = nz * P["dz_d"] * d
    # every grain inside the (untiled) mesh: x, y in [0, L), whole sphere in 0 <= z <= z_top
    x, y, z, r = (raw[c].to_numpy(float) for c in "xyzr")
    tol = 1e-9 * d
    out = ((x < 0) | (x >= float(meta["L_x"])) | (y < 0) | (y >= float(meta["L_y"]))
           | (z - r < -tol) | (z + r > z_top + tol) | ~np.isfinite(x + y + z + r))
    if out.any():
        i = int(np.flatnonzero(out)[0])
        die(f"--bed '{path}': grain {int(raw['id'].iloc[i])} at ({x[i]:.4g}, {y[i]:.4g}, {z[i]:.4g}) m, r = {r[i]:.3g} m "
            f"lies outside the mesh [0, {meta['L_x']:.4g}) x [0, {meta['L_y']:.4g}) x [0, {z_top:.4g}] m")
    from immersed import runsetup
    grains, meta = runsetup.read_bed_checked(path, die)   # format, nu_0 range (not its grains': see README)
    n = P["cells_per_L"] * tile
    mesh = {"L_x": Lx, "L_y": Ly, "z_top": z_top, "nx": n, "ny": n, "nz": nz,
            "dx": Lx / n, "dy": Ly / n, "dz": z_top / nz}
    if min(mesh["dx"], mesh["dy"]) < 2 * (2 * grains.r.max()):
        die(f"cells_per_L = {P['cells_per_L']}: lateral cells of {min(mesh['dx'], mesh['dy']) / d:.3g} d are "
            f"smaller than two grain diameters (unresolved CFD-DEM needs cells >> d)")
    return grains, meta, mesh


def tiled(grains, meta, tile):
    """The bed repeated tile x tile times in x, y (ids k N + id, k the copy)."""
    import pandas as pd
    if tile == 1:
        return grains.reset_index(drop=True)
    n = len(grains)
    parts = []
    for a in range(tile):
        for b in range(tile):
            g = grains.copy()
            g["x"] += a * meta["L_x"]
            g["y"] += b * meta["L_y"]
            g["id"] += (a * tile + b) * n
            parts.append(g)
    return pd.concat(parts, ignore_index=True)


# ---------------------------------------------------------------- contact law
def contact_params(P, grains, meta, theta):
    """pairSpringSliderDashpot (b = 1) parameters closest to docs/physics.md section 2, and its mismatch.

    v1912, lengths in the case's unit ell: f_n = k_N delta - eta_N v_n with
    k_N = 4/3 sqrt(R) E*, E* = E / (2 (1 - nu^2)), R = r_A r_B / (r_A + r_B);
    eta_N = alpha sqrt(M k_N) delta^(1/4), M the reduced mass; tangential
    k_T = 8 sqrt(R delta) G*, G* = G / (2 (2 - nu)), G = E / (2 (1 + nu)), damping
    eta_T = eta_N; Coulomb slip resets the tangential spring to zero.
    A stiffness [kg/s2] does not depend on the length unit, but sqrt(R) and sqrt(delta) do:
    the case is written in the length unit ell that gives k_T / k_N = kt_over_kn at the
    reference overlap delta_ref (k_N = kn at the mean pair by the choice of E).
    """
    d = meta["d_mean"]
    mob = grains[~grains.fixed]
    nu = P["poisson"]
    m_ref = P["rho_s"] * math.pi * d ** 3 / 6
    M_ref = m_ref / 2
    sigma_mid = meta["nu_0"] * (P["rho_s"] - P["rho_f"]) * P["g"] * max(math.cos(theta), 0.1) * meta["H_s"] / 2
    delta_ref = sigma_mid * d * d / P["kn"]           # overlap of a contact carrying sigma_zz(H_s / 2) d^2 [m]
    if P["length_unit"] > 0:
        ell = P["length_unit"]
    elif P["kt_over_kn"] > 0:   # k_T/k_N = 6 sqrt(delta/ell) G*/E* = 3 sqrt(delta/ell) (1 - nu)/(2 - nu)
        ell = delta_ref / (P["kt_over_kn"] * (2 - nu) / (3 * (1 - nu))) ** 2
    else:
        ell = 1.0
    R_ref = d / 4 / ell                                 # two grains of the mean diameter [ell]
    Estar = P["kn"] / (4.0 / 3.0 * math.sqrt(R_ref))
    E = 2 * (1 - nu ** 2) * Estar
    dl = delta_ref / ell
    alpha = P["gamma_n"] / (math.sqrt(M_ref * P["kn"]) * dl ** 0.25)
    Gstar = E / (2 * (1 + nu)) / (2 * (2 - nu))
    kT_ref = 8 * math.sqrt(R_ref * dl) * Gstar
    r = mob.r.to_numpy() / ell
    # wall (the flat floor): v1912 wallSpringSliderDashpot, k_N = 4/3 sqrt(r) E*_w with
    # 1/E*_w = (1 - nu^2)/E + (1 - nu_w^2)/E_w, nu_w = nu; kn at r = d/2
    Estar_w = P["kn"] / (4.0 / 3.0 * math.sqrt(d / 2 / ell))
    inv = 1 / Estar_w - (1 - nu ** 2) / E
    E_wall = (1 - nu ** 2) / inv if inv > 0 else 1e3 * E
    alpha_wall = P["gamma_n"] / (math.sqrt(m_ref * P["kn"]) * dl ** 0.25)
    zeta = P["gamma_n"] / (2 * math.sqrt(M_ref * P["kn"]))
    return {"length_unit_m": ell, "youngsModulus": E, "poissonsRatio": nu, "Estar": Estar, "alpha": alpha,
            "b": 1.0, "E_wall": E_wall, "alpha_wall": alpha_wall, "delta_ref_m": delta_ref,
            "kn_at_mean_pair": P["kn"],
            "kn_range": [4 / 3 * math.sqrt(r.min() / 2) * Estar, 4 / 3 * math.sqrt(r.max() / 2) * Estar],
            "kn_scaling": "(R/R_mean_pair)^(1/2)",
            "gamma_n_at_delta_ref_mean_pair": P["gamma_n"],
            "gamma_n_scaling": "(delta/delta_ref)^(1/4) (M/M_mean_pair)^(1/2) (k_N/kn)^(1/2)",
            "kt_at_delta_ref": kT_ref, "kt_over_kn_at_delta_ref": kT_ref / P["kn"],
            "kt_scaling": "(R/R_mean_pair)^(1/2) (delta/delta_ref)^(1/2)",
            "kt_over_kn_spec": P["kt_over_kn"], "gamma_t": "eta_N (docs/physics.md section 2: %g)" % P["gamma_t"],
            "restitution_spec_linear": math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2)) if zeta < 1 else 0.0,
            "tangential_slip": "spring reset to 0 on Coulomb slip (docs/physics.md section 2: capped at mu f_n)"}


# ---------------------------------------------------------------- case writing
def body_force(P, theta):
    """constant/g: gravity tilted by theta, g (sin theta, 0, -cos theta)."""
    import numpy as np
    return np.array([P["g"] * math.sin(theta), 0.0, -P["g"] * math.cos(theta)])


def bedio_json(path, obj):
    from immersed import bedio
    bedio.write_json(path, obj)


def fill(name, **kw):
    return Template((HERE / "templates" / name).read_text()).substitute(**{k: str(v) for k, v in kw.items()})


def foam_vec(v):
    return "(" + " ".join(repr(float(a)) for a in v) + ")"


def write_case(case, P, grains, meta, mesh, theta, cp, dt):
    """The OpenFOAM case in the length unit ell = cp["length_unit_m"] (mass in kg, time in s)."""
    import numpy as np
    from immersed import foamio
    ell = cp["length_unit_m"]
    sysd, const, zero = case / "system", case / "constant", case / "0"
    for f in (sysd, const, zero):
        f.mkdir(parents=True, exist_ok=True)
    g = body_force(P, theta) / ell                       # [ell/s2]
    Lx, Ly, zt = mesh["L_x"] / ell, mesh["L_y"] / ell, mesh["z_top"] / ell
    (sysd / "blockMeshDict").write_text(fill("blockMeshDict", Lx=repr(Lx), Ly=repr(Ly), ztop=repr(zt),
                                             nx=mesh["nx"], ny=mesh["ny"], nz=mesh["nz"]))
    n_end = int(round(P["t_end"] / dt))
    w = max(1, int(round(min(P["sample_grains"], P["sample_fluid"]) / dt)))
    dt_inject = 1e-12
    solver = P["solver"]
    (sysd / "controlDict.inject").write_text(fill("controlDict", STAGE="inject", dt_inject=dt_inject, solver=solver,
                                                  endTime=dt_inject, deltaT=dt_inject, writeSteps=1))
    (sysd / "controlDict.run").write_text(fill("controlDict", STAGE="run", dt_inject=dt_inject, solver=solver,
                                               endTime=repr(n_end * dt), deltaT=repr(dt), writeSteps=w))
    for f in ("fvSchemes", "fvSolution"):
        shutil.copy(HERE / "templates" / f, sysd / f)
    rho_f, rho_s = P["rho_f"] * ell ** 3, P["rho_s"] * ell ** 3      # [kg/ell3]
    (const / "transportProperties").write_text(fill("transportProperties", rho_f=repr(rho_f),
                                                    nu=repr(P["eta"] / P["rho_f"] / ell ** 2)))
    shutil.copy(HERE / "templates" / "turbulenceProperties.air", const / "turbulenceProperties.air")
    gvec = lambda v: fill("g", gx=repr(float(v[0])), gy=repr(float(v[1])), gz=repr(float(v[2])))  # noqa: E731
    (const / "g.run").write_text(gvec(g))
    (const / "g").write_text(gvec(g))
    settle = P["settle_time"] > 0
    g0 = body_force(P, 0.0) / ell
    if settle:
        (const / "g.settle").write_text(gvec(g0))
    shutil.copy(HERE / "templates" / "U.air", zero / "U.air")
    # hydrostatic kinematic pressure of g, 0 at (L_x/2, ., z_top): the initial field and the top values
    nx, ny, nz = mesh["nx"], mesh["ny"], mesh["nz"]
    xc = (np.arange(nx) + 0.5) * Lx / nx
    zc = (np.arange(nz) + 0.5) * zt / nz
    hyd = lambda gg: ((gg[0] * (xc[None, None, :] - Lx / 2) + gg[2] * (zc[:, None, None] - zt))  # noqa: E731
                      * np.ones((nz, ny, nx))).ravel()
    lst = lambda v: f"nonuniform List<scalar> {len(v)}(" + " ".join(repr(float(a)) for a in v) + ")"  # noqa: E731
    top = lambda gg: "uniform 0" if nx == 1 else lst(np.tile(gg[0] * (xc - Lx / 2), ny))  # noqa: E731
    p_run = lambda internal: fill("p", p_internal=internal, p_top=top(g), jump=repr(float(g[0] * Lx)))  # noqa: E731
    if settle:
        p0 = fill("p", p_internal=lst(hyd(g0)), p_top=top(g0), jump=repr(float(g0[0] * Lx)))
        (zero / "p").write_text(p0)
        (zero / "p.settle").write_text(p0)
        (zero / "p.run").write_text(p_run("P_INTERNAL_FROM_TILT"))
        bedio_json(const / "tilt.json", {"ncell": nx * ny * nz, "p_hyd_settle": hyd(g0).tolist(),
                                         "p_hyd_run": hyd(g).tolist()})
        n_settle = int(round(P["settle_time"] / dt))
        (sysd / "controlDict.settle").write_text(fill("controlDict", STAGE="settle", dt_inject=dt_inject, solver=solver,
                                                      endTime=repr(n_settle * dt), deltaT=repr(dt),
                                                      writeSteps=n_settle))
    else:
        (zero / "p").write_text(p_run(lst(hyd(g))))
    inj = ("        bed\n        {\n            type            manualInjection;\n            massTotal       0;\n"
           "            parcelBasisType fixed;\n            nParticle       1;\n            SOI             0;\n"
           '            positionsFile   "bedPositions";\n            U0              (0 0 0);\n'
           "            sizeDistribution { type fixedValue; fixedValueDistribution { value %r; } }\n"
           "        }" % (meta["d_mean"] / ell))
    common = dict(rho_s=repr(rho_s), E=repr(cp["youngsModulus"]), poisson=P["poisson"], alphaMax=P["alphaMax"],
                  maxInteractionDistance=repr(float(2 * grains.r.max() * 1.001 / ell)), alpha=repr(cp["alpha"]),
                  mu_s=P["mu_s"], mu_wall=P["mu_wall"], E_wall=repr(cp["E_wall"]), alpha_wall=repr(cp["alpha_wall"]))
    (const / "kinematicCloudProperties.inject").write_text(fill("kinematicCloudProperties", STAGE="inject",
                                                                INJECTION=inj, **common))
    (const / "kinematicCloudProperties.run").write_text(fill("kinematicCloudProperties", STAGE="run",
                                                             INJECTION="", **common))
    xyz = grains[["x", "y", "z"]].to_numpy() / ell
    (const / "bedPositions").write_text(foamio.header("vectorField", "bedPositions", "constant")
                                        + f"{len(grains)}\n(\n" + "\n".join(foam_vec(v) for v in xyz) + "\n)\n")
    with open(const / "grains.csv", "w") as f:        # case units (ell, kg/ell3)
        f.write("id,x,y,z,r,fixed,rho\n")
        for row, (x, y, z) in zip(grains.itertuples(), xyz):
            f.write(f"{int(row.id)},{float(x)!r},{float(y)!r},{float(z)!r},{float(row.r / ell)!r},"
                    f"{int(row.fixed)},{rho_s!r}\n")
    for f in ("Allrun", "Allclean", "setgrains.py", "tilt.py"):   # they import immersed.foamio
        shutil.copy(HERE / f, case / f)
    return n_end, w


CODE_DIRECTIVES = re.compile(rb"#codeStream|#calc|#includeFunc|\bcoded[A-Za-z]*\b|\bsystemCall\b|\bdynamicCode\b|"
                             rb"\blibs\b|#include")


def check_case_is_data(case):
    """On --resume, after the driver has rewritten its own files (Allrun, scripts, system/ and
    constant/ dictionaries): the files left from the earlier process (time folders, mesh,
    clouds) must be data. OpenFOAM compiles and runs #codeStream / #calc / coded boundary
    conditions and function objects and loads `libs`; the project's templates use none of
    them, so any such directive was planted: refused with one line, exit 65."""
    for f in sorted(case.rglob("*")):
        if not f.is_file() or f.suffix in (".py", ".csv") or f.name in ("Allrun", "Allclean") \
                or f.name.startswith("log."):
            continue
        with open(f, "rb") as fh:
            head = fh.read(64 << 20)
        m = CODE_DIRECTIVES.search(head)
        if m:
            from immersed import runident
            runident.unreadable_checkpoint("avalanche.py", case, f"{f.relative_to(case)} holds the code directive "
                                           f"{m.group(0).decode(errors='replace')!r} (a run folder is data)")


# ---------------------------------------------------------------- conversion
def time_dirs(case):
    out = []
    for p in case.iterdir():
        if p.is_dir():
            try:
                out.append((float(p.name), p))
            except ValueError:
                pass
    return sorted(out)


def run_watched(case, resume, limit, ell, poll_s=30.0):
    """Run Allrun; every poll_s seconds read the grain velocities of the newest complete time
    folder and stop the run (its process group) as soon as a grain runs away
    (immersed/runaway.py), instead of letting a blown-up run go on to t_end.
    Returns (exit status, None) or (None, (t, speed)) for a runaway."""
    import os
    import signal
    import numpy as np
    from immersed import foamio, runaway
    proc = subprocess.Popen(["sh", str(case / "Allrun")] + (["-resume"] if resume else []), start_new_session=True)
    seen = None
    while True:
        try:
            return proc.wait(timeout=poll_s), None
        except subprocess.TimeoutExpired:
            pass
        dirs = [d for d in time_dirs(case) if d[0] > 0]
        for t, d in dirs[-2:-1]:                  # the newest folder may still be written
            if t == seen:
                continue
            seen = t
            try:
                u = foamio.read_lagrangian_field(d / "lagrangian" / "kinematicCloud" / "U") * ell
            except (OSError, ValueError):
                continue
            fastest = runaway.runaway_speed(np.sqrt((np.asarray(u, float) ** 2).sum(axis=1)), limit)
            if fastest is not None:
                os.killpg(proc.pid, signal.SIGTERM)
                proc.wait()
                return None, (t, fastest)


def solid_fraction_layers(solver, z, r, mesh):
    """Solid fraction of each cell layer from the grains' heights z and radii r, as the solver
    defines it: DPMFoamLayered splits each grain's volume between the layers by its exact
    sphere-slab volumes (the part below z = 0 in the lowest layer, above z_top in the highest);
    DPMFoam puts it whole in the layer of its centre."""
    import numpy as np
    from immersed import bedio
    nz, dz = mesh["nz"], mesh["dz"]
    V = mesh["L_x"] * mesh["L_y"] * dz
    if solver == "DPMFoam":
        k = np.clip((np.asarray(z) / dz).astype(int), 0, nz - 1)
        return np.bincount(k, weights=4 / 3 * math.pi * np.asarray(r) ** 3, minlength=nz) / V
    faces = np.arange(nz + 1) * dz
    faces[0], faces[-1] = -np.inf, np.inf
    return np.array([np.sum(bedio.volume_below(z, r, faces[k + 1]) - bedio.volume_below(z, r, faces[k]))
                     for k in range(nz)]) / V


def convert(case, P, grains, mesh, dt, gc, ell):
    """The case's time folders -> grains and fluid-profile frames of the raw schema."""
    import numpy as np
    import pandas as pd
    from immersed import foamio
    parcels = pd.read_csv(case / "constant" / "parcels.csv")
    ids = parcels.sort_values("origId")["id"].to_numpy()
    by_id = grains.set_index("id")
    r_of, fixed_of = by_id.r, by_id.fixed
    n = len(grains)
    Lx, Ly = mesh["L_x"], mesh["L_y"]
    ncell = mesh["nx"] * mesh["ny"] * mesh["nz"]
    layer = np.arange(ncell) // (mesh["nx"] * mesh["ny"])
    xc = (np.arange(ncell) % mesh["nx"] + 0.5) * mesh["dx"]
    zcell = (layer + 0.5) * mesh["dz"]
    p_hyd = gc[0] * (xc - Lx / 2) + gc[2] * (zcell - mesh["z_top"])    # kinematic [m2/s2], 0 at the top centre
    zc = (np.arange(mesh["nz"]) + 0.5) * mesh["dz"]
    eg = max(1, int(round(P["sample_grains"] / dt)))
    ef = max(1, int(round(P["sample_fluid"] / dt)))
    prev = by_id.loc[ids, ["x", "y", "z"]].to_numpy()     # unwrapping reference (t = 0: the bed)
    G, F = [], []
    for t, p in time_dirs(case):
        step = int(round(t / dt))
        cl = p / "lagrangian" / "kinematicCloud"
        if (step % eg == 0) and (cl / "origId").exists():
            orig = foamio.read_lagrangian_field(cl / "origId").astype(int)
            if len(orig) != n:
                raise RuntimeError(f"{p.name}: {len(orig)} parcels, {n} grains (a grain left the mesh)")
            order = np.argsort(orig)
            if t == 0:
                pos = foamio.read_positions(cl / "positions")[order] * ell
            else:
                pos = foamio.read_positions(cl / "positions")[order] * ell
            U = foamio.read_lagrangian_field(cl / "U")[order] * ell
            dd = foamio.read_lagrangian_field(cl / "d")[order]                # [ell]
            rho = foamio.read_lagrangian_field(cl / "rho")[order]             # [kg/ell3]
            am = foamio.read_lagrangian_field(cl / "angularMomentum")[order]  # [kg ell2/s]
            inertia = 0.1 * rho * math.pi * dd ** 3 / 6 * dd ** 2            # sphere: m d^2 / 10 [kg ell2]
            w = am / inertia[:, None]                                          # [1/s]
            # unwrap x, y: the nearest periodic image of the previous sample (grains move << L/2)
            for a, L in ((0, Lx), (1, Ly)):
                pos[:, a] = prev[:, a] + (pos[:, a] - prev[:, a]) - L * np.round((pos[:, a] - prev[:, a]) / L)
            prev = pos.copy()
            G.append(pd.DataFrame({"t": step * dt, "id": ids, "x": pos[:, 0], "y": pos[:, 1], "z": pos[:, 2],
                                   "vx": U[:, 0], "vy": U[:, 1], "vz": U[:, 2], "wx": w[:, 0], "wy": w[:, 1],
                                   "wz": w[:, 2], "r": r_of.loc[ids].to_numpy(), "fixed": fixed_of.loc[ids].to_numpy()}))
        if step % ef == 0 and (p / "p").exists():
            pk = foamio.read_internal_field(p / "p", ncell) * ell ** 2
            Uf = foamio.read_internal_field(p / "U.air", ncell) * ell
            al = foamio.read_internal_field(p / "alpha.air", ncell) if (p / "alpha.air").exists() else None
            cnt = np.bincount(layer, minlength=mesh["nz"])
            mean = lambda v: np.bincount(layer, weights=v, minlength=mesh["nz"]) / cnt  # noqa: E731
            if al is None:   # t = 0 (no alpha.air yet): the solver's definition from the grains
                zz = G[-1].z.to_numpy() if G and G[-1].t.iloc[0] == step * dt else by_id.loc[ids, "z"].to_numpy()
                rr = by_id.loc[ids, "r"].to_numpy()
                sf = np.minimum(solid_fraction_layers(P["solver"], zz, rr, mesh), P["alphaMax"])
            else:
                sf = 1 - mean(al)
            F.append(pd.DataFrame({"t": step * dt, "z": zc, "p_f": P["rho_f"] * mean(pk - p_hyd), "ux": mean(Uf[:, 0]),
                                   "uy": mean(Uf[:, 1]), "uz": mean(Uf[:, 2]), "solid_fraction": sf}))
    g = pd.concat(G, ignore_index=True)
    from immersed import rawschema
    f = pd.concat(F, ignore_index=True) if F else pd.DataFrame(columns=list(rawschema.FLUID))
    g["id"] = g["id"].astype("int64")
    g["fixed"] = g["fixed"].astype(bool)
    return g, f


def empty_contacts():
    import pandas as pd
    from immersed import rawschema
    return pd.DataFrame({c: pd.Series(dtype="int64" if k == "i" else "float64") for c, k in rawschema.CONTACTS.items()})


def openfoam_version():
    try:
        out = subprocess.run(["DPMFoam", "-help"], capture_output=True, text=True, timeout=60).stdout
        m = re.search(r"(v\d{4}\S*)", out)
        return m.group(1) if m else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


# ---------------------------------------------------------------- main
def main(argv=None):
    import os
    os.environ["PATH"] = f"{SOLVER_BIN}{os.pathsep}{os.environ.get('PATH', '')}"   # the project's solvers
    args = parse_args(sys.argv[1:] if argv is None else argv)
    P = load_profile(args.profile, args.set)
    if not 0 <= args.theta < 45:
        die(f"--theta = {args.theta} must be in [0, 45) degrees")
    grains0, meta, mesh = check_bed(args.bed, P)
    if shutil.which("DPMFoam") is None or shutil.which("blockMesh") is None:
        die("DPMFoam/blockMesh not on PATH: run inside the project runtime (containers/run)")
    if shutil.which(P["solver"]) is None:
        die(f"solver = {P['solver']}: no such program in {SOLVER_BIN} or on PATH; build it with "
            "`make build` (containers/run make build-inside)")
    from immersed import bedio
    theta = math.radians(args.theta)
    grains = tiled(grains0, meta, P["tile"])
    cp = contact_params(P, grains, meta, theta)
    dt = P["dt_dem"] * P["dt_factor"]
    if P["t_end"] < max(P["sample_grains"], P["sample_fluid"]) * (1 - 1e-9):
        die(f"t_end = {P['t_end']} s must be >= the sampling intervals sample_grains = {P['sample_grains']} s, "
            f"sample_fluid = {P['sample_fluid']} s")
    m_min = P["rho_s"] * math.pi / 6 * (2 * grains.r[~grains.fixed].min()) ** 3
    t_contact = math.pi * math.sqrt(m_min / 2 / P["kn"])
    if dt > t_contact / 8:
        die(f"dt_dem = {dt} s must resolve the contact: <= contact duration / 8 = {t_contact / 8:.3g} s")
    nu0 = meta["nu_0"]
    sigma_zz = nu0 * (P["rho_s"] - P["rho_f"]) * P["g"] * meta["H_s"] * math.cos(theta)
    kappa = P["kn"] / (sigma_zz * meta["d_mean"]) if sigma_zz > 0 else math.inf

    prep_kn = (meta.get("preparation") or {}).get("kn")
    if "source_run" not in meta and prep_kn and abs(prep_kn / P["kn"] - 1) > 0.01 and not P["settle_time"]:
        print(f"avalanche.py: warning: the bed was prepared with kn = {prep_kn:g} N/m and this run's kn is "
              f"{P['kn']:g} N/m: DPMFoam does not relax it first, so its contacts spring back at t = 0 "
              f"(README.md, 'Starting state'); start from a relaxed state (cases/yade/bed_from_run.py)",
              file=sys.stderr)
    out = Path(args.out)
    case = out / "case"
    resume = args.resume and (case / "constant" / "ready").exists()
    if args.resume and not resume:
        print(f"avalanche.py: nothing to resume in {case}, starting from the bed", file=sys.stderr)
    from immersed import runident  # immersed/runident.py: run identity, folder lock
    ident = runident.identity(grains, meta, P, "openfoam", args.profile, args.theta)
    runident.open_run_folder(out, case, ident, resume, die)   # one writer; every input is checked above
    for f in ("run.json",):                      # a previous run's marker of completion
        (out / f).unlink(missing_ok=True)
    if not resume:
        if case.exists():
            shutil.rmtree(case)
        runident.clear_stale_outputs(out)
        runident.write_identity(case, ident)
    n_end, w = write_case(case, P, grains, meta, mesh, theta, cp, dt)
    if resume:
        check_case_is_data(case)
    print(f"avalanche.py: bed {args.bed} (nu_0 = {nu0}, {meta['N_mobile']} mobile grains, tile {P['tile']}), "
          f"theta = {args.theta} deg, profile {args.profile}, mesh {mesh['nx']}x{mesh['ny']}x{mesh['nz']}, "
          f"{n_end} steps of {dt} s, kappa {kappa:.3g}, {'resuming' if resume else 'from rest'}", flush=True)
    wall_file = case / "wall_s"                  # wall time of the earlier processes of this run
    wall_before = float(wall_file.read_text()) if resume and wall_file.exists() else 0.0
    from immersed import runaway
    limit = runaway.speed_limit(P["g"], mesh["z_top"])
    t0 = time.time()
    rc, bad = run_watched(case, resume, limit, cp["length_unit_m"])
    wall = wall_before + time.time() - t0        # the whole run (a killed process's share is lost)
    wall_file.write_text(repr(wall))

    def diverged(bad, what):
        die(f"DPMFoam diverged: a grain moves at {bad[1]:.3g} m/s at t = {bad[0]:.6g} s, above the "
            f"{limit:.3g} m/s that gravity can give in this cell (immersed/runaway.py); {what}, the case "
            f"is kept in {case}")
    if bad:
        diverged(bad, "stopped, nothing written")
    if rc != 0:
        log = case / "log.DPMFoam"
        tail = log.read_text()[-2000:] if log.exists() else ""
        die(f"Allrun failed (exit {rc}) after {wall:.0f} s; see logs in {case}\n{tail}")
    tlast = time_dirs(case)[-1][0]
    if abs(tlast - n_end * dt) > 0.5 * dt:
        die(f"DPMFoam stopped at t = {tlast} s before t_end = {n_end * dt} s; see {case}/log.DPMFoam")
    g, f = convert(case, P, grains, mesh, dt, body_force(P, theta), cp["length_unit_m"])
    bad = runaway.first_runaway(g, limit)        # every sample, also those the watch skipped
    if bad:
        diverged(bad, "nothing written")
    bedio.write_table(out / "grains.parquet", g)
    bedio.write_table(out / "fluid_profiles.parquet", f)
    bedio.write_table(out / "contacts.parquet", empty_contacts())
    from immersed import provenance
    commit = provenance.code_version()
    tile = P["tile"]
    gvec = [P["g"] * math.sin(theta), 0.0, -P["g"] * math.cos(theta)]
    from immersed import runjson
    geometry = {"L_x": mesh["L_x"], "L_y": mesh["L_y"], "z_base": meta["z_base"], "H_s": meta["H_s"],
                "N_mobile": meta["N_mobile"] * tile ** 2, "N_fixed": meta["N_fixed"] * tile ** 2,
                "d_mean": meta["d_mean"]}
    derived = {"dt_DEM": dt, "dt_CFD": dt, "substeps": 1, "mesh_cells": [mesh["nx"], mesh["ny"], mesh["nz"]],
               "cell_size": [mesh["dx"], mesh["dy"], mesh["dz"]], "cell_over_d": mesh["dx"] / meta["d_mean"],
               "z_top_fluid": mesh["z_top"], "kappa": kappa, "sigma_zz_base": sigma_zz,
               "contact_duration_min_pair": t_contact, "contact_model": cp}
    versions = {"git_commit": commit, "openfoam": openfoam_version(), "solver": P["solver"]}
    run = runjson.make("done", "openfoam", args.profile, args.bed, args.theta, nu0, geometry, P, gvec, n_end * dt,
                       derived, versions) | {
        "tile": tile, "bed_L_x": meta["L_x"], "bed_L_y": meta["L_y"], "settle_time": P["settle_time"],
        "nu_at_t0": bedio.bed_packing_fraction(g[g.t == 0], {**meta, "L_x": mesh["L_x"], "L_y": mesh["L_y"]}),
        "contacts": "not exposed: DPMFoam v1912 (pairCollision) keeps contact forces internal; contacts.parquet "
                    "is empty with the schema's columns",
        "buoyancy": "grains: the gravity particle force (rho_s - rho_f) V g (its factor 1 - rho_f/rho_s); fluid: "
                    "body force rho_f g balanced hydrostatically (z by p, x by a fixed jump g_x L_x of p across the "
                    "cyclic x patches: no mean excess gradient along x); p_f = rho_f (p - g . (r - r_top)), "
                    "r_top = (L_x/2, ., z_top)",
        "fixed_grains": "NOT held: the bed's base grains are ordinary grains (density rho_s) resting on a flat "
                        f"no-slip floor of friction mu_wall = {P['mu_wall']}; DPMFoam v1912 cannot hold a parcel in "
                        "place under gravity (cases/openfoam/README.md); fixed = True marks them in the outputs",
        "wall_time_s": wall, "wall_per_simulated_s": wall / (n_end * dt), "resumed": bool(resume),
    }
    bedio.write_json(out / "run.json", run)
    print(f"avalanche.py: done, t = {n_end * dt:.4f} s in {wall:.1f} s wall; outputs in {out}")


if __name__ == "__main__":
    main()
