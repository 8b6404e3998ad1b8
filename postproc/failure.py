"""Creep regime, trigger and failure of one run (docs/physics.md section 6), from its time series.

Input: the per-sample scalars of :func:`postproc.observables.time_series` (t, eps_dot_zx,
eps_zx, eps_zz, tan_psi, nu, and p_f0 when the run has a fluid) and the run's run.json
(for the tilt transient). Every rule below is one documented step with its parameter in
:class:`Rules`; times are in seconds and are converted to samples with the record's
median sampling interval, so a record sampled every 1 ms or every 2 ms is judged alike.

Windows
-------
* **Tilt transient** ``[0, t_transient)``: tilting the bed at t = 0 sets off a pressure
  wave in the fluid (and an elastic response of the grains, much shorter); the paper
  disregards "the initial peak value due to sudden inclination". It is excluded from
  every decision and every creep average. ``t_transient`` = one round trip of sound
  between the base and the open top of the fluid, 2 (z_top_fluid - z_base) / c_s with
  c_s = (dx / dt_LBM) / sqrt(3) from run.json's ``derived`` block, at least
  ``transient_min_s``; ``transient_s`` when given; ``transient_default_s`` for a record
  without those numbers.
* **Early creep window** ``[t_transient, t_transient + early_s]``: decides the regime and
  gives tan psi+ (below).
* **Creep window** ``[t_transient, t_creep_end]`` with t_creep_end = t_trig (else t_fail)
  for a bed that fails, t_stop for a bed that stops (below), the end of the record
  otherwise (undecided: still creeping): the creep averages (<R>, t_c, Figs. 11, 12, 15,
  16) use it. A bed that stops creeps no more after t_stop: the rest that follows is
  not creep, and a record that runs on at rest does not change its creep averages.
* **Stop** t_stop (a bed that stops, fails = 0): the first sample of the final rest, i.e.
  the sample after the last one whose running median of |eps_dot_zx| is at least
  ``arrest_ratio`` times the creep reference of step 2 (the median |eps_dot_zx| of the
  moving samples of the early window); t_transient when no sample reaches it. It depends
  on the record up to the last motion only.
* **Peak dilatancy** tan psi+ is the largest filtered tan psi over the moving samples of
  the early creep window, for every regime: the dilatancy of the first slip after the
  tilt, while nu is still nu_0 (the argument of Eq. 13). Not the peak over the whole
  creep: a bed that creeps by stick-slip re-slips many times, each re-slip starts from
  rates close to rest where the ratio is noisy, and the maximum over a record then grows
  with the record's length (and it belongs to a bed that has already dilated below nu_0).

Every sample of the tilt transient is left out before filtering, so that no filtered
value of the creep windows contains one (a running median centred at t_transient would
otherwise reach back into it).

Filtering
---------
tan psi = -eps_dot_zz / eps_dot_zx is the ratio of two rates; where the bed is at rest
both are noise and so is their ratio. A sample *moves* when |eps_dot_zx| >=
``rest_ratio`` times the median |eps_dot_zx| over the early window (a threshold
relative to the creep, not to post-failure flow rates, which are orders of magnitude
larger); tan psi at samples that do not move is dropped, and what is left is smoothed
by a centred running median over ``filter_s`` (9 ms: 9 samples at 1 ms), which rejects
the spikes of the ratio. nu is smoothed by the same running median.

Regime (step 1)
---------------
Over the early window: the secant dilatancy tan psi_early = -Delta eps_zz / Delta
eps_zx (the ratio of the strain increments: robust where the instantaneous ratio is
noisy), the change of nu and the mean p_f(0):

* ``rest``: Delta eps_zx < ``rest_strain`` (the bed does not move),
* ``dense``: tan psi_early > ``tan_psi_noise`` and (nu decreases or p_f(0) < 0): it
  dilates, under suction,
* ``loose``: tan psi_early < -``tan_psi_noise`` and (nu increases or p_f(0) > 0): it
  contracts, the pore pressure at the base is positive,
* ``neutral``: neither (the bed shears at constant volume: at the transition).

The regime does not depend on whether a trigger is found.

Failure (step 2)
----------------
A bed *fails* after sample i when it keeps moving to the end of the record: the
running median of |eps_dot_zx| never falls below ``arrest_ratio`` times the creep
reference (the median |eps_dot_zx| from t_transient to i), and over the last
``filter_s`` of the record it is at least ``flow_ratio`` times that reference. A dense
bed must moreover accelerate after its candidate trigger or t_fail: the running median
reaches at least ``accel_ratio`` times the reference after i. The paper's failure is
the start of an avalanche, a flow that accelerates out of the creep; a bed that goes on
creeping after psi = 0 at about the rate it crept (or slower) has not failed (yet): it
is undecided and the run must go on. Loose and neutral beds, which flow from the
start, are judged from the end of the early window without this condition. A bed
*stops* (a dilatant slip arrested by the suction it creates, or a creep that dies) when
over the last ``filter_s`` of the record it moves at less than ``arrest_ratio`` times
the reference: it does not fail and has no trigger. Anything else is undecided (NaN:
the run must go on): a bed still creeping at the end at a rate between the two (slower
than its early creep, not at rest), one that stopped and moved again without flowing,
and where less than ``confirm_s`` of record follows i.

End of dilation, t_fail (step 3, dense beds)
--------------------------------------------
The total dilation after the transient is D = nu_s(t_transient) - min nu_s (nu_s the
smoothed nu); a bed that dilates by less than ``nu_noise`` has no t_fail. A sample is
*settled* when nu_s never falls more than delta = max(``nu_noise``, ``settle_frac`` D)
below its value there afterwards: every later dilation is within the fluctuations of
a bed shearing at constant volume. t_fail is the first upward zero crossing of the
smoothed p_f(0) (the suction the dilation created is released: the pore pressure at
the base changes sign) after the creep onset at a settled sample, linearly
interpolated, with the bed failing after it (step 2). Creep noise, slips and rests do
not move t_fail: as long as the bed will dilate further it has not settled, and where
it stops later it does not fail. NaN without a fluid record, and where no such
crossing exists.

Trigger, t_trig (step 4, the paper's definition)
------------------------------------------------
The first instant at which the dilatancy vanishes (psi = 0) with the bed then failing:
the first downward zero crossing of the filtered tan psi after the creep onset (the
first moving sample of the creep window where the filtered tan psi exceeds
``tan_psi_noise``), linearly interpolated between its two samples, such that (a) no
significant dilation follows it (nu_s never falls more than delta below its value at
the crossing: a crossing in the noise of a creep that goes on dilating is not the
trigger) and (b) the bed fails after it (step 2). NaN for beds that do not fail, for
loose, neutral and resting beds, and when psi never crosses zero in the settled part.

Literal trigger, t_trig_first (the paper's words taken literally)
-----------------------------------------------------------------
The paper's trigger read to the letter: the first return of psi to zero after the tilt
transient, i.e. the first downward zero crossing of the same filtered tan psi after the
creep onset, linearly interpolated, with neither condition (a) nor (b): the crossing may
lie in the noise of a creep that dilates further, and the bed need not fail after it.
Reported for every dense bed with a creep onset (NaN when psi never returns to zero),
with eps_zx_trig_first and nu_trig_first, beside the robust t_trig (step 4) that the
model fits and figures use. t_trig_first <= t_trig wherever both exist.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, replace

import numpy as np

from .observables import running_median

__all__ = ["Rules", "RULES", "transient_time", "window_samples", "creep_regime",
           "settled", "fails_after", "stop_time", "analyse_failure", "REGIMES"]

REGIMES = ("dense", "loose", "neutral", "rest")


@dataclass(frozen=True)
class Rules:
    """Parameters of the rules of the module docstring (SI: seconds; the rest dimensionless)."""
    transient_s: float | None = None      # tilt transient; None: from run.json (2 H_f / c_s)
    transient_min_s: float = 0.005        # floor of the computed transient
    transient_default_s: float = 0.02     # when run.json has no lattice numbers
    early_s: float = 0.05                 # length of the early creep window
    filter_s: float = 0.009               # running-median window (>= 3 samples, odd)
    tan_psi_noise: float = 0.01           # |tan psi| below this: neither dilating nor contracting
    rest_strain: float = 1e-4             # Delta eps_zx over the early window below this: at rest
    rest_ratio: float = 0.01              # moving: |eps_dot_zx| >= rest_ratio x early median
    arrest_ratio: float = 0.1             # stopped: running median < arrest_ratio x creep median
    flow_ratio: float = 0.5               # flowing at the end: >= flow_ratio x creep median
    accel_ratio: float = 2.0              # a dense bed's failure: reaches accel_ratio x creep median
    settle_frac: float = 0.15             # delta = settle_frac x total dilation ...
    nu_noise: float = 3e-4                # ... at least this
    confirm_s: float = 0.05               # record needed after a decision point

    def with_(self, **kw) -> "Rules":
        return replace(self, **kw)

    def as_dict(self) -> dict:
        return asdict(self)


RULES = Rules()


def transient_time(meta: dict | None, rules: Rules = RULES) -> float:
    """Length (s) of the tilt transient: ``rules.transient_s`` when set, else one round trip
    of sound between the base and the top of the fluid, 2 (z_top_fluid - z_base) / c_s,
    c_s = (dx / dt_LBM) / sqrt(3) (run.json's ``derived`` block), at least
    ``transient_min_s``; ``transient_default_s`` when run.json lacks those numbers."""
    if rules.transient_s is not None:
        return float(rules.transient_s)
    der = (meta or {}).get("derived") or {}
    try:
        H_f = float(der["z_top_fluid"]) - float(meta["z_base"])
        c_s = float(der["dx"]) / float(der["dt_LBM"]) / np.sqrt(3.0)
        if H_f > 0 and c_s > 0 and np.isfinite(H_f / c_s):
            return max(rules.transient_min_s, 2.0 * H_f / c_s)
    except (KeyError, TypeError, ValueError):
        pass
    return float(rules.transient_default_s)


def window_samples(t, seconds: float, minimum: int = 3) -> int:
    """Number of samples (odd, >= minimum) covering ``seconds`` at the median sampling
    interval of ``t``."""
    t = np.asarray(t, float)
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    n = max(minimum, int(round(seconds / dt)) if dt > 0 else minimum)
    return n if n % 2 else n + 1


def _index_at(t, t_star: float) -> int:
    """First sample at or after t_star (len(t) - 1 at most)."""
    return int(min(np.searchsorted(np.asarray(t, float), t_star - 1e-12), len(t) - 1))


def creep_regime(t, eps_zx, eps_zz, nu, p_f0, i0: int, i1: int, rules: Rules = RULES) -> dict:
    """Step 1 of the module docstring on samples i0..i1 (the early window): regime,
    tan_psi_early (secant), dnu_early, p_f0_early (mean; NaN without fluid), deps_zx_early."""
    dzx = float(eps_zx[i1] - eps_zx[i0])
    dzz = float(eps_zz[i1] - eps_zz[i0])
    dnu = float(nu[i1] - nu[i0])
    pf = float(np.mean(p_f0[i0: i1 + 1])) if p_f0 is not None else np.nan
    tp = -dzz / dzx if dzx != 0 else np.nan
    if not abs(dzx) >= rules.rest_strain:
        reg = "rest"
    elif tp > rules.tan_psi_noise and (dnu < 0 or pf < 0):
        reg = "dense"
    elif tp < -rules.tan_psi_noise and (dnu > 0 or pf > 0):
        reg = "loose"
    else:
        reg = "neutral"
    return {"regime": reg, "tan_psi_early": tp, "dnu_early": dnu, "p_f0_early": pf,
            "deps_zx_early": dzx}


def fails_after(g, gm, i: int, i0: int, w: int, n_confirm: int, rules: Rules = RULES,
                moving=None, accelerates: bool = False) -> float:
    """Step 2: 1.0 if the bed keeps moving from sample i to the end of the record, 0.0 if it
    is at rest at the end, NaN otherwise (still creeping slowly, or too little record:
    fewer than n_confirm samples follow i). g = |eps_dot_zx|, gm its running
    median over w samples, i0 the start of the creep window; the reference is the median of
    g over the samples of i0..i that move (``moving``, all when None): a crossing found in
    the noise of a long rest is judged against the creep before the rest, not against the
    rest itself. With ``accelerates`` (a dense bed's candidate trigger) a bed that keeps
    moving fails only if gm reaches ``accel_ratio`` times the reference after i; else NaN."""
    n = len(g)
    if n - 1 - i < n_confirm:
        return np.nan
    seg = g[i0: i + 1]
    if moving is not None and np.any(moving[i0: i + 1]):
        seg = seg[moving[i0: i + 1]]
    ref = float(np.nanmedian(seg))
    if not ref > 0:
        return 0.0
    later = gm[min(n - 1, i + 1 + w // 2):]
    later = later[np.isfinite(later)]
    end = float(np.nanmedian(g[max(i + 1, n - w):]))
    if end < rules.arrest_ratio * ref:       # at rest at the end of the record: it stopped
        return 0.0
    if len(later) and np.any(later < rules.arrest_ratio * ref):
        return np.nan                        # stopped, then moved again: not (yet) a failure
    if end < rules.flow_ratio * ref:
        return np.nan                        # still moving, slower than it crept: undecided
    if accelerates and not (len(later) and np.nanmax(later) >= rules.accel_ratio * ref):
        return np.nan                        # creeping on after psi = 0, not accelerating: undecided
    return 1.0


def settled(nu_s, i0: int, rules: Rules = RULES) -> dict:
    """Step 3's settling test on the smoothed nu from sample i0: {'dilation': D, 'delta':
    delta, 'ok': bool array over all samples (True where nu_s never falls more than delta
    below its value there afterwards; False before i0)}."""
    nu_s = np.asarray(nu_s, float)
    suffix_min = np.minimum.accumulate(nu_s[::-1])[::-1]
    D = float(nu_s[i0] - suffix_min[i0]) if len(nu_s) > i0 else 0.0
    delta = max(rules.nu_noise, rules.settle_frac * D)
    ok = suffix_min >= nu_s - delta
    ok[:i0] = False
    return {"dilation": D, "delta": delta, "ok": ok}


def _upward(f, i_start: int):
    """Upward zero crossings of f (NaNs skipped) after i_start: (j, j_next, fraction) with
    f[j] < 0 <= f[j_next], consecutive finite samples."""
    for a, b, frac in _crossings(-np.asarray(f, float), i_start):
        yield a, b, frac


def _crossings(f, i_start: int):
    """Downward zero crossings of f (NaNs skipped) after i_start: (j, j_next, fraction) with
    f[j] > 0 >= f[j_next], consecutive finite samples."""
    idx = np.flatnonzero(np.isfinite(f))
    idx = idx[idx >= i_start]
    for a, b in zip(idx[:-1], idx[1:]):
        if f[a] > 0 >= f[b]:
            yield a, b, f[a] / (f[a] - f[b])


def analyse_failure(ts, meta: dict | None = None, rules: Rules = RULES) -> dict:
    """Steps 1-4 of the module docstring on a time-series table ``ts`` (columns t, eps_dot_zx,
    eps_zx, eps_zz, tan_psi, nu; p_f0 optional). Returns a dict: regime, fails (1/0/NaN),
    t_transient, t_early_end, t_onset, tan_psi_plus, tan_psi_early, dnu_early, p_f0_early,
    dilation, t_fail, nu_fail, eps_zx_fail, t_trig, nu_trig, eps_zx_trig, t_trig_first,
    nu_trig_first, eps_zx_trig_first (the literal trigger), t_stop, t_creep_end."""
    t = np.asarray(ts["t"], float)
    n = len(t)
    nan = np.nan
    out = {"regime": "rest", "fails": nan, "t_transient": nan, "t_early_end": nan, "t_onset": nan,
           "tan_psi_plus": nan, "tan_psi_early": nan, "dnu_early": nan, "p_f0_early": nan,
           "deps_zx_early": nan, "dilation": nan, "t_fail": nan, "nu_fail": nan, "eps_zx_fail": nan,
           "t_trig": nan, "nu_trig": nan, "eps_zx_trig": nan, "t_trig_first": nan, "nu_trig_first": nan,
           "eps_zx_trig_first": nan, "t_stop": nan, "t_creep_end": nan}
    if n < 3:
        return out
    t_tr = transient_time(meta, rules)
    i0 = _index_at(t, t_tr)
    i1 = max(i0 + 1, min(n - 1, int(np.searchsorted(t, t_tr + rules.early_s + 1e-12)) - 1))
    if i1 >= n:
        return out | {"t_transient": t_tr}
    w = window_samples(t, rules.filter_s)
    n_conf = window_samples(t, rules.confirm_s, minimum=1)
    ezx = np.asarray(ts["eps_zx"], float)
    ezz = np.asarray(ts["eps_zz"], float)
    nu = np.asarray(ts["nu"], float)
    pf = np.asarray(ts["p_f0"], float) if "p_f0" in ts else None
    out |= {"t_transient": t_tr, "t_early_end": float(t[i1])}
    out |= creep_regime(t, ezx, ezz, nu, pf, i0, i1, rules)

    g = np.abs(np.asarray(ts["eps_dot_zx"], float))
    gm = running_median(g, w)
    g_early = float(np.nanmedian(g[i0: i1 + 1]))
    moving = g >= rules.rest_ratio * g_early if g_early > 0 else np.zeros(n, bool)
    after_transient = np.arange(n) >= i0
    f = running_median(np.where(moving & after_transient, np.asarray(ts["tan_psi"], float), np.nan), w)
    nu_s = running_median(nu, w)
    out = _classified(out, t, f, nu, ezx, pf, g, gm, moving, nu_s, i0, i1, w, n_conf, rules)
    fe = f[i0: i1 + 1]        # tan psi+: the early window, for every regime
    if np.any(np.isfinite(fe)):
        out["tan_psi_plus"] = float(np.nanmax(fe))
    return out


def stop_time(t, g, gm, moving, i0: int, i1: int, rules: Rules = RULES) -> float:
    """t_stop of the module docstring: the first sample after the last one (from i0) whose
    running median gm of |eps_dot_zx| is at least arrest_ratio times the creep reference
    (median of g over the moving samples of the early window i0..i1, as fails_after at
    i1); t[i0] when none is."""
    seg = g[i0: i1 + 1]
    if moving is not None and np.any(moving[i0: i1 + 1]):
        seg = seg[moving[i0: i1 + 1]]
    ref = float(np.nanmedian(seg))
    above = np.flatnonzero(np.nan_to_num(gm[i0:], nan=0.0) >= rules.arrest_ratio * ref) if ref > 0 else []
    if not len(above):
        return float(t[i0])
    return float(t[min(len(t) - 1, i0 + int(above[-1]) + 1)])


def _classified(out, t, f, nu, ezx, pf, g, gm, moving, nu_s, i0, i1, w, n_conf, rules):
    """Steps 2-4 of analyse_failure, after the regime (step 1); the creep window's end."""
    out = _outcome(out, t, f, nu, ezx, pf, g, gm, moving, nu_s, i0, i1, w, n_conf, rules)
    if out["fails"] == 0.0:     # a bed that stops: its creep ends where it stops
        out["t_stop"] = stop_time(t, g, gm, moving, i0, i1, rules)
        out["t_creep_end"] = out["t_stop"]
    return out


def _outcome(out, t, f, nu, ezx, pf, g, gm, moving, nu_s, i0, i1, w, n_conf, rules):
    """Steps 2-4 of analyse_failure and the literal trigger."""
    if out["regime"] != "dense":
        if out["regime"] != "rest":
            out["fails"] = fails_after(g, gm, i1, i0, w, n_conf, rules, moving)
        out["t_creep_end"] = float(t[-1])
        return out

    on = np.flatnonzero(np.nan_to_num(f[i0:], nan=-np.inf) > rules.tan_psi_noise)
    i_on = i0 + int(on[0]) if len(on) else i0
    out["t_onset"] = float(t[i_on])
    if len(on):   # the literal trigger: the first return of psi to zero after the onset
        for a, b, frac in _crossings(f, i_on):
            tc = float(t[a] + (t[b] - t[a]) * frac)
            out |= {"t_trig_first": tc, "nu_trig_first": float(np.interp(tc, t, nu)),
                    "eps_zx_trig_first": float(np.interp(tc, t, ezx))}
            break
    st = settled(nu_s, i0, rules)
    out["dilation"] = st["dilation"]
    if st["dilation"] <= rules.nu_noise:     # "dense" by its early dilatancy, but nu does not drop
        out["fails"] = fails_after(g, gm, i1, i0, w, n_conf, rules, moving)
        out["t_creep_end"] = float(t[-1])
        return out

    def accepted(a):      # settled there, and failing after it
        return st["ok"][a] and fails_after(g, gm, a, i0, w, n_conf, rules, moving, accelerates=True) == 1.0

    if pf is not None:    # step 3
        for a, b, frac in _upward(running_median(pf, w), i_on):
            if accepted(a):
                tf = float(t[a] + (t[b] - t[a]) * frac)
                out |= {"t_fail": tf, "nu_fail": float(np.interp(tf, t, nu)),
                        "eps_zx_fail": float(np.interp(tf, t, ezx))}
                break
    for a, b, frac in _crossings(f, i_on):    # step 4
        if accepted(a):
            tc = float(t[a] + (t[b] - t[a]) * frac)
            out |= {"t_trig": tc, "nu_trig": float(np.interp(tc, t, nu)),
                    "eps_zx_trig": float(np.interp(tc, t, ezx))}
            break
    if not (np.isfinite(out["t_trig"]) or np.isfinite(out["t_fail"])):   # no failure: undecided, or stops?
        f_end = fails_after(g, gm, i1, i0, w, n_conf, rules, moving)
        out["fails"] = 0.0 if f_end == 0.0 else np.nan
        out["t_creep_end"] = float(t[-1])
        return out
    out["fails"] = 1.0
    out["t_creep_end"] = out["t_trig"] if np.isfinite(out["t_trig"]) else out["t_fail"]
    return out
