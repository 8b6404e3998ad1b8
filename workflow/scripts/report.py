"""Rule report: results/{profile}/report.md — the fitted constants per backend, the
key numbers of every run, and every figure (image, PDF, data, status)."""
import json
import os
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import wfutil  # noqa: E402

wfutil.script_setup(snakemake)  # noqa: F821

smk = snakemake  # noqa: F821
cfg = smk.config
out = str(smk.output[0])
here = os.path.dirname(out)

CONSTANTS = [  # key, symbol, meaning
    ("a", "a", "peak dilatancy slope, tan psi+ = a (nu_0 - nu*) (Eq. 13)"),
    ("nu_star", "nu*", "critical packing fraction of Eq. 13"),
    ("ab", "a b", "slope of tan theta/<R> vs nu_0 - nu*, common to every angle (Eq. 28)"),
    ("s", "s", "slope of mu*(theta) (Eq. 41)"),
    ("mu_star_r", "mu*(theta_r)", "mu* at the angle of repose (Eq. 41)"),
    ("theta_r_deg", "theta_r (deg)", "angle of repose (dry tilting test, else Eq. 41 fit)"),
    ("theta_r_fit_deg", "theta_r fit (deg)", "angle of repose fitted from the runs (Eq. 41, mu*(theta_r) = tan theta_r)"),
    ("eps_zx_trig_mean", "<eps_zx^trig>", "mean failure strain of the dense beds"),
    ("nu_transition", "nu_c", "loose/dense transition packing fraction (trigger or not)"),
]


def fmt(x, nd=4):
    if x is None or not wfutil.is_finite(x):
        return "–"
    x = float(x)
    return f"{x:.{nd}g}"


def after_trigger(r):
    v = r.get("flows_after_trigger")
    if v is None or not wfutil.is_finite(v):
        return "–"
    return "flows" if float(v) else "arrests"  # trigger_time's flows_after: 1.0 or 0.0


def pm(c):
    if c.get("value") is None:
        return f"n/a ({c.get('note', '')})" if c.get("note") else "n/a"
    s = fmt(c["value"])
    if c.get("err") is not None:
        s += f" ± {fmt(c['err'], 2)}"
    return s + f" (n = {c.get('n', 0)})"


consts = {}
for p in smk.input.constants:
    d = json.load(open(p))
    consts[d["backend"]] = d["constants"]
backends = list(consts)
runs = [json.load(open(p)) for p in smk.input.runs]
figs = [json.load(open(p)) for p in smk.input.figures]

L = [f"# Immersed granular avalanches — report, profile `{cfg['profile']}`", "",
     "Made by the Snakemake workflow (`workflow/README.md`) from the runs under "
     f"`results/{cfg['profile']}/`. Backends: {', '.join(cfg['backends'])}; figures from "
     f"`{wfutil.ref_backend(cfg)}`; main angle theta = {cfg.get('theta_main', 26):g} deg.", "",
     "Grid: " + "; ".join(f"theta = {g['theta']:g} deg: nu_0 = {', '.join(wfutil.nu_tag(v) for v in g['nu0'])}"
                          for g in cfg["grid"]), ""]

L += ["## Fitted constants", "", "| constant | meaning | " + " | ".join(backends) + " |",
      "| --- | --- | " + " | ".join("---" for _ in backends) + " |"]
keys = [k for k, _, _ in CONSTANTS]
extra = sorted({k for b in backends for k in consts[b] if k not in keys})
for k, sym, meaning in CONSTANTS + [(k, k.replace("mu_star_th", "mu*(theta = ") + " deg)",
                                     "mu* at this angle (Eq. 28, common slope a b)") for k in extra]:
    L.append(f"| {sym} | {meaning} | " + " | ".join(pm(consts[b].get(k, {})) for b in backends) + " |")
L += ["", "Errors are standard errors of the fits (postproc.fits); n = number of points used.", ""]

L += ["## Runs", "",
      "| backend | nu_0 | theta (deg) | status | t_end (s) | dilating | max abs p_f(0) (Pa) | tan psi+ "
      "| t_trig (s) | after t_trig | nu_trig | eps_zx^trig | <R> | t_c (s) | v_x^cm end (m/s) | nu end "
      "| kappa | max Mach | wall (s) |",
      "| --- " * 19 + "|"]
for r in sorted(runs, key=lambda r: (r["backend"], r["theta_deg"], r["nu_0"])):
    wall = r.get("run_wall_time_s", r.get("run_wall_time"))
    L.append(f"| {r['backend']} | {fmt(r['nu_0'])} | {fmt(r['theta_deg'])} | {r.get('run_status', '?')} "
             f"| {fmt(r['t_end'])} | {'yes' if r['dilating'] else 'no'} | {fmt(r.get('p_f0_absmax'), 3)} "
             f"| {fmt(r['tan_psi_max'], 3)} "
             f"| {fmt(r['t_trig'], 3)} | {after_trigger(r)} | {fmt(r['nu_trig'])} | {fmt(r['eps_zx_trig'], 3)} "
             f"| {fmt(r['R_mean'], 3)} | {fmt(r['t_c'], 3)} | {fmt(r['vx_cm_end'], 3)} "
             f"| {fmt(r['nu_end'])} | {fmt(r.get('run_kappa'), 3)} | {fmt(r.get('max_mach'), 3)} "
             f"| {fmt(wall, 3)} |")
L += ["", "max abs p_f(0): largest excess pore pressure magnitude at the base over the run; "
      "tan psi+: peak of the median-filtered dilatancy; after t_trig: 'flows' when the shear rate "
      "after the return of psi to zero keeps at least half its median over the creep phase (a failure), "
      "'arrests' when it does not (the dilatant slip stopped: t_trig then marks its end, not a "
      "failure; postproc.observables.trigger_time); max Mach: the fluid solver's maximum "
      "over the run (run.json); – = not available.", ""]

n_ok = sum(f["status"] == "ok" for f in figs)
L += ["## Figures", "", f"{n_ok} of {len(figs)} made from the data; the others are labelled "
      "placeholders (status below).", "", "| figure | caption | status | runs read |", "| --- | --- | --- | --- |"]
L += [f"| [{f['figure']}](#fig-{f['figure'].lower()}) | {f['caption']} | {f['status']}"
      + (f": {f['reason']}" if f["status"] != "ok" else "") + f" | {len(f['inputs'])} |" for f in figs]
L += [""]
for f in figs:
    base = f"figures/fig{f['figure']}"
    L += [f'<a id="fig-{f["figure"].lower()}"></a>', "", f"### Fig. {f['figure'].lstrip('0')} — {f['caption']}", ""]
    if f["status"] != "ok":
        L += [f"**{f['status'].upper()}**: {f['reason']}", ""]
    L += [f"![Fig. {f['figure']}]({base}.png)", "",
          f"[PDF]({base}.pdf) · [data]({base}.csv) · inputs: {len(f['inputs'])}", ""]

with open(out + ".tmp", "w") as fh:
    fh.write("\n".join(L))
os.replace(out + ".tmp", out)
print(f"report: {out}: {len(runs)} runs, {len(figs)} figures ({n_ok} ok)")
