"""Rule model_fit: the fitted constants of the continuum model (docs/physics.md section 7) of one backend,
from the per-run analysis JSONs (+ the dry tilting tests when enabled). The fits and their
sequence are postproc.model_constants.fit_constants (shared with the figures): a, nu* (Eq. 13),
mu*(theta) and ab (Eq. 28), s, mu*_r, theta_r (Eq. 41), theta_r_fit, eps_zx_trig_mean,
a_eq35, nu_transition; each {value, err, n, method, note}, null with a note where the grid cannot
support it (e.g. one angle only -> no s, theta_r).
"""
import json

from immersed import wfutil

wfutil.script_setup(snakemake)  # noqa: F821

import pandas as pd  # noqa: E402

from postproc.model_constants import fit_constants

smk = snakemake  # noqa: F821
runs = [json.load(open(p)) for p in smk.input.runs]
nan = float("nan")


def num(x):
    return float(x) if wfutil.is_finite(x) else nan


tab = pd.DataFrame([{"nu_0": r["nu_0"], "theta_deg": r["theta_deg"], "regime": r["regime"],
                     "fails": num(r["fails"]), "tan_psi_plus": num(r["tan_psi_plus"]), "R_mean": num(r["R_mean"]),
                     "eps_zx_trig": num(r["eps_zx_trig"]), "t_trig": num(r["t_trig"]), "t_c": num(r["t_c"])}
                    for r in runs],
                   columns=["nu_0", "theta_deg", "regime", "fails", "tan_psi_plus", "R_mean", "eps_zx_trig", "t_trig",
                            "t_c"])
rep, how = wfutil.repose_angles([json.load(open(p)) for p in smk.input.repose])
C = fit_constants(tab, rep, theta_main=float(smk.params.theta_main), theta_r_method=how)

wfutil.write_json(smk.output[0], {"backend": smk.wildcards.backend, "theta_main": float(smk.params.theta_main),
                                  "n_runs": len(runs), "constants": C})
print(json.dumps(wfutil.clean_json(C), indent=1))
