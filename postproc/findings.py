"""The paper's quantitative findings next to ours: one row per finding, for the report.

Our side is computed from the per-run summaries (postproc.run_summary.summary, the
workflow's analysis JSON files) and the fitted constants (postproc.model_constants). The
paper's side comes from :data:`postproc.paper.FINDINGS`: the paper's value (or its text, where
it states no number) with where in the paper it is stated. Nothing here is typed from our
own results.

Each row: key, finding, ours (text), ours_value, ours_err, n, paper (text), paper_value,
verdict, comment. ``verdict`` compares a numeric paper value with ours: "agrees" when
|ours - paper| <= 2 err (err: the fit's standard error, or the spread of the runs),
"differs (k sigma)" otherwise, "no uncertainty" when ours has none (one run, or a fit
without degrees of freedom), "no paper value" / "no value of ours" when a side is missing.

Which runs count (the paper's definitions, docs/physics.md sections 6-7):

* trigger quantities (eps_zx^trig, nu_trig, theta_c at the trigger): dense runs that fail
  with a trigger, every angle; spread = standard deviation over those runs; the strain at
  the literal trigger (failure.py: the first return of psi to zero): every dense run that
  has one, whether it fails or not;
* outcome of the dense beds: how many of the dense runs with nu_0 >= 0.60 fail, stop, or are
  undecided;
* creep quantities (<R>, Z, a_c, theta_c, I_max, Eq. 23's ratio): dense runs, over their
  creep window (after the tilt transient, up to the trigger, or to where the bed stops);
  I_max is the largest I at the top layer (where the paper quotes it), with the largest at
  mid-height beside it;
* nu in the flow after failure: runs that fail, go on FLOW_AFTER_S beyond their trigger
  (run_summary.flow_state) and flow at a steady packing fraction (|nu_flow_drift| <=
  STEADY_DRIFT between the two halves of the window: a bed still contracting or dilating is
  not in the steady flow the paper's nu* describes).
"""
from __future__ import annotations

import numpy as np

from . import model
from . import paper as paper_mod
from .model_constants import by_angle

__all__ = ["table", "markdown", "verdict", "STEADY_DRIFT"]

STEADY_DRIFT = 1e-3


def _f(x):
    try:
        x = float(x)
    except (TypeError, ValueError):
        return np.nan
    return x


def _fmt(x, nd=3):
    return "–" if not np.isfinite(_f(x)) else f"{_f(x):.{nd}g}"


def verdict(value, err, paper_value) -> str:
    """See the module docstring."""
    v, e, p = _f(value), _f(err), _f(paper_value)
    if not np.isfinite(v):
        return "no value of ours"
    if not np.isfinite(p):
        return "no paper value"
    if not np.isfinite(e) or e <= 0:
        return "no uncertainty"
    k = abs(v - p) / e
    return "agrees" if k <= 2.0 else f"differs ({k:.1f} sigma)"


def _spread(runs, key, where):
    x = np.array([_f(r.get(key)) for r in runs if where(r)], float)
    x = x[np.isfinite(x)]
    if not len(x):
        return np.nan, np.nan, 0
    return float(x.mean()), (float(x.std(ddof=1)) if len(x) > 1 else np.nan), len(x)


def _is_dense(r):
    return r.get("regime") == "dense"


def _fails_with_trigger(r):
    return _is_dense(r) and _f(r.get("fails")) == 1.0 and np.isfinite(_f(r.get("t_trig")))


def _steady_flow(r):
    return abs(_f(r.get("nu_flow_drift"))) <= STEADY_DRIFT


def _const(consts, key):
    c = consts.get(key) or {}
    return _f(c.get("value")), _f(c.get("err")), int(c.get("n") or 0), c.get("note", "")


def _pm(v, e, n, nd=3, what=""):
    if not np.isfinite(v):
        return "–"
    s = _fmt(v, nd)
    if np.isfinite(e):
        s += f" ± {_fmt(e, 2)}"
    return s + f" (n = {n}{', ' + what if what else ''})"


def table(runs: list[dict], consts: dict, paper: dict | None = None) -> list[dict]:
    """Rows as in the module docstring. runs: per-run summaries of one backend; consts: that
    backend's constants (model_constants); paper: FINDINGS-like dict (default the project's)."""
    paper = paper_mod.FINDINGS if paper is None else paper
    rows = []

    def add(key, ours, v=np.nan, e=np.nan, n=0, comment=""):
        p = paper.get(key, {})
        pv = p.get("value")
        ptxt = p.get("text") or (_fmt(pv, 4) if pv is not None else "–")
        if p.get("source"):
            ptxt += f" ({p['source']})"
        ver = verdict(v, e, pv)
        if pv is None and p.get("text"):   # the paper's value is a text (an approximate time, a range)
            ver = "see the comment" if (comment or p.get("comment")) else "compare with the text"
        elif ver == "no value of ours" and ours not in ("–", "") and not ours.startswith("– ("):
            ver = "no paper value" if pv is None else "see the text"     # ours is a text (one number per angle)
        rows.append({"key": key, "finding": p.get("finding", key), "ours": ours, "ours_value": _f(v),
                     "ours_err": _f(e), "n": n, "paper": ptxt, "paper_value": _f(pv),
                     "verdict": ver, "comment": " ".join(x for x in (comment, p.get("comment", ""))
                                                                        if x)})

    for key in ("nu_transition", "a", "nu_star", "ab", "s", "theta_r_deg", "theta_r_R1_deg", "a_eq35"):
        v, e, n, note = _const(consts, key)
        add(key, _pm(v, e, n, 4) if np.isfinite(v) else f"– ({note})" if note else "–", v, e, n)
    per = by_angle(consts, "a")
    if per:   # Eq. 13 at each angle alone, on the rows of a and nu*
        for key in ("a", "nu_star"):
            txt = "; ".join(f"{tag} deg alone: {_pm(*_const(consts, f'{key}_th{tag}')[:3], 4)}" for tag in per)
            row = next(r for r in rows if r["key"] == key)
            row["comment"] = (f"Each angle's own fit: {txt}. " + row["comment"]).strip()
    a, _, _, _ = _const(consts, "a")
    a35, a35e, _, _ = _const(consts, "a_eq35")
    if np.isfinite(a) and np.isfinite(a35):
        rows[-1]["comment"] = (f"Eq. 35 holds with Eq. 13's a when a_eq35 = a = {_fmt(a)}: ratio {_fmt(a35 / a)}. "
                               + rows[-1]["comment"]).strip()

    th_r = {k: _const(consts, k) for k in ("theta_r_deg", "theta_r_fit_deg", "theta_r_R1_deg")}
    row = next(r for r in rows if r["key"] == "theta_r_deg")
    row["comment"] = (f"Ours beside each other: the dry stop angle {_pm(*th_r['theta_r_deg'][:3], 3)}; "
                      f"where <R> = 1 (Eq. 42, b = 0) {_pm(*th_r['theta_r_R1_deg'][:3], 3)}; Eq. 41's fit "
                      f"(theta_r at nu_0 = nu*) {_pm(*th_r['theta_r_fit_deg'][:3], 3)}. " + row["comment"]).strip()

    dense60 = [r for r in runs if _is_dense(r) and _f(r.get("nu_0")) >= 0.60 - 5e-3]
    nf = sum(_f(r.get("fails")) == 1.0 for r in dense60)
    ns_ = sum(_f(r.get("fails")) == 0.0 for r in dense60)
    add("outcome_dense", (f"{nf} fail, {ns_} stop, {len(dense60) - nf - ns_} undecided of {len(dense60)} dense runs"
                          if dense60 else "–"), n=len(dense60))
    if dense60:   # the paper: every dense bed fails
        rows[-1]["verdict"] = "agrees" if nf == len(dense60) else f"differs ({len(dense60) - nf} of {len(dense60)} do not fail)"

    for key, col, where, what in (("eps_zx_trig", "eps_zx_trig", _fails_with_trigger, "spread over runs"),
                                  ("eps_zx_trig_first", "eps_zx_trig_first", _is_dense, "spread over runs"),
                                  ("nu_trig", "nu_trig", _fails_with_trigger, "spread over runs"),
                                  ("eq23_ratio", "eq23_ratio", _is_dense, "spread over runs"),
                                  ("Z_creep", "Z_creep", _is_dense, "spread over runs"),
                                  ("a_c0", "a_c0", _is_dense, "spread over runs"),
                                  ("a_c_creep", "a_c_creep", _is_dense, "spread over runs"),
                                  ("theta_c0", "theta_c0", _is_dense, "spread over runs"),
                                  ("theta_c_trig", "theta_c_trig", _fails_with_trigger, "spread over runs"),
                                  ("nu_flow", "nu_flow", _steady_flow, "spread over runs")):
        v, e, n = _spread(runs, col, where)
        add(key, _pm(v, e, n, 4, what if n > 1 else ""), v, e, n)

    # <R>(theta): one number per angle
    th = sorted({_f(r.get("theta_deg")) for r in runs if _is_dense(r)})
    parts = []
    for t in th:
        v, e, n = _spread(runs, "R_mean", lambda r, t=t: _is_dense(r) and _f(r.get("theta_deg")) == t)
        if np.isfinite(v):
            parts.append(f"{t:g} deg: {_pm(v, e, n)}")
    s_p, thr_p = (paper.get(k, {}).get("value") for k in ("s", "theta_r_R1_deg"))
    pred = ""
    if s_p is not None and thr_p is not None and th:    # the paper's Eq. 42 (b ~ 0) at our angles
        Rp = [float(model.R_theta(t, np.tan(np.deg2rad(thr_p)), s_p, thr_p, 0.0, 0.0, 0.6, 0.6)) for t in th]
        pred = ("With the paper's s = " + _fmt(s_p) + " and theta_r = " + _fmt(thr_p) + " deg (b ~ 0), Eq. 42 gives "
                + ", ".join(f"{_fmt(R, 3)} at {t:g} deg" for R, t in zip(Rp, th)) + ".")
    add("R_theta", "; ".join(parts) if parts else "–", n=len(parts), comment=pred)

    # I_max: the largest at the top layer over the dense runs' creep windows, mid-height beside it
    def largest(col):
        im = [(_f(r.get(col)), r) for r in runs if _is_dense(r) and np.isfinite(_f(r.get(col)))]
        return (max(im, key=lambda x: x[0]), len(im)) if im else (None, 0)
    (top, n_top), (mid, n_mid) = largest("I_top_max"), largest("I_max")
    txt = [f"{lab} {_fmt(x[0])} (nu_0 = {_fmt(x[1]['nu_0'], 3)}, theta = {_fmt(x[1]['theta_deg'])} deg; "
           f"largest of {n} runs)" for lab, x, n in (("top layer", top, n_top), ("mid-height", mid, n_mid)) if x]
    add("I_max", "; ".join(txt) if txt else "–", top[0] if top else np.nan, np.nan, n_top)

    # the absolute time scale: the paper's reported failure time against its own Eq. 30/35
    P = paper_mod.PAPER
    ts = paper_mod.time_scales(a * (P["nu_0"] - _const(consts, "nu_star")[0]) if np.isfinite(a) else np.nan,
                               _const(consts, "eps_zx_trig_mean")[0])
    tc = ", ".join(f"{_fmt(x['t_c'])} s (R = {x['R']:g})" for x in ts)
    trig = ", ".join(_fmt(x["t_trig_eq35"]) for x in ts)
    dense_main = [r for r in runs if _fails_with_trigger(r) and abs(_f(r.get("theta_deg")) - P["theta_deg"]) < 1e-6]
    ours = "; ".join(f"t_trig {_fmt(r['t_trig'])} s at nu_0 {_fmt(r['nu_0'], 3)}, eta {_fmt(r.get('run_eta'))} Pa s, "
                     f"t_trig/t_c {_fmt(_f(r['t_trig']) / _f(r.get('t_c')))}" for r in dense_main) or "–"
    add("t_fail_abs", ours, comment=f"With the paper's parameters its Eq. 30 gives t_c = {tc} at nu_0 = "
        f"{P['nu_0']:g}, {P['theta_deg']:g} deg, and Eq. 35 (this report's a, nu*, <eps_zx^trig>) a trigger after "
        f"{trig} s: the paper's reported time is not consistent with its own model. Compare t/t_c, not seconds.")
    return rows


def markdown(rows: list[dict]) -> list[str]:
    """The table as markdown lines."""
    L = ["| finding | ours (± err, n) | paper | verdict | comment |", "| --- | --- | --- | --- | --- |"]
    for r in rows:
        L.append(f"| {r['finding']} | {r['ours']} | {r['paper']} | {r['verdict']} | {r['comment']} |")
    return L
