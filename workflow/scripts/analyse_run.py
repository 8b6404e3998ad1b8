"""Rule analyse_run: key numbers (JSON) and time series (CSV) of one run, computed by
postproc exactly as the figures compute them (postproc.figures._common.analyse,
fig15_16.creep_tc)."""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import wfutil  # noqa: E402

wfutil.script_setup(snakemake)  # noqa: F821

import numpy as np  # noqa: E402

from postproc import schema  # noqa: E402
from postproc.figures._common import analyse  # noqa: E402
from postproc.figures.fig15_16 import creep_tc  # noqa: E402

smk = snakemake  # noqa: F821
run = schema.load_run(smk.params.run_dir)
ts, trig = analyse(run)
tc = creep_tc(run) if np.isfinite(trig["t_trig"]) else {"t_c": np.nan, "R_mean": np.nan}
m = run.meta
last = ts.iloc[-1]
out = {
    "backend": smk.wildcards.backend, "run_dir": smk.params.run_dir,
    "nu0_tag": smk.wildcards.nu0, "theta_tag": smk.wildcards.theta,
    "nu_0": run.nu_0, "theta_deg": run.theta_deg,
    "N_mobile": int((~run.grains.loc[run.grains["t"] == run.grains["t"].min(), "fixed"]).sum()),
    "n_samples": len(ts), "t_end": float(last["t"]),
    "dilating": bool(np.isfinite(trig["t_trig"])),
    "t_trig": trig["t_trig"], "t_onset": trig["t_onset"], "tan_psi_max": trig["tan_psi_max"],
    # 1 = the bed flows on after t_trig (a failure), 0 = it stops (the dilatant slip arrested)
    "flows_after_trigger": trig.get("flows_after"),
    "nu_trig": trig.get("nu_trig"), "eps_zx_trig": trig.get("eps_zx_trig"),
    "R_mean": tc["R_mean"], "t_c": tc["t_c"],
    "vx_cm_end": float(last["vx_cm"]), "nu_end": float(last["nu"]), "eps_zx_end": float(last["eps_zx"]),
    "p_f0_min": float(ts["p_f0"].min()) if "p_f0" in ts else None,
    "p_f0_absmax": float(ts["p_f0"].abs().max()) if "p_f0" in ts else None,
}
# numbers of run.json worth a line in the report (whatever the backend wrote of them),
# top level first, then run.json's "derived" block (cases/yade/avalanche.py puts kappa,
# tau, dt_*, substeps, d_over_dx and max_mach_seen there)
derived = m.get("derived") if isinstance(m.get("derived"), dict) else {}
for k in ("status", "kappa", "max_mach", "mach_max", "max_mach_seen", "tau", "dt_DEM", "dt_LBM",
          "substeps", "d_over_dx", "wall_time_s", "wall_time", "git_commit"):
    for src in (m, derived):
        if k in src and not isinstance(src[k], (dict, list)):
            out["run_" + k] = src[k]
            break
mach = [out.get("run_" + k) for k in ("max_mach", "mach_max", "max_mach_seen")]
out["max_mach"] = next((x for x in mach if x is not None), None)
wfutil.write_json(smk.output.json, out)
ts.to_csv(smk.output.ts, index=False)
print("analyse_run:", out)
