"""Permeability of random periodic sphere packings with the LBM core, against
van der Hoef, Beetstra & Kuipers (J. Fluid Mech. 528, 233, 2005).

This is the numerical check that sets the production boundary scheme of the sphere
surfaces: a bed that drains too fast creeps too fast (docs/physics.md, section 3).

Problem. A periodic cube of fixed spheres (immersed/packing.py); the fluid is
driven by a uniform body acceleration g along x, which on the fluid is the same as a mean
pressure gradient G = rho g. Steady Stokes flow (Re = rho U_s d / eta ~ 1e-2) gives Darcy's
law U_s = k G / eta, so

    k = eta U_s / (rho g),      U_s = (sum of u_x over the fluid nodes) / (all nodes)

(U_s the superficial velocity). The normalised drag of van der Hoef et al. is
F = F_d / (3 pi eta d U_s), F_d the drag per sphere (= (1 - phi) x the total fluid force
on a sphere in pressure-driven flow); for a monodisperse array F_d = (1 - phi) G V / N,
hence k = (1 - phi) d^2 / (18 phi F). Their fit of the random arrays at Re -> 0 is

    F(phi) = 10 phi / (1 - phi)^2 + (1 - phi)^2 (1 + 1.5 sqrt(phi))

(the first term is Carman-Kozeny with the constant 180); for the polydisperse packings
here d is the Sauter mean diameter sum d^3 / sum d^2 (their bidisperse results collapse
on it; it is 1.3 % above d_mean for diameters uniform over a ratio 1.33).

Numerics. SI in, SI out: the lattice follows from the mean diameter, d/dx, the lattice
velocity c = dx/dt and the viscosity eta, as in the avalanche runs (tau = 1/2 +
3 eta dt / (rho dx^2)); TRT collision with Lambda = 3/16. `--scheme halfway` is half-way
bounce-back on the staircase surface, `bfl` the linear interpolated bounce-back of
Bouzidi, Firdaouss & Lallemand (2001) with the per-sphere mass balance (the production
choice of the run profiles). The box side is a whole number of cells (the actual d/dx is
recorded). A run is steady when U_s changes by less than `rtol` over one pore diffusion
time (0.05 d^2 / nu); U_s is read as the mean of two consecutive steps (at tau near 1/2 the
lattice keeps a small period-2 oscillation of the mean flow).

    containers/run python3 cases/permeability/permeability.py --out records/paper/checks/permeability \
        --phi 0.55 0.60 0.63 --d-over-dx 10 14 20 --scheme halfway bfl --eta 0.025 --lattice-velocity 3

Writes OUT/permeability.csv (one row per case; appended case by case, so an interrupted
run keeps its finished cases and a rerun skips them) and OUT/run.json (the parameters,
the code version and the packings' seeds).
"""
from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
import time

import numpy as np
import pandas as pd

from immersed import packing, provenance
from immersed import bedio

PROG = "permeability.py"
COLUMNS = ["phi", "seed", "N", "L", "d_mean", "d_sauter", "d_over_dx", "n_cells", "scheme", "eta", "c", "tau",
           "g", "U_s", "k", "k_vdH", "k_ratio", "F", "F_vdH", "force_balance", "Re", "max_mach", "steps", "wall_s",
           "radius_shift_dx"]


def fail(msg):
    print(f"{PROG}: error: {msg}", file=sys.stderr)
    sys.exit(2)


def F_van_der_hoef(phi):
    """Normalised drag F = F_d / (3 pi eta d U_s) of random arrays of spheres at Re -> 0
    (van der Hoef, Beetstra & Kuipers 2005, their fit to the LB data)."""
    return 10.0 * phi / (1.0 - phi) ** 2 + (1.0 - phi) ** 2 * (1.0 + 1.5 * math.sqrt(phi))


def k_from_F(F, phi, d):
    """Permeability [m^2] from the normalised drag F of a packing of diameter d."""
    return (1.0 - phi) * d * d / (18.0 * phi * F)


def sauter_diameter(r):
    d = 2.0 * np.asarray(r, float)
    return float((d ** 3).sum() / (d ** 2).sum())


def lattice(L, d_mean, d_over_dx, c, eta, rho):
    """Whole number of cells on the box side; returns n, dx, dt, tau."""
    n = max(4, int(round(L / d_mean * d_over_dx)))
    dx = L / n
    dt = dx / c
    tau = 0.5 + 3.0 * eta * dt / (rho * dx * dx)
    return n, dx, dt, tau


def permeability(centres, radii, L, d_mean, d_over_dx, scheme, eta, c, rho=1000.0, Re=0.01, rtol=1e-6,
                 max_steps=400000, radius_shift_dx=0.0):
    """Steady body-force-driven flow through the fixed packing; returns a dict (SI).
    radius_shift_dx: the fluid sees spheres of radius r + shift dx (a hydrodynamic radius;
    the solid fraction phi and the reference stay those of the true radii)."""
    import lbmcore
    n, dx, dt, tau = lattice(L, d_mean, d_over_dx, c, eta, rho)
    phi = float(4.0 / 3.0 * np.pi * (radii ** 3).sum() / L ** 3)
    d_s = sauter_diameter(radii)
    k_ref = k_from_F(F_van_der_hoef(phi), phi, d_s)
    U_target = Re * eta / (rho * d_mean)          # superficial velocity of the target Re
    g = eta * U_target / (rho * k_ref)            # body acceleration giving it (Darcy, k_vdH)
    p = lbmcore.FluidParams(nx=n, ny=n, nz=n, dx=dx, dt=dt, rho=rho, eta=eta, quiet=True)
    p.collision = lbmcore.Collision.TRT
    p.magic = 3.0 / 16.0
    p.interpolated_bb = scheme == "bfl"
    p.radius_shift = radius_shift_dx              # the engines' hydrodynamic radius (FluidParams)
    p.body_accel = [g, 0.0, 0.0]
    f = lbmcore.Fluid(p)
    f.set_spheres(np.asarray(centres, float), np.asarray(radii, float), fixed=np.ones(len(radii), np.uint8))
    f.step(1)                                     # the sphere nodes are flagged in the first step
    fluid = f.solid_field() == 0
    n_all = fluid.size

    def U_one():
        return float(f.velocity_field()[..., 0][fluid].sum() / n_all)

    def U_s():
        # mean over two consecutive steps: at tau near 1/2 the lattice keeps a period-2
        # (staggered) oscillation of the mean flow (measured 1e-4 of U_s at tau 0.536,
        # half-way), which a one-step reading takes for unsteadiness
        u0 = U_one()
        f.step(1)
        return 0.5 * (u0 + U_one())

    nu_lat = (tau - 0.5) / 3.0
    chunk = max(50, int(math.ceil(0.05 * (d_mean / dx) ** 2 / nu_lat)))
    t0 = time.time()
    old = None
    while True:
        f.step(chunk)
        if f.failed():
            raise RuntimeError(f"lbm step failed (Mach abort) at phi {phi:.3f}, d/dx {d_mean / dx:.2f}, {scheme}")
        u = U_s()
        if old is not None and abs(u - old) <= rtol * abs(u):
            break
        if f.time_step_count() >= max_steps:
            raise RuntimeError(f"not steady after {max_steps} steps (U_s {u:.6e}, previous {old:.6e})")
        old = u
    k = eta * u / (rho * g)
    F_meas = (1.0 - phi) * d_s * d_s / (18.0 * phi * k)
    force = float(f.forces()[:, 0].sum())
    body = rho * g * float(fluid.sum()) * dx ** 3
    return dict(phi=phi, N=len(radii), L=L, d_mean=d_mean, d_sauter=d_s, d_over_dx=d_mean / dx, n_cells=n,
                scheme=scheme, eta=eta, c=c, tau=tau, g=g, U_s=u, k=k, k_vdH=k_ref, k_ratio=k / k_ref,
                F=F_meas, F_vdH=F_van_der_hoef(phi), force_balance=force / body, Re=rho * u * d_mean / eta,
                max_mach=float(f.max_mach_seen()), steps=int(f.time_step_count()), wall_s=time.time() - t0,
                radius_shift_dx=radius_shift_dx)




def main(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, help="output folder (created; its parent must exist)")
    ap.add_argument("--phi", type=float, nargs="+", default=[0.55, 0.60, 0.63], help="solid fractions, 0.05 .. 0.64")
    ap.add_argument("--d-over-dx", type=float, nargs="+", default=[10.0], help="mean diameter / lattice spacing, 4 .. 40")
    ap.add_argument("--scheme", nargs="+", default=["halfway", "bfl"], choices=["halfway", "bfl"])
    ap.add_argument("--eta", type=float, nargs="+", default=[0.025], help="dynamic viscosity [Pa s], > 0")
    ap.add_argument("--lattice-velocity", type=float, nargs="+", default=[3.0], help="c = dx/dt [m/s], > 0")
    ap.add_argument("--rho", type=float, default=1000.0, help="fluid density [kg/m^3], > 0")
    ap.add_argument("--d-mean", type=float, default=6.9e-4, help="mean diameter [m], > 0")
    ap.add_argument("--d-ratio", type=float, default=1.33, help="d_max / d_min, 1 .. 3")
    ap.add_argument("--box", type=float, default=4.0, help="box side / d_mean, 2 .. 12")
    ap.add_argument("--seed", type=int, default=1, help="packing seed, >= 0")
    ap.add_argument("--re", type=float, default=0.01, help="target Reynolds number rho U_s d / eta, 1e-4 .. 0.1")
    ap.add_argument("--rtol", type=float, default=1e-6, help="steadiness: relative change of U_s per pore time, 1e-9 .. 1e-3")
    ap.add_argument("--radius-shift", type=float, nargs="+", default=[0.0],
                    help="the fluid sees radius r + SHIFT dx (hydrodynamic radius), -0.5 .. 0.5")
    a = ap.parse_args(argv)
    checks = [("--phi", a.phi, lambda v: 0.05 <= v <= 0.64, "0.05 .. 0.64"),
              ("--d-over-dx", a.d_over_dx, lambda v: 4 <= v <= 40, "4 .. 40"),
              ("--eta", a.eta, lambda v: 0 < v < math.inf, "> 0 [Pa s]"),
              ("--lattice-velocity", a.lattice_velocity, lambda v: 0 < v < math.inf, "> 0 [m/s]"),
              ("--rho", [a.rho], lambda v: 0 < v < math.inf, "> 0 [kg/m^3]"),
              ("--d-mean", [a.d_mean], lambda v: 0 < v < math.inf, "> 0 [m]"),
              ("--d-ratio", [a.d_ratio], lambda v: 1 <= v <= 3, "1 .. 3"),
              ("--box", [a.box], lambda v: 2 <= v <= 12, "2 .. 12"),
              ("--seed", [a.seed], lambda v: v >= 0, ">= 0"),
              ("--re", [a.re], lambda v: 1e-4 <= v <= 0.1, "1e-4 .. 0.1"),
              ("--rtol", [a.rtol], lambda v: 1e-9 <= v <= 1e-3, "1e-9 .. 1e-3"),
              ("--radius-shift", a.radius_shift, lambda v: -0.5 <= v <= 0.5, "-0.5 .. 0.5 (in dx)")]
    for name, vals, ok, allowed in checks:
        for v in vals:
            if not ok(v):
                fail(f"{name} = {v} out of range; allowed: {allowed}")
    for eta, c, dd in itertools.product(a.eta, a.lattice_velocity, a.d_over_dx):
        tau = 0.5 + 3.0 * eta / (a.rho * c * a.d_mean / dd)
        if not 0.5 < tau <= 3.0:
            fail(f"--eta {eta} with --lattice-velocity {c} and --d-over-dx {dd} gives tau = {tau:.4f}; allowed: 0.5 < tau <= 3")
    parent = os.path.dirname(os.path.abspath(a.out))
    if not os.path.isdir(parent):
        fail(f"--out {a.out}: parent folder {parent} does not exist")
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        fail(f"--out {a.out} exists and is not a folder")
    os.makedirs(a.out, exist_ok=True)
    csv = os.path.join(a.out, "permeability.csv")
    done = pd.read_csv(csv) if os.path.exists(csv) else pd.DataFrame(columns=COLUMNS)
    if "radius_shift_dx" not in done.columns:       # a table of an older version: no shift
        done["radius_shift_dx"] = 0.0
    meta = dict(program=PROG, code_version=provenance.code_version(), d_mean=a.d_mean, d_ratio=a.d_ratio, box_d=a.box,
                seed=a.seed, rho=a.rho, Re_target=a.re, rtol=a.rtol, collision="TRT", magic=3.0 / 16.0,
                reference="van der Hoef, Beetstra & Kuipers, J. Fluid Mech. 528, 233 (2005)")
    bedio.write_json(os.path.join(a.out, "run.json"), meta)
    packs = {}
    for phi, dd, scheme, eta, c, shift in itertools.product(a.phi, a.d_over_dx, a.scheme, a.eta, a.lattice_velocity,
                                                           a.radius_shift):
        if phi not in packs:
            packs[phi] = packing.periodic_packing(phi, L_d=a.box, d_mean=a.d_mean, d_ratio=a.d_ratio, seed=a.seed)
        x, r, L = packs[phi]
        n = lattice(L, a.d_mean, dd, c, eta, a.rho)[0]
        key = (done["seed"] == a.seed) & (np.isclose(done["phi"], phi, atol=5e-4)) & (done["n_cells"] == n) \
            & (done["scheme"] == scheme) & np.isclose(done["eta"], eta) & np.isclose(done["c"], c) \
            & np.isclose(done["radius_shift_dx"].astype(float), shift)
        if len(done) and key.any():
            continue
        row = permeability(x, r, L, a.d_mean, dd, scheme, eta, c, rho=a.rho, Re=a.re, rtol=a.rtol, radius_shift_dx=shift)
        row["seed"] = a.seed
        print(f"phi {row['phi']:.3f} d/dx {row['d_over_dx']:5.2f} {scheme:7s} tau {row['tau']:.4f} shift {shift:+.2f}: "
              f"k/k_vdH {row['k_ratio']:.4f}  F {row['F']:.2f} (vdH {row['F_vdH']:.2f})  "
              f"{row['steps']} steps {row['wall_s']:.0f} s", flush=True)
        done = pd.concat([done, pd.DataFrame([row])[COLUMNS]], ignore_index=True) if len(done) else pd.DataFrame([row])[COLUMNS]
        bedio.atomic_write(csv, lambda tmp: done.to_csv(tmp, index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
