"""Rule report: results/{profile}/report.md — the fitted constants per backend, the
key numbers of every run, and every figure (image, PDF, data, status)."""
import json
import os

from immersed import wfutil
from immersed.bedio import write_text

wfutil.script_setup(snakemake)  # noqa: F821

from postproc import findings, paper
from postproc.paper import PAPER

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
    ("theta_r_deg", "theta_r (deg)", "angle of repose: the material's stop angle (dry tilting tests), else Eq. 41 fit"),
    ("theta_r_fit_deg", "theta_r fit (deg)", "angle of repose fitted from the runs (Eq. 41, mu*(theta_r) = tan theta_r)"),
    ("theta_r_R1_deg", "theta_r, <R> = 1 (deg)", "the angle where <R> = 1 (Eqs. 41-42's theta_r): Eq. 42 with b = 0 "
                                                  "fitted to every dense run's <R>, beside the dry angles"),
    ("eps_zx_trig_mean", "<eps_zx^trig>", "mean strain at the trigger of the dense beds that fail"),
    ("a_eq35", "a (Eq. 35)", "prefactor of Eq. 35 fitted with nu* of Eq. 13 over nu_0 >= 0.60 (Fig. 17's dotted line)"),
    ("nu_transition", "nu_c", "loose/dense transition packing fraction (creep regimes at theta_main)"),
]


def fmt(x, nd=4):
    if x is None or not wfutil.is_finite(x):
        return "–"
    x = float(x)
    return f"{x:.{nd}g}"


def fails(r):
    v = r.get("fails")
    if v is None or not wfutil.is_finite(v):
        return "undecided"
    return "fails" if float(v) else "arrests"   # postproc.failure step 2


def pm(c):
    if c.get("value") is None:
        return f"n/a ({c.get('note', '')})" if c.get("note") else "n/a"
    s = fmt(c["value"])
    if c.get("err") is not None:
        s += f" ± {fmt(c['err'], 2)}"
    return s + f" (n = {c.get('n', 0)})"


PER_ANGLE = (("mu_star_th", "mu*", "mu* at this angle (Eq. 28, common slope a b)"),
             ("nu_star_th", "nu*", "nu* of Eq. 13 fitted to this angle's dense runs alone"),
             ("a_th", "a", "a of Eq. 13 fitted to this angle's dense runs alone"))


def per_angle(k):
    """(symbol, meaning) of a per-angle constant <prefix><theta>."""
    for pre, sym, meaning in PER_ANGLE:
        if k.startswith(pre):
            return f"{sym}(theta = {k[len(pre):]} deg)", meaning
    return k, ""


consts = {}
for p in smk.input.constants:
    d = json.load(open(p))
    consts[d["backend"]] = d["constants"]
backends = list(consts)
runs = [json.load(open(p)) for p in smk.input.runs]
figs = [json.load(open(p)) for p in smk.input.figures]

def grid_text(entries):
    """'theta = 26 deg: nu_0 = 0.57, 0.62; ...' of a list of grid entries."""
    return "; ".join(f"theta = {g['theta']:g} deg: nu_0 = {', '.join(wfutil.nu_tag(v) for v in g['nu0'])}"
                     for g in entries)


L = [f"# Immersed granular avalanches — report, profile `{cfg['profile']}`", "",
     "Made by the Snakemake workflow (`workflow/README.md`) from the runs under "
     f"`results/{cfg['profile']}/`. Backends: {', '.join(cfg['backends'])}; figures from "
     f"`{wfutil.ref_backend(cfg)}`; main angle theta = {cfg.get('theta_main', 26):g} deg.", "",
     "Grid: " + grid_text(cfg["grid"])
     + "".join(f". {b} runs part of it: {grid_text(sub)}" for b, sub in (cfg.get("backend_grids") or {}).items()),
     ""]

L += ["## Fitted constants", "", "| constant | meaning | " + " | ".join(backends) + " |",
      "| --- | --- | " + " | ".join("---" for _ in backends) + " |"]
keys = [k for k, _, _ in CONSTANTS]
extra = sorted({k for b in backends for k in consts[b] if k not in keys})
for k, sym, meaning in CONSTANTS + [(k, *per_angle(k)) for k in extra]:
    L.append(f"| {sym} | {meaning} | " + " | ".join(pm(consts[b].get(k, {})) for b in backends) + " |")
L += ["", "Errors are standard errors of the fits (postproc.fits); n = number of points used.", ""]

L += ["## Runs", "",
      "| backend | nu_0 | theta (deg) | status | t_end (s) | regime | outcome | tan psi+ | t_trig (s) "
      "| eps_zx^trig | nu_trig | t_trig literal (s) | eps_zx^trig literal | t_fail (s) | eps_zx^fail | nu_fail "
      "| t_stop (s) | <R> | t_c (s) | max abs p_f(0) (Pa) | I_max mid | I_max top | v_x^cm end (m/s) | nu end "
      "| kappa | max Mach | wall (s) |",
      "| --- " * 27 + "|"]
for r in sorted(runs, key=lambda r: (r["backend"], r["theta_deg"], r["nu_0"])):
    L.append(f"| {r['backend']} | {fmt(r['nu_0'])} | {fmt(r['theta_deg'])} | {r.get('run_status', '?')} "
             f"| {fmt(r['t_end'])} | {r['regime']} | {fails(r)} | {fmt(r['tan_psi_plus'], 3)} "
             f"| {fmt(r['t_trig'], 3)} | {fmt(r['eps_zx_trig'], 3)} | {fmt(r['nu_trig'])} "
             f"| {fmt(r.get('t_trig_first'), 3)} | {fmt(r.get('eps_zx_trig_first'), 3)} "
             f"| {fmt(r['t_fail'], 3)} | {fmt(r['eps_zx_fail'], 3)} | {fmt(r['nu_fail'])} | {fmt(r.get('t_stop'), 3)} "
             f"| {fmt(r['R_mean'], 3)} | {fmt(r['t_c'], 3)} | {fmt(r.get('p_f0_absmax'), 3)} | {fmt(r['I_max'], 2)} "
             f"| {fmt(r.get('I_top_max'), 2)} "
             f"| {fmt(r['vx_cm_end'], 3)} | {fmt(r['nu_end'])} | {fmt(r.get('run_kappa'), 3)} "
             f"| {fmt(r.get('max_mach'), 3)} | {fmt(r.get('run_wall_time_s'), 3)} |")
L += ["", "regime: the creep regime of the early window after the tilt transient (dense: dilates under "
      "suction; loose: contracts, p_f(0) > 0; neutral; rest); outcome: whether the bed flows on to the end "
      "of the record (fails), stops (arrests) or the record is too short to say; t_trig: the trigger the fits "
      "use (robust), the first return of the filtered dilatancy to zero with no further dilation and the bed "
      "then failing; t_trig literal: the paper's words to the letter, the first return of the filtered "
      "dilatancy to zero after the tilt transient (and the creep onset), whatever follows; t_fail: the "
      "release of the suction (p_f(0) changes sign) once the bed has stopped dilating; t_stop: where a bed "
      "that arrests stops (its creep window, <R> and t_c end there: postproc/failure.py documents each rule "
      "and window); I_max mid / top: the largest inertial number over the creep window (Eq. 6) at mid-height "
      "and at the top layer (the top slice's height, where the paper quotes it); max Mach: the fluid solver's "
      "maximum over the run (run.json); – = not available.", ""]

reps = [json.load(open(p)) for p in getattr(smk.input, "repose", [])]
if reps:
    L += ["## Angle of repose (dry tilting tests)", "",
          "Start angle: the slope at which the prepared bed starts to flow (a property of the bed and its "
          "preparation). Stop angle: the slope at which the flowing bed stops as the slope is lowered (a property "
          "of the material); Eqs. 41/42 use the stop angle as theta_r (cases/yade/repose.py).", "",
          "| bed nu_0 | start angle (deg) | stop angle (deg) |", "| --- | --- | --- |"]
    for r in sorted(reps, key=lambda r: r["nu_0"]):
        st = r.get("theta_start_deg", r["theta_r_deg"])
        ste = r.get("theta_start_err_deg", r.get("theta_r_err_deg"))
        sp = r.get("theta_stop_deg")
        L.append(f"| {fmt(r['nu_0'])} | {fmt(st, 3)} ± {fmt(ste, 2)} | "
                 + (f"{fmt(sp, 3)} ± {fmt(r.get('theta_stop_err_deg'), 2)}" if wfutil.is_finite(sp)
                    else f"– ({r.get('stop_note', 'not measured')})") + " |")
    c_ref = consts.get(wfutil.ref_backend(cfg), {})
    L += ["", "Beside them, from the immersed runs (`" + wfutil.ref_backend(cfg) + "`): the angle where <R> = 1 "
          "(Eqs. 41-42's theta_r: the slope held without suction) "
          + pm(c_ref.get("theta_r_R1_deg", {})) + " deg; Eq. 41's fit of mu*(theta) (theta_r at nu_0 = nu*) "
          + pm(c_ref.get("theta_r_fit_deg", {})) + " deg.", ""]

# the paper's own time scales (postproc.paper) next to each run's
ref = consts.get(wfutil.ref_backend(cfg), {})
a_, ns_, e_ = (ref.get(k, {}).get("value") for k in ("a", "nu_star", "eps_zx_trig_mean"))
tp_paper = a_ * (PAPER["nu_0"] - ns_) if a_ is not None and ns_ is not None else float("nan")
L += ["## Time scales: the paper's model with the paper's numbers, and the runs", "",
      f"The paper's parameters (c = {PAPER['c_kc']:g}, eta = {PAPER['eta']:g} Pa s, H_s = {PAPER['H_s_d']:g} d, "
      f"nu_0 = {PAPER['nu_0']:g}, theta = {PAPER['theta_deg']:g} deg) in its Eq. 30, and Eq. 35 with this "
      "report's a, nu* and mean failure strain; the paper reports failure at "
      f"t ~ {PAPER['t_fail_reported_s']:g} s. Nothing here is tuned to that number.", "",
      "| R | t_c (s), Eq. 30 | t_trig (s), Eq. 35 | change of nu by the reported failure time (Eq. 23 rate) |",
      "| --- | --- | --- | --- |"]
for row in paper.time_scales(tp_paper, e_ if e_ is not None else float("nan")):
    L.append(f"| {fmt(row['R'])} | {fmt(row['t_c'], 3)} | {fmt(row['t_trig_eq35'], 3)} | {fmt(row['dnu_at_reported'], 2)} |")
L += ["", "Per run (dense runs): t_c from Eq. 30 with the run's <R>, the trigger Eq. 35 predicts from it "
      "(t_c a (nu_0 - nu*) <eps_zx^trig>), the measured t_trig, and Eq. 23's check: the measured creep mean "
      "of p_f(0) over the one Eq. 23 gives for the measured creep means of nu and eps_dot_zz.", "",
      "| backend | nu_0 | theta (deg) | eta (Pa s) | t_c (s) | t_trig Eq. 35 (s) | t_trig measured (s) "
      "| p_f(0) creep mean (Pa) | p_f(0) Eq. 23 (Pa) | measured / Eq. 23 |", "| --- " * 10 + "|"]
for r in sorted(runs, key=lambda r: (r["backend"], r["theta_deg"], r["nu_0"])):
    if r["regime"] != "dense":
        continue
    pred = (r["t_c"] * a_ * (r["nu_0"] - ns_) * e_ if None not in (a_, ns_, e_) and wfutil.is_finite(r["t_c"])
            else None)
    L.append(f"| {r['backend']} | {fmt(r['nu_0'])} | {fmt(r['theta_deg'])} | {fmt(r.get('run_eta'), 3)} "
             f"| {fmt(r['t_c'], 3)} | {fmt(pred, 3)} | {fmt(r['t_trig'], 3)} | {fmt(r['p_f0_creep'], 3)} "
             f"| {fmt(r['p_f0_eq23'], 3)} | {fmt(r['eq23_ratio'], 3)} |")
L += [""]

# viscosity scaling (rule scaling, postproc.scaling): the same bed and angle at several viscosities
scal = [(p, json.load(open(p))) for p in getattr(smk.input, "scaling", [])]
if scal:
    L += ["## Viscosity scaling", "",
          "The same bed and angle at several fluid viscosities (config `scaling`; postproc/scaling.py). The model "
          "claims that <R> depends on the slope and packing only, so that t_c of Eq. 30 is proportional to eta and "
          "the creep on t/t_c, the trigger strain and t_trig/t_c do not depend on eta. Per pair: <R> the same "
          "within 2 combined block-averaging errors; a curve (nu/nu_0, eps_zz, eps_zx against t/t_c, over the "
          "range both cover) collapses when its RMS difference is at most 2 of the curves' own fluctuations "
          "(ratio = difference / fluctuation). t_c goes as eta / (<R> - 1) (Eq. 30): its error is t_c e / (<R> - 1), "
          "large for beds with <R> near 1; the t_c ratio scales when it equals the eta ratio within 2 errors. Re_p and St: mean (max) over the creep window, from the top "
          "slice's speed.", ""]
    for p, d in scal:
        name = os.path.splitext(os.path.basename(p))[0]
        rel = os.path.relpath(os.path.splitext(p)[0], here)
        L += [f"### {name}", "", "| run | eta (Pa s) | t_c (s) | <R> | tan psi+ | t_trig/t_c | eps_zx^trig | Re_p | St |",
              "| --- " * 9 + "|"]
        for r in d["runs"]:
            L.append(f"| {r['label']} | {fmt(r['eta'], 3)} | {fmt(r['t_c'], 3)} ± {fmt(r.get('t_c_err'), 2)} | {fmt(r['R_mean'], 4)} ± "
                     f"{fmt(r['R_err'], 2)} | {fmt(r['tan_psi_plus'], 3)} | {fmt(r['t_trig_over_tc'], 3)} "
                     f"| {fmt(r['eps_zx_trig'], 3)} | {fmt(r['Re_p'], 3)} ({fmt(r['Re_p_max'], 3)}) "
                     f"| {fmt(r['St'], 3)} ({fmt(r['St_max'], 3)}) |")
        L += ["", "| pair | up to t/t_c | eta ratio | t_c ratio | <R> | nu/nu_0 | eps_zz | eps_zx | t_trig/t_c ratio |",
              "| --- " * 9 + "|"]
        pairs = {}
        for q in d["pairs"]:
            pairs.setdefault((q["a"], q["b"]), {})[q["curve"]] = q

        def verdict(q):
            return f"{'collapses' if q['collapses'] else 'differs'} ({fmt(q['ratio'], 2)})"
        for (a, b), q in pairs.items():
            R_ = q["R"]
            L.append(f"| {a} vs {b} | {fmt(R_['x_max'], 3)} | {fmt(R_['eta_ratio'], 3)} | {fmt(R_['tc_ratio'], 3)} ± "
                     f"{fmt(R_.get('tc_ratio_err'), 2)} ({'scales' if R_.get('tc_scales') else 'does not scale'}) "
                     f"| {'same' if R_['collapses'] else 'differs'} ({fmt(R_['ratio'], 2)}) | "
                     + " | ".join(verdict(q[c]) for c in ("nu_over_nu0", "eps_zz", "eps_zx"))
                     + f" | {fmt(R_['trig_ratio'], 3)} |")
        L += ["", f"![{name}]({rel}.png)", "", f"[PDF]({rel}.pdf) · [data]({rel}.csv) · [JSON]({rel}.json)", ""]

# dry controls (rule dry_controls, postproc.dry) beside the immersed run of the same bed and angle
dry = [json.load(open(p)) for p in getattr(smk.input, "dry", [])]
if dry:
    imm = {(round(r["nu_0"], 4), float(r["theta_deg"])): r for r in runs if r["backend"] == wfutil.ref_backend(cfg)}
    L += ["## Dry controls: the immersed protocol without the fluid", "",
          "Each bed tilted at once from its relaxed state, like the immersed runs, with the fluid removed (no drag, no "
          "pore pressure; the grains keep their buoyant weight, or carry their full weight where the law column says 1 g; `cases/yade/avalanche.py --set fluid=none`). "
          "Where the law names a drag, every grain also feels a linear drag of that multiple of the mean drag the fluid "
          "puts on a grain of the bed, with the fluid taken at rest (`--set dry_drag=F`): the most damping the fluid can "
          "give, without its pore pressure. Verdict "
          "(postproc/dry.py): the bed avalanches when |v_x^cm| over the last quarter of the hold exceeds 0.01 sqrt(g d) "
          "and is not smaller than over the quarter before, else it stands (the dry tilting test's criterion). "
          f"Immersed: the `{wfutil.ref_backend(cfg)}` run of the same bed and angle (outcome as in Runs).", "",
          "Analysed as the immersed runs: the outcome that postproc.failure gives the control's record (fails, stops, "
          "undecided; the one to read for a drag control, whose speeds the drag caps below the verdict's threshold).", "",
          "| nu_0 | theta (deg) | contact law | dry verdict | analysed as immersed | dry v_x^cm by quarter (m/s) "
          "| dry eps_zx end | dry nu end "
          "| hold (s) | immersed outcome | immersed v_x^cm peak / end (m/s) | immersed eps_zx end | cost (wall s / s) |",
          "| --- " * 13 + "|"]
    for c in sorted(dry[0]["controls"], key=lambda c: (c["kn"], c["theta_deg"], c["nu_0"])):
        r = imm.get((round(c["nu_0"], 4), float(c["theta_deg"])))
        L.append(f"| {fmt(c['nu_0'])} | {fmt(c['theta_deg'])} | {c['law']} | {c['verdict']} | "
                 f"{c.get('creep_outcome') or '–'} | "
                 + " ".join(fmt(v, 2) for v in c["vx_cm_quarters"])
                 + f" | {fmt(c['eps_zx_end'], 3)} | {fmt(c['nu_end'])} | {fmt(c['t_end'], 2)} | "
                 + (f"{fails(r)} | {fmt(r.get('vx_cm_peak'), 2)} / {fmt(r['vx_cm_end'], 2)} | "
                    f"{fmt(r.get('eps_zx_end'), 3)}" if r else "– | – | –")
                 + f" | {fmt(c.get('wall_per_simulated_s'), 3)} |")
    L += ["", "Instantaneous dry tilt, per bed and contact law: the largest grid angle at which it stands and the "
          "smallest at which it avalanches (beside the dry tilting test's stepped start angle, section Angle of "
          "repose, when measured):", "", "| nu_0 | contact law | stands up to (deg) | avalanches from (deg) |",
          "| --- | --- | --- | --- |"]
    for a in dry[0]["dry_angles"]:
        L.append(f"| {fmt(a['nu_0'])} | {a['law']} | {fmt(a['stands_up_to_deg'], 3)} | {fmt(a['avalanches_from_deg'], 3)} |")
    L += [""]

# the paper's findings next to ours (postproc.findings), reference backend
ref_runs = [r for r in runs if r["backend"] == wfutil.ref_backend(cfg)]
L += ["## The paper's findings and ours", "",
      f"Backend `{wfutil.ref_backend(cfg)}`, {len(ref_runs)} runs. Ours: fitted constants with their standard "
      "errors, or the mean over the runs with the spread (standard deviation) between them; the paper's value "
      "(or its text, where it states no number) with where in the paper it is stated (postproc/paper.py "
      "FINDINGS). verdict: "
      "agrees within 2 uncertainties, or by how many it differs (postproc/findings.py).", ""]
L += findings.markdown(findings.table(ref_runs, ref))
L += [""]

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

write_text(out, "\n".join(L))
print(f"report: {out}: {len(runs)} runs, {len(figs)} figures ({n_ok} ok)")
