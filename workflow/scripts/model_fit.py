"""Rule model_fit: the fitted constants of the continuum model (SPEC 7) of one backend,
from the per-run analysis JSONs (+ the dry tilting tests when enabled). Every constant
is {value, err, n, method, note}; a constant the grid cannot support is null with a
note saying why (e.g. one angle only -> no s, theta_r). Fits: postproc.fits.

  a, nu_star   Eq. 13, tan psi+ = a (nu_0 - nu*), the dilating runs of every angle
  mu_star(th)  Eq. 28, tan theta/<R> = mu*(theta) + ab (nu_0 - nu*), one fit over every angle
  ab           with one mu* per angle and a common slope ab (fits.fit_R_lines)
  s, theta_r   Eq. 41 over the angles; theta_r from repose.json (mean) when present,
               else fitted with mu*(theta_r) = tan theta_r; theta_r_fit: always that fit
  eps_zx_trig  mean failure strain (mean +- standard error) over the dilating runs
  nu_transition  loose/dense transition: midway between the densest non-dilating and
               the loosest dilating bed at theta_main (err = half the gap)
"""
import json
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import wfutil  # noqa: E402

wfutil.script_setup(snakemake)  # noqa: F821

import numpy as np  # noqa: E402

from postproc import fits  # noqa: E402

smk = snakemake  # noqa: F821
runs = [json.load(open(p)) for p in smk.input.runs]
theta_main = float(smk.params.theta_main)
C = {}


def const(name, value=None, err=None, n=0, method="", note=""):
    C[name] = {"value": value, "err": err, "n": n, "method": method, "note": note}


def fin(*xs):
    return all(wfutil.is_finite(x) for x in xs)


dil = [r for r in runs if r["dilating"] and fin(r["tan_psi_max"])]

# a, nu* (Eq. 13; tan psi+ does not depend on theta in the model: the dilating runs of every
# angle, as the figures do, postproc/figures/_runtable.py)
if len({r["nu_0"] for r in dil}) >= 2:
    f = fits.fit_peak_dilatancy([r["nu_0"] for r in dil], [r["tan_psi_max"] for r in dil])
    note = "" if f.dof > 0 else "2 points: exact line, no error"
    const("a", f["a"], f.err("a") if f.dof > 0 else None, len(dil), "Eq. 13 fit, every angle", note)
    const("nu_star", f["nu_star"], f.err("nu_star") if f.dof > 0 else None, len(dil),
          "Eq. 13 fit, every angle", note)
else:
    for k in ("a", "nu_star"):
        const(k, n=len(dil), method="Eq. 13 fit",
              note=f"needs dilating runs at >= 2 packing fractions (has {len(dil)} runs)")

# mu*(theta) per angle and the common slope ab (Eq. 28, one fit over every angle), needs nu*
mu = {}
nu_star = C["nu_star"]["value"]
rs = [r for r in dil if fin(r["R_mean"]) and r["R_mean"] > 0]
angles = sorted({r["theta_deg"] for r in runs})
f = None
if nu_star is not None and rs:
    try:
        f = fits.fit_R_lines([r["theta_deg"] for r in rs], [r["nu_0"] for r in rs],
                             [np.tan(np.deg2rad(r["theta_deg"])) / r["R_mean"] for r in rs], nu_star)
    except ValueError as e:
        why = str(e)
else:
    why = "needs nu* and dilating runs with <R>"
if f is not None:
    err = (lambda k: f.err(k)) if f.dof > 0 else (lambda k: None)
    const("ab", f["ab"], err("ab"), len(rs), "Eq. 28 fit over every angle (common slope)",
          "" if f.dof > 0 else "no dof left: no error")
    for th in f.extra_angles:
        mu[th] = f[f"mu_star_th{th:g}"]
        n = sum(abs(r["theta_deg"] - th) < 1e-6 for r in rs)
        const(f"mu_star_th{th:g}", mu[th], err(f"mu_star_th{th:g}"), n, "Eq. 28 fit (common slope ab)")
else:
    const("ab", n=len(rs), method="Eq. 28 fit over every angle", note=why)
for th in angles:
    if th not in mu:
        const(f"mu_star_th{th:g}", n=0, method="Eq. 28 fit (common slope ab)",
              note="no dilating run with <R> at this angle" if f is not None else why)

# theta_r, s (Eq. 41)
rep = [json.load(open(p))["theta_r_deg"] for p in smk.input.repose]
theta_r = float(np.mean(rep)) if rep else None
if rep:
    const("theta_r_deg", theta_r, float(np.std(rep, ddof=1) / np.sqrt(len(rep))) if len(rep) > 1 else None,
          len(rep), "dry tilting test (repose.py), mean over beds")
ths = sorted(mu)
if len(ths) >= 2:
    f = fits.fit_mu_star_theta(ths, [mu[t] for t in ths], theta_r)
    ok = f.dof > 0
    const("s", f["s"], f.err("s") if ok else None, len(ths), "Eq. 41 fit",
          "" if ok else "exact (no dof): no error")
    const("mu_star_r", f["mu_star_r"], f.err("mu_star_r") if ok else None, len(ths), "Eq. 41 fit")
    if not rep:
        const("theta_r_deg", f["theta_r_deg"], f.err("theta_r_deg") if ok else None, len(ths),
              "Eq. 41 fit with mu*(theta_r) = tan theta_r")
    # theta_r fitted from the avalanche runs alone, beside the measured one (the check of Eq. 41)
    ff = f if not rep else fits.fit_mu_star_theta(ths, [mu[t] for t in ths], None)
    okf = ff.dof > 0
    const("theta_r_fit_deg", ff["theta_r_deg"], ff.err("theta_r_deg") if okf else None, len(ths),
          "Eq. 41 fit with mu*(theta_r) = tan theta_r", "" if okf else "exact (no dof): no error")
else:
    note = f"needs mu* at >= 2 angles (has {len(ths)})"
    const("s", n=len(ths), method="Eq. 41 fit", note=note)
    const("mu_star_r", n=len(ths), method="Eq. 41 fit", note=note)
    if not rep:
        const("theta_r_deg", n=len(ths), method="Eq. 41 fit", note=note + "; or enable repose")
    const("theta_r_fit_deg", n=len(ths), method="Eq. 41 fit", note=note)

# mean failure strain
e = [r["eps_zx_trig"] for r in dil if fin(r["eps_zx_trig"])]
if e:
    const("eps_zx_trig_mean", float(np.mean(e)),
          float(np.std(e, ddof=1) / np.sqrt(len(e))) if len(e) > 1 else None, len(e),
          "mean over dilating runs (all angles)")
else:
    const("eps_zx_trig_mean", method="mean over dilating runs", note="no dilating run with a trigger")

# loose/dense transition packing fraction
main = [r for r in runs if abs(r["theta_deg"] - theta_main) < 1e-6]
lo = [r["nu_0"] for r in main if not r["dilating"]]
hi = [r["nu_0"] for r in main if r["dilating"]]
if lo and hi and max(lo) < min(hi):
    const("nu_transition", 0.5 * (max(lo) + min(hi)), 0.5 * (min(hi) - max(lo)), len(main),
          "midway between densest non-dilating and loosest dilating bed")
else:
    const("nu_transition", n=len(main), method="bracket",
          note="needs both loose (no trigger) and dense (trigger) beds, separated in nu_0"
          if not (lo and hi) else "dilating and non-dilating beds overlap in nu_0")

wfutil.write_json(smk.output[0], {"backend": smk.wildcards.backend, "theta_main": theta_main,
                                  "n_runs": len(runs), "constants": C})
print(json.dumps(wfutil.clean_json(C), indent=1))
