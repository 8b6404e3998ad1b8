"""Rule analyse_run: key numbers (JSON) and time series (CSV) of one run, computed by
postproc exactly as the figures compute them (postproc.run_summary.summary: regime,
fails, t_trig, t_fail, tan psi+, <R>, t_c, Eq. 23 check, I_max, ...)."""

from immersed import wfutil

wfutil.script_setup(snakemake)  # noqa: F821

from postproc import failure, records, run_summary

smk = snakemake  # noqa: F821
run = records.load_any(smk.params.run_dir)   # raw outputs, or a reduced record (config inputs: records)
ts, _ = run_summary.analyse(run)
m = run.meta
out = {"backend": smk.wildcards.backend, "run_dir": smk.params.run_dir,
       "nu0_tag": smk.wildcards.nu0, "theta_tag": smk.wildcards.theta,
       "N_mobile": run.meta.get("N_mobile") if run.grains is None else   # a record: run.json's
       int((~run.grains.loc[run.grains["t"] == run.grains["t"].min(), "fixed"]).sum())}
out |= run_summary.summary(run)
out["rules"] = failure.RULES.as_dict()
# numbers of run.json worth a line in the report, top level first, then run.json's "derived"
# block (the backends put kappa, tau, dt_*, substeps, d_over_dx and max_mach_seen there)
derived = m.get("derived") if isinstance(m.get("derived"), dict) else {}
for k in ("status", "kappa", "max_mach_seen", "tau", "dt_DEM", "dt_LBM", "substeps", "d_over_dx",
          "wall_time_s", "git_commit", "eta"):
    for src in (m, derived):
        if k in src and not isinstance(src[k], (dict, list)):
            out["run_" + k] = src[k]
            break
out["max_mach"] = out.get("run_max_mach_seen")
wfutil.write_json(smk.output.json, out)
ts.to_csv(smk.output.ts, index=False)
print("analyse_run:", out)
