"""postproc.failure: regime, trigger (t_trig) and failure (t_fail) on records built to defeat
the obvious mistakes: a tilt transient with the wrong sign, noisy creep whose filtered
dilatancy crosses zero, slip-arrest-slip, slow acceleration, arrests, loose beds with a
brief dilation. Time series are built directly (the columns of observables.time_series):
eps_dot_zz = -tan psi x eps_dot_zx, nu = nu_0 exp(eps_zz) (mass conservation), p_f(0)
proportional to eps_dot_zz (Darcy, Eq. 23) plus noise. Sampling 1 ms, as the runs."""
import numpy as np
import pandas as pd
import pytest

from postproc import failure, observables as ob

DT = 1e-3
RULES = failure.RULES.with_(transient_s=0.02)


def record(t, gd, tan_psi, nu0=0.62, K=2000.0, pf_noise=0.0, seed=0, psi_noise=0.0):
    """Time-series table from a shear rate gd(t) (1/s) and dilatancy tan_psi(t); p_f(0) =
    K eps_dot_zz (Pa; K > 0: suction while dilating) + noise. ``psi_noise`` is added to the
    tan_psi column only: the noise of a ratio of top-slice velocities, not a change of volume
    (nu, eps_zz and p_f(0) follow the clean tan_psi)."""
    rng = np.random.default_rng(seed)
    ezz_dot = -np.asarray(tan_psi) * gd
    ezz = ob.cumulative(t, ezz_dot)
    return pd.DataFrame({"t": t, "eps_dot_zx": gd, "eps_dot_zz": ezz_dot, "eps_zx": ob.cumulative(t, gd),
                         "eps_zz": ezz, "tan_psi": tan_psi + psi_noise * rng.normal(size=len(t)),
                         "nu": nu0 * np.exp(ezz),
                         "p_f0": K * ezz_dot + pf_noise * rng.normal(size=len(t))})


def test_transient_from_run_json():
    """One round trip of sound over the fluid height: H_f = 31 d = 0.0214 m, c = 3 m/s ->
    c_s = 1.732 m/s, 2 H_f / c_s = 24.7 ms; without lattice numbers the default."""
    meta = {"z_base": 0.0, "derived": {"z_top_fluid": 0.0214, "dx": 6.9e-5, "dt_LBM": 2.3e-5}}
    assert failure.transient_time(meta) == pytest.approx(2 * 0.0214 / (3.0 / np.sqrt(3)), rel=1e-9)
    assert failure.transient_time({}) == failure.RULES.transient_default_s
    assert failure.transient_time(meta, RULES) == 0.02


def test_noisy_creep_crossings_are_not_the_trigger():
    """A dense bed creeps for 0.6 s with tan psi = 0.05 + white noise 0.1 (the 6 d 0.62 bed's
    creep: +0.05 with zero crossings of the filtered value), dilation ends at 0.6 s (tan psi
    then 0 + noise), the suction is released at 0.62 s and the bed accelerates. The filtered
    tan psi crosses zero many times during the creep; t_trig must not be one of those: it is
    the first crossing once the bed has settled, i.e. within the settling band delta = 0.15 of
    the total dilation, which in this linear creep is its last 15 % (0.51-0.6 s), or within
    the 9-sample filter after 0.6 s; t_fail at the release of the suction (0.62 s, within
    10 ms: the p_f(0) noise is 2 Pa on a 100 Pa ramp over 20 ms)."""
    t = np.arange(0, 1.0, DT)
    for seed in range(10):
        rng = np.random.default_rng(seed)
        psi = np.where(t < 0.6, 0.05, 0.0)
        gd = np.where(t < 0.62, 1.0, 1.0 + 20 * (t - 0.62))
        ts = record(t, gd, psi, seed=seed, psi_noise=0.1)
        ts["p_f0"] = np.where(t < 0.6, -100.0, np.where(t < 0.62, -100 + 5000 * (t - 0.6), 20.0)) \
            + 2.0 * rng.normal(size=len(t))
        f = ob.running_median(np.where(t > 0.02, ts["tan_psi"], np.nan), 9)
        assert np.sum((f[20:500] > 0) & (f[21:501] <= 0)) >= 1       # the creep's noise crossings exist
        r = failure.analyse_failure(ts, rules=RULES)
        assert r["regime"] == "dense" and r["fails"] == 1.0, r
        assert 0.5 < r["t_trig"] < 0.61, r
        assert abs(r["t_fail"] - 0.62) < 0.01, r
        assert r["eps_zx_trig"] == pytest.approx(np.interp(r["t_trig"], t, ts["eps_zx"]))


def test_slip_arrest_slip_then_failure():
    """Slip (dilating) to 0.1 s, rest 0.1-0.3 s at 1e-4 of the slip rate (tan psi noise of
    +-20, the suction relaxing to -0.2 Pa, whose noise crosses zero), a second dilating slip
    0.3-0.6 s, then failure: constant volume, the suction released at 0.6 s, acceleration. The
    rest's crossings of psi and p_f(0) are not the trigger nor the failure (more dilation
    follows); t_trig ~ 0.6 s, t_fail ~ 0.6 s."""
    t = np.arange(0, 1.0, DT)
    for seed in range(10):
        rng = np.random.default_rng(50 + seed)
        rest = (t >= 0.1) & (t < 0.3)
        gd = np.where(rest, 1e-4, np.where(t < 0.6, 1.0, 1.0 + 10 * (t - 0.6)))
        psi = np.where(rest, 0.0, np.where(t < 0.6, 0.08, -0.01))
        ts = record(t, gd, psi, seed=seed, psi_noise=0.02)
        ts["tan_psi"] += np.where(rest, 20 * rng.normal(size=len(t)), 0.0)
        pf = np.where(t < 0.1, -150.0, np.where(rest, -0.2 - 150 * np.exp(-(t - 0.1) / 0.02),
                                                np.where(t < 0.6, -150.0, 10.0)))
        ts["p_f0"] = pf + 0.5 * rng.normal(size=len(t))
        r = failure.analyse_failure(ts, rules=RULES)
        assert r["regime"] == "dense" and r["fails"] == 1.0, r
        assert 0.59 < r["t_trig"] < 0.61, r
        assert 0.59 < r["t_fail"] < 0.61, r


def test_a_failure_accelerates_out_of_the_creep():
    """After the dilation ends (0.4 s) the shear rate grows to 4x the creep rate by 1 s
    (1 + 5 (t - 0.4)): a failure at 0.4 s. Growing by 5 % per 0.1 s instead (1.3x at the end),
    or creeping on at 0.7x the creep rate (the 0.60 bed at 24 deg: psi = 0, then a steady
    creep with no suction), it has not accelerated out of the creep: undecided (NaN, no
    trigger), not a failure; decaying to 1e-3 of the creep rate it is an arrest."""
    t = np.arange(0, 1.0, DT)
    psi = 0.1 * np.sin(np.pi * t / 0.4) * (t < 0.48)
    cases = ((lambda s: 1.0 + 5.0 * s, 1.0), (lambda s: 1.0 + 0.5 * s, None),
             (lambda s: 0.7 + 0.0 * s, None), (lambda s: 1e-3 + np.exp(-s / 0.01), 0.0))
    for gd_after, fails in cases:
        gd = np.where(t < 0.4, 1.0, gd_after(t - 0.4))
        ts = record(t, gd, psi, K=1000.0, pf_noise=0.5, psi_noise=0.01)
        r = failure.analyse_failure(ts, rules=RULES)
        assert r["regime"] == "dense", r
        assert (np.isnan(r["fails"]) if fails is None else r["fails"] == fails), (gd_after(0.6), r)
        if fails:
            assert abs(r["t_trig"] - 0.4) < 0.006 and abs(r["t_fail"] - 0.4) < 0.006, r
        else:
            assert np.isnan(r["t_trig"]) and np.isnan(r["t_fail"]), r


def test_peak_dilatancy_is_the_first_slip_not_a_late_reslip_nor_the_transient():
    """tan psi+ is the peak of the first slip (early window), for a dense bed whose tilt
    transient (0-20 ms) reads tan psi = 1 at full shear rate, which then rests for 10 ms (its
    samples do not 'move', so a running median centred on the first samples after the
    transient would be made of transient samples only), slips with a peak tan psi of 0.1,
    rests, and re-slips at 0.25-0.35 s with tan psi 0.25 (the late re-slips of a stick-slip
    creep). Expected 0.1 (within the 1 % of the sampled sine's peak); the old windows gave
    0.25 (whole creep) or 1 (a filter reaching into the transient)."""
    t = np.arange(0, 0.5, DT)
    slip = (t >= 0.03) & (t < 0.09)
    reslip = (t >= 0.25) & (t < 0.35)
    gd = np.where(t < 0.02, 1.0, np.where(slip | reslip, 1.0, 1e-5))
    psi = np.where(t < 0.02, 1.0, np.where(slip, 0.1 * np.sin(np.pi * (t - 0.03) / 0.06),
                                            np.where(reslip, 0.25, 0.0)))
    ts = record(t, gd, psi, K=1000.0)
    r = failure.analyse_failure(ts, rules=RULES)
    assert r["regime"] == "dense", r
    assert r["tan_psi_plus"] == pytest.approx(0.1, rel=0.01), r
    f_all = ob.running_median(np.where(gd >= 0.01 * np.median(gd[20:71]), ts["tan_psi"], np.nan), 9)
    assert np.nanmax(f_all[20:71]) > 0.9 and np.nanmax(f_all[20:]) > 0.24    # what the old windows gave


def test_a_bed_still_creeping_slowly_at_the_end_is_undecided_not_arrested():
    """The 0.62 bed at 28 deg: a first slip, then a creep at ~1/3 of the early rate that is
    still going at the end of the record (never below arrest_ratio, never back to
    flow_ratio). It has not stopped: undecided (NaN), not 'arrests' (0); the same creep
    that dies to 1e-4 of the early rate by the end is an arrest."""
    t = np.arange(0, 0.3, DT)
    psi = 0.1 * np.exp(-t / 0.1)
    for late, fails in ((0.3, None), (1e-4, 0.0)):
        gd = np.where(t < 0.07, 1.0, np.where(t < 0.2, 0.3, late))
        r = failure.analyse_failure(record(t, gd, psi, K=1000.0), rules=RULES)
        assert r["regime"] == "dense" and np.isnan(r["t_trig"]), r
        assert (np.isnan(r["fails"]) if fails is None else r["fails"] == fails), (late, r)

def test_dense_bed_that_arrests_has_no_trigger():
    """synthetic.creep_history(outcome='arrest'): the dilatant slip stops at t_trig; psi
    crosses zero as it stops, but the bed does not fail: fails 0, t_trig NaN."""
    from postproc import synthetic
    t = np.arange(0, 0.6, DT)
    gd, ezz, psi, tt = synthetic.creep_history(t, 0.62, gdot_creep=2.0, outcome="arrest")
    r = failure.analyse_failure(record(t, gd, psi), rules=RULES)
    assert r["regime"] == "dense" and r["fails"] == 0.0 and np.isnan(r["t_trig"]), r
    gd, ezz, psi, tt = synthetic.creep_history(t, 0.62, gdot_creep=2.0, outcome="fail")
    r = failure.analyse_failure(record(t, gd, psi), rules=RULES)
    assert r["fails"] == 1.0 and abs(r["t_trig"] - tt) < 0.006 and abs(r["t_fail"] - tt) < 0.003, (r, tt)


def test_loose_bed_with_a_brief_dilation_is_loose():
    """A loose bed contracts (tan psi = 2 (0.57 - 0.585) = -0.03, p_f(0) > 0) after a dilation
    pulse of +0.3 in the first 15 ms (inside the tilt transient), with tan psi noise of 0.05:
    loose, failing, no trigger. The old rule ('dilating' = a filtered tan psi peak above 5e-3)
    called it dense; a window that includes the transient calls it dense too."""
    from postproc import synthetic
    t = np.arange(0, 0.4, DT)
    for seed in range(5):
        gd, ezz, psi, _ = synthetic.creep_history(t, 0.57, gdot_creep=1.0, brief_dilation=0.3)
        ts = record(t, gd, psi, nu0=0.57, psi_noise=0.05, seed=seed)
        r = failure.analyse_failure(ts, rules=RULES)
        assert r["regime"] == "loose" and r["fails"] == 1.0 and np.isnan(r["t_trig"]), r
        assert r["tan_psi_early"] < -0.01 and r["p_f0_early"] > 0 and r["dnu_early"] > 0, r
        assert np.nanmax(ob.running_median(ts["tan_psi"], 9)) > 5e-3    # what fooled the old rule
        r0 = failure.analyse_failure(ts, rules=RULES.with_(transient_s=0.0, early_s=0.015))
        assert r0["regime"] == "dense", r0


def test_rest_and_neutral():
    """A bed that does not move (Delta eps_zx 1e-6 over the early window) is at rest; one that
    shears at constant volume (tan psi noise 0.05 around 0) is neutral."""
    t = np.arange(0, 0.3, DT)
    rng = np.random.default_rng(3)
    r = failure.analyse_failure(record(t, np.full(len(t), 2e-5), 0.1, psi_noise=1.0), rules=RULES)
    assert r["regime"] == "rest", r
    r = failure.analyse_failure(record(t, np.ones(len(t)), 0.0, K=0.0, psi_noise=0.05), rules=RULES)
    assert r["regime"] == "neutral", r


def test_window_samples():
    assert failure.window_samples(np.arange(0, 1, 1e-3), 0.009) == 9
    assert failure.window_samples(np.arange(0, 1, 2e-3), 0.009) == 5
    assert failure.window_samples(np.arange(0, 1, 1e-2), 0.009) == 3


def _creep_then_stop(t_end, t_stop=0.2):
    """A dense bed creeping (tan psi 0.1, suction -20 Pa) that stops at t_stop (its shear rate
    decays with a 5 ms time constant to 1e-6 of the creep rate; the suction with it), then
    rests to t_end."""
    t = np.arange(0, t_end, DT)
    gd = np.where(t < t_stop, 1.0, 1e-6 + np.exp(-(t - t_stop) / 0.005))
    return record(t, gd, np.full(len(t), 0.1), K=200.0, psi_noise=0.01)


def test_a_bed_that_stops_creeps_until_it_stops():
    """The creep window of a bed that stops ends where it stops (t_stop, within the 9-sample
    filter and the decay to 1/10 of the creep rate: 0.2-0.225 s), not at the end of the
    record, and the same bed recorded 0.6 s or 2 s gives the same t_stop and the same
    creep averages <R>, t_c (the rest after the stop is not creep: it has p_f(0) = 0, R =
    1, and averaged in it drags <R> towards 1 and t_c up, the more the longer the record)."""
    from types import SimpleNamespace
    from postproc import run_summary, synthetic
    meta = synthetic.base_meta(nu_0=0.62, theta_deg=26.0)
    out = []
    for t_end in (0.6, 2.0):
        ts = _creep_then_stop(t_end)
        r = failure.analyse_failure(ts, rules=RULES)
        assert r["regime"] == "dense" and r["fails"] == 0.0 and np.isnan(r["t_trig"]), r
        assert 0.2 <= r["t_stop"] < 0.225 and r["t_creep_end"] == r["t_stop"], r
        run = SimpleNamespace(extra={"_analysis": {"ts": ts, "info": r}}, meta=meta, nu_0=0.62)
        c = run_summary.creep_averages(run)
        whole = np.mean(run_summary.R_series(ts, meta)[ts["t"].to_numpy() >= r["t_transient"]])
        assert whole < c["R_mean"] - 0.01, (whole, c)      # what a window to the end of the record gives
        out.append((r["t_stop"], c["R_mean"], c["t_c"]))
    assert out[0] == pytest.approx(out[1], rel=1e-12), out
    assert out[0][1] > 1.05 and np.isfinite(out[0][2]), out


def test_literal_trigger_is_the_first_return_of_psi_to_zero():
    """The paper's trigger read literally (t_trig_first) beside the robust one (t_trig): the
    first slip dilates (tan psi 0.08) and its dilatancy returns to zero at 0.1 s (a short
    contraction, tan psi -0.02, to 0.13 s), the bed creeps on dilating (0.08) and fails at
    0.4 s (constant volume, accelerating). t_trig_first = 0.1 s (the first downward crossing
    of the filtered tan psi after the onset), t_trig = 0.4 s (0.1 s is followed by more
    dilation); each with its own strain and packing fraction. A bed whose psi never returns
    to zero has no literal trigger."""
    t = np.arange(0, 0.8, DT)
    psi = np.where(t < 0.1, 0.08, np.where(t < 0.13, -0.02, np.where(t < 0.4, 0.08, -0.01)))
    gd = np.where(t < 0.4, 1.0, 1.0 + 10 * (t - 0.4))
    for seed in range(5):
        ts = record(t, gd, psi, seed=seed, psi_noise=0.01)
        r = failure.analyse_failure(ts, rules=RULES)
        assert r["regime"] == "dense" and r["fails"] == 1.0, r
        assert abs(r["t_trig_first"] - 0.1) < 0.006 and abs(r["t_trig"] - 0.4) < 0.006, r
        assert r["eps_zx_trig_first"] == pytest.approx(np.interp(r["t_trig_first"], t, ts["eps_zx"]))
        assert r["nu_trig_first"] == pytest.approx(np.interp(r["t_trig_first"], t, ts["nu"]))
        assert r["eps_zx_trig_first"] < 0.5 * r["eps_zx_trig"], r
    r = failure.analyse_failure(record(t, np.ones(len(t)), np.full(len(t), 0.08)), rules=RULES)
    assert np.isnan(r["t_trig_first"]) and np.isnan(r["eps_zx_trig_first"]), r
