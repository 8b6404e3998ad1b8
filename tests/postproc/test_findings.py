"""The findings table (postproc.findings) and the per-run quantities it reads
(run_summary.contact_averages, run_summary.flow_state, model_constants' a_eq35): each
test is built so that the likely mistake (a window that includes the tilt transient or the
post-failure flow, a mean over runs that do not fail, a fit with the wrong nu*) changes the
answer."""
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from postproc import findings, model, run_summary
from postproc.model_constants import fit_constants


def fake_run(ts, info, contacts=None):
    """A run whose analysis is already cached (run_summary reads the cache first)."""
    return SimpleNamespace(extra={"_analysis": {"ts": ts, "info": info, "contacts": contacts}},
                           path="fake", contacts=None, grains=None, meta={})


def info(**kw):
    base = {"regime": "dense", "fails": 1.0, "t_transient": 0.02, "t_trig": 0.30, "t_creep_end": 0.30}
    return base | kw


def test_contact_averages_use_the_creep_window_not_the_transient_or_the_flow():
    t = np.round(np.arange(0.0, 0.6001, 0.01), 10)
    theta = np.where(t < 0.02, 80.0, np.where(t <= 0.30, 42.0 + 3.0 * (t - 0.02) / 0.28, 60.0))
    Z = np.where(t < 0.02, 6.0, np.where(t <= 0.30, 4.5, 3.0))
    df = pd.DataFrame({"t": t, "Z": Z, "a_c": 0.1 + t, "theta_c": theta, "theta_sigma": theta - 1.0,
                       "eps_zx": t})
    ts = pd.DataFrame({"t": t, "nu": 0.6, "eps_zx": t})
    out = run_summary.contact_averages(fake_run(ts, info(), df))
    assert out["theta_c0"] == pytest.approx(42.0)          # not 80 (the transient)
    assert out["theta_c_trig"] == pytest.approx(45.0)      # the last sample at or before t_trig
    assert out["Z_creep"] == pytest.approx(4.5)            # neither 6 (transient) nor 3 (flow)
    w = (t >= 0.02) & (t <= 0.30)
    assert out["theta_c_creep"] == pytest.approx(theta[w].mean())
    assert out["a_c0"] == pytest.approx(0.12)
    assert out["n_contact_creep"] == w.sum()
    # a loose bed has no creep averages, but its start state
    loose = run_summary.contact_averages(fake_run(ts, info(regime="loose", t_trig=np.nan), df))
    assert np.isnan(loose["Z_creep"]) and np.isnan(loose["theta_c_trig"]) and loose["theta_c0"] == pytest.approx(42.0)
    # no contacts: every number NaN
    none = run_summary.contact_averages(fake_run(ts, info(), None))
    assert np.isnan(none["Z_creep"]) and np.isnan(none["a_c0"])


def test_flow_state_reads_the_end_of_a_failing_record_only():
    t = np.round(np.arange(0.0, 0.5001, 0.001), 10)
    nu = np.where(t < 0.3, 0.60 - 0.02 * t / 0.3, 0.58)           # dilates, then flows at 0.58
    ts = pd.DataFrame({"t": t, "nu": nu})
    out = run_summary.flow_state(fake_run(ts, info()))
    assert out["nu_flow"] == pytest.approx(0.58)
    assert abs(out["nu_flow_drift"]) < 1e-12
    # still dilating in the window: the drift says it is not steady
    nu2 = np.where(t < 0.3, 0.60, 0.60 - 0.1 * (t - 0.3))
    d = run_summary.flow_state(fake_run(pd.DataFrame({"t": t, "nu": nu2}), info()))
    assert d["nu_flow_drift"] == pytest.approx(-0.1 * 0.025, rel=0.05)
    # too little record after the trigger, an arrested bed, an undecided one: no flow value
    assert np.isnan(run_summary.flow_state(fake_run(ts, info(t_trig=0.45)))["nu_flow"])
    assert np.isnan(run_summary.flow_state(fake_run(ts, info(fails=0.0)))["nu_flow"])
    assert np.isnan(run_summary.flow_state(fake_run(ts, info(fails=np.nan)))["nu_flow"])
    # a loose bed that fails at once: measured after the transient
    lo = run_summary.flow_state(fake_run(ts, info(regime="loose", t_trig=np.nan)))
    assert lo["nu_flow"] == pytest.approx(0.58)


def test_eq35_prefactor_is_fitted_with_the_eq13_nu_star():
    a, ns, e = 3.0, 0.58, 0.3
    nu0 = np.array([0.60, 0.61, 0.62, 0.63])
    tc = np.array([10.0, 20.0, 40.0, 80.0])
    tab = pd.DataFrame({"nu_0": nu0, "theta_deg": 26.0, "regime": "dense", "fails": 1.0,
                        "tan_psi_plus": 2.0 * (nu0 - ns), "R_mean": 1.1, "eps_zx_trig": e,
                        "t_trig": tc * model.t_trig_over_tc(nu0, a, ns, e), "t_c": tc})
    C = fit_constants(tab)
    assert C["nu_star"]["value"] == pytest.approx(ns, abs=1e-9)
    assert C["a"]["value"] == pytest.approx(2.0, rel=1e-9)        # Eq. 13's a differs from Eq. 35's here
    assert C["a_eq35"]["value"] == pytest.approx(a, rel=1e-9)
    assert C["a_eq35"]["n"] == 4
    # a failing 0.59 bed (below the paper's Fig. 17 range) far off Eq. 35 does not enter it
    off = pd.DataFrame([tab.iloc[0].to_dict() | {"nu_0": 0.59, "tan_psi_plus": 2.0 * (0.59 - ns), "t_trig": 100.0}])
    C3 = fit_constants(pd.concat([tab, off], ignore_index=True))
    assert C3["a_eq35"]["value"] == pytest.approx(a, rel=1e-9) and C3["a_eq35"]["n"] == 4
    # no t_c (no fluid): no prefactor, with the reason
    C2 = fit_constants(tab.assign(t_c=np.nan))
    assert C2["a_eq35"]["value"] is None and "t_c" in C2["a_eq35"]["note"]



def test_eq13_per_angle_fits_use_that_angle_only():
    """a_th<theta>, nu_star_th<theta>: each angle's dense runs alone (a fit over every angle,
    the likely mistake, gives the common slope); an angle with fewer than 3 beds gets none."""
    ns = 0.58
    rows = [{"nu_0": n, "theta_deg": th, "regime": "dense", "fails": 0.0, "tan_psi_plus": a * (n - ns)}
            for th, a in ((24.0, 2.0), (26.0, 4.0)) for n in (0.60, 0.62, 0.63)]
    rows += [{"nu_0": n, "theta_deg": 28.0, "regime": "dense", "fails": 0.0, "tan_psi_plus": v}
             for n, v in ((0.62, 0.12), (0.63, 0.15))]      # 2 beds: a line through them says little
    rows.append({"nu_0": 0.57, "theta_deg": 24.0, "regime": "loose", "fails": 1.0, "tan_psi_plus": -0.5})
    C = fit_constants(pd.DataFrame(rows).assign(R_mean=np.nan, eps_zx_trig=np.nan, t_trig=np.nan, t_c=np.nan))
    assert C["a_th24"]["value"] == pytest.approx(2.0, rel=1e-9) and C["a_th24"]["n"] == 3
    assert C["a_th26"]["value"] == pytest.approx(4.0, rel=1e-9)
    assert C["nu_star_th24"]["value"] == pytest.approx(ns, abs=1e-9) == C["nu_star_th26"]["value"]
    assert "a_th28" not in C and "nu_star_th28" not in C
    assert 2.3 < C["a"]["value"] < 3.7 and C["a"]["n"] == 8       # the common fit: neither
    rows = {r["key"]: r for r in findings.table([], C)}
    assert "24 deg alone: 2 ± " in rows["a"]["comment"] and "26 deg alone: 4 ± " in rows["a"]["comment"]
    assert "24 deg alone: 0.58 ± " in rows["nu_star"]["comment"] and "28 deg" not in rows["a"]["comment"]

def run(nu0, theta=26.0, regime="dense", fails=1.0, **kw):
    return {"nu_0": nu0, "theta_deg": theta, "regime": regime, "fails": fails, "t_trig": kw.pop("t_trig", 0.5)} | kw


def test_findings_table_means_over_failing_dense_runs_only_and_compares_with_the_paper():
    runs = [run(0.60, eps_zx_trig=0.2, nu_trig=0.59, R_mean=1.1, Z_creep=4.6, t_c=10.0),
            run(0.62, eps_zx_trig=0.4, nu_trig=0.60, R_mean=1.2, Z_creep=4.8, t_c=20.0),
            # arrested and loose runs: their strains must not enter the trigger means
            run(0.63, fails=0.0, t_trig=np.nan, eps_zx_trig=5.0, nu_trig=0.1, R_mean=1.3, Z_creep=5.0),
            run(0.56, regime="loose", t_trig=np.nan, eps_zx_trig=9.0, nu_trig=0.9, nu_flow=0.57, nu_flow_drift=1e-4),
            # a flow still contracting: not the steady nu*
            run(0.57, regime="loose", t_trig=np.nan, nu_flow=0.50, nu_flow_drift=5e-3),
            run(0.62, theta=28.0, eps_zx_trig=0.3, nu_trig=0.61, R_mean=1.4, Z_creep=4.7, t_c=30.0)]
    consts = {"nu_transition": {"value": 0.58, "err": 0.01, "n": 4}, "a": {"value": 2.0, "err": None, "n": 2},
              "nu_star": {"value": 0.58}, "eps_zx_trig_mean": {"value": 0.3}}
    paper = {"eps_zx_trig": {"finding": "eps", "value": 0.49},     # ours 0.3 +- 0.1: 1.9 sigma: agrees
             "nu_trig": {"finding": "nu_trig", "value": 0.65},     # ours 0.60 +- 0.01: 5 sigma
             "nu_transition": {"finding": "nu_c", "value": 0.585, "source": "Fig. X"},
             "t_fail_abs": {"finding": "t", "value": None, "text": "~0.28 s", "source": "text"}}
    rows = {r["key"]: r for r in findings.table(runs, consts, paper)}
    e = rows["eps_zx_trig"]
    assert e["ours_value"] == pytest.approx(0.3) and e["ours_err"] == pytest.approx(0.1) and e["n"] == 3
    assert e["verdict"] == "agrees"
    assert rows["nu_trig"]["ours_value"] == pytest.approx(0.60)
    assert rows["nu_trig"]["verdict"] == "differs (5.0 sigma)"
    assert rows["nu_transition"]["ours_value"] == 0.58 and rows["nu_transition"]["verdict"] == "agrees"
    assert "Fig. X" in rows["nu_transition"]["paper"]
    assert rows["Z_creep"]["n"] == 4 and rows["Z_creep"]["ours_value"] == pytest.approx(4.775)  # dense runs
    assert rows["nu_flow"]["ours_value"] == pytest.approx(0.57)
    assert "26 deg: 1.2 ± 0.1 (n = 3)" in rows["R_theta"]["ours"] and "28 deg: 1.4 (n = 1)" in rows["R_theta"]["ours"]
    assert rows["a"]["verdict"] == "no paper value" and rows["R_theta"]["verdict"] == "no paper value"
    assert rows["s"]["verdict"] == "no value of ours"
    assert rows["t_fail_abs"]["verdict"] == "see the comment"
    assert "inconsistent" in rows["t_fail_abs"]["comment"] or "not consistent" in rows["t_fail_abs"]["comment"]
    lines = findings.markdown(list(rows.values()))
    assert len(lines) == 2 + len(rows) and all(ln.count("|") == 6 for ln in lines)


def test_project_findings_hold_no_number_of_ours():
    # every paper value in postproc.paper.FINDINGS names where it is read from
    from postproc.paper import FINDINGS
    for k, p in FINDINGS.items():
        assert "finding" in p, k
        if p.get("value") is not None or p.get("text"):
            assert p.get("source"), f"{k}: a paper value needs its source"


def test_verdict():
    assert findings.verdict(1.0, 0.1, 1.15) == "agrees"
    assert findings.verdict(1.0, 0.1, 1.3) == "differs (3.0 sigma)"
    assert findings.verdict(1.0, np.nan, 1.3) == "no uncertainty"
    assert findings.verdict(np.nan, 0.1, 1.3) == "no value of ours"
    assert findings.verdict(1.0, 0.1, None) == "no paper value"


def test_theta_r_where_R_is_one_from_every_dense_run():
    """theta_r_R1_deg: the angle where <R> = 1 (Eq. 42 with b = 0). <R> built from Eq. 42 with
    s = 0.3, theta_r = 20 deg at 24, 26, 28 deg and three nu_0 gives 20 deg exactly, whatever
    the dry stop angle passed (17 deg: theta_r_deg is that one); the likely mistakes (the dry
    angle, or <R> = 1 read off a line of <R> in theta through the origin) do not."""
    s, thr = 0.3, 20.0
    rows = []
    for th in (24.0, 26.0, 28.0):
        R = model.R_theta(th, np.tan(np.deg2rad(thr)), s, thr, 0.0, 0.0, 0.6, 0.58)
        rows += [{"nu_0": n, "theta_deg": th, "regime": "dense", "fails": 0.0, "tan_psi_plus": 2.0 * (n - 0.58),
                  "R_mean": float(R), "eps_zx_trig": np.nan, "t_trig": np.nan, "t_c": np.nan} for n in (0.60, 0.61, 0.62)]
    C = fit_constants(pd.DataFrame(rows), theta_r_deg=[17.0])
    assert C["theta_r_R1_deg"]["value"] == pytest.approx(thr, abs=1e-6) and C["theta_r_R1_deg"]["n"] == 9
    assert C["theta_r_deg"]["value"] == pytest.approx(17.0)
    one = fit_constants(pd.DataFrame(rows[:3]))      # one angle: no such angle, with the reason
    assert one["theta_r_R1_deg"]["value"] is None and "2 angles" in one["theta_r_R1_deg"]["note"]


def test_I_top_is_Eq6_at_the_top_slice():
    """I_top: eps_dot_zx and m as I_mid, sigma_zz (Eq. 16) at the top slice's mean height
    z_top instead of H_s/2 (sqrt(12.5 / 2) = 2.5 times I_mid for z_top = H_s - 2 d); its creep
    maximum I_top_max is taken over the creep window only (not the flow after t_trig)."""
    from postproc import observables as ob, synthetic
    meta = synthetic.base_meta(nu_0=0.62)
    d, H = meta["d_mean"], meta["H_s"]
    t = np.round(np.arange(0.0, 0.5001, 0.001), 10)
    gd = np.where(t <= 0.30, 1e-2, 1.0)
    nu = np.full(len(t), 0.62)
    m = 2600.0 * np.pi / 6 * d ** 3
    sig = lambda z: model.sigma_zz_hydrostatic(z, nu, H, 26.0, 2600.0, 1000.0, 9.81)
    ts = pd.DataFrame({"t": t, "nu": nu, "eps_dot_zx": gd, "eps_dot_zz": -0.1 * gd, "z_top": H - 2 * d,
                       "I_mid": ob.inertial_number(gd, sig(0.5 * H), m, d)})
    top = run_summary.I_top_series(ts, meta)
    np.testing.assert_allclose(top, ob.inertial_number(gd, sig(H - 2 * d), m, d), rtol=1e-12)
    np.testing.assert_allclose(top / ts["I_mid"], 2.5, rtol=1e-12)
    run = SimpleNamespace(extra={"_analysis": {"ts": ts, "info": info()}}, meta=meta, nu_0=0.62)
    c = run_summary.creep_averages(run)
    assert c["I_top_max"] == pytest.approx(2.5 * c["I_max"]) and c["I_max"] == pytest.approx(ts["I_mid"][t <= 0.3].max())


def test_every_paper_finding_has_a_value_or_text_and_its_location():
    """postproc.paper.FINDINGS: every row carries the paper's value or text and where in the
    paper it is stated (a section, figure or equation); the report's table built with it
    has a paper column for every row, the top-layer I as ours (mid-height beside it), and
    the dense beds' outcome counted against the paper's 'every dense bed fails'."""
    import re
    from postproc.paper import FINDINGS
    for k, p in FINDINGS.items():
        assert p.get("value") is not None or p.get("text"), k
        assert re.search(r"(Sec\.|Fig\.|Eq\.|Eqs\.|Secs\.|Figs\.)", p.get("source", "")), k
    runs = [run(0.60, eps_zx_trig=1.0, eps_zx_trig_first=0.2, I_max=0.001, I_top_max=0.0025),
            run(0.61, fails=0.0, t_trig=np.nan, eps_zx_trig_first=0.1, I_max=0.002, I_top_max=0.005),
            run(0.59, eps_zx_trig=1.0, I_max=0.01, I_top_max=0.03)]
    rows = {r["key"]: r for r in findings.table(runs[:2], {})}
    assert set(FINDINGS) <= set(rows), set(FINDINGS) - set(rows)
    assert all("not in the project's sources" not in r["paper"] and r["paper"] != "–" for r in rows.values())
    assert rows["I_max"]["ours_value"] == pytest.approx(0.005)
    assert "top layer 0.005" in rows["I_max"]["ours"] and "mid-height 0.002" in rows["I_max"]["ours"]
    assert rows["outcome_dense"]["ours"].startswith("1 fail, 1 stop, 0 undecided of 2")
    assert rows["outcome_dense"]["verdict"].startswith("differs")
    assert rows["eps_zx_trig_first"]["ours_value"] == pytest.approx(0.15) and rows["eps_zx_trig_first"]["n"] == 2
    assert rows["eps_zx_trig"]["ours_value"] == pytest.approx(1.0) and rows["eps_zx_trig"]["n"] == 1
    # 0.59 is not a dense bed of the paper's (nu_0 >= 0.60): not counted in the outcome
    assert next(r for r in findings.table(runs, {}) if r["key"] == "outcome_dense")["n"] == 2
