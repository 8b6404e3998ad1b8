import os

import numpy as np
import pandas as pd
import pytest

from postproc import schema, synthetic
from postproc.figures import fig02, fig05, fig06, fig13

NU0 = [0.57, 0.59, 0.60, 0.61, 0.62, 0.63]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("runs")
    out = []
    for k, nu0 in enumerate(NU0):
        folder = base / f"nu0{nu0:.2f}_th26"
        meta = synthetic.base_meta(nu_0=nu0, theta_deg=26.0)
        synthetic.make_run(str(folder), meta, t_end=0.6, dt=4e-3, seed=k, noise_v=1e-4)
        out.append(schema.load_run(str(folder)))
    return out


def _check_files(paths):
    for ext in ("pdf", "png", "csv"):
        assert os.path.getsize(paths[ext]) > 500, paths[ext]
    with open(paths["png"], "rb") as fh:
        assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    with open(paths["pdf"], "rb") as fh:
        assert fh.read(4) == b"%PDF"
    return pd.read_csv(paths["csv"])


def test_fig02(tmp_path):
    prep = synthetic.make_prep_history()
    tab = _check_files(fig02.make(prep, str(tmp_path / "fig02")))
    np.testing.assert_allclose(tab["y"], prep["nu"])
    np.testing.assert_allclose(tab["x"], prep["n_removed"])


def test_fig05(runs, tmp_path):
    tab = _check_files(fig05.make(runs, str(tmp_path / "fig05")))
    assert set(tab["panel"]) == {"a", "b"}
    assert tab["series"].nunique() == len(NU0)
    # panel b starts at each bed's nu_0 (the beds are built at nu_0)
    for nu0 in NU0:
        b = tab[(tab.panel == "b") & (tab.series == f"nu0={nu0:.3f}")]
        assert b["y"].iloc[0] == pytest.approx(nu0, rel=3e-3)


def test_fig06_trigger_marked(runs, tmp_path):
    tab = _check_files(fig06.make(runs, str(tmp_path / "fig06")))
    trig = tab[tab.series.str.endswith(":trigger")]
    # dense synthetic beds trigger at t_trig0 (nu0 - 0.585)/0.03 (creep_history)
    # tan psi+ = 2 (nu0 - 0.585) is 3x the regime's noise threshold (0.01) from nu_0 = 0.60 on;
    # the 0.59 bed (tan psi+ 0.01, a 58 ms creep) is at the threshold and may go either way
    dense = [n for n in NU0 if n >= 0.60]
    assert set(dense) <= {float(s.split("=")[1].split(":")[0]) for s in trig.series}
    assert "nu0=0.570:trigger" not in set(trig.series)
    for nu0 in dense:
        tt = trig[trig.series == f"nu0={nu0:.3f}:trigger"]["x"].iloc[0]
        assert tt == pytest.approx(0.35 * (nu0 - 0.585) / 0.03, abs=0.02)
        pa = tab[(tab.panel == "a") & (tab.series == f"nu0={nu0:.3f}") & (tab.x < tt - 0.01)]
        assert len(pa) > 5 and (pa["y"] <= 1e-9).all()   # suction while the bed dilates


def test_fig06_rest_not_drawn():
    """tan psi where the bed is at rest is the ratio of two noises: not drawn; a bed that
    slides back (eps_dot_zx < 0) is moving and stays."""
    ts = pd.DataFrame({"eps_dot_zx": [1e-8, 0.5, 2e-5, -0.5, 1e-3]})
    tan_psi = [-10.0, 0.1, -50.0, 0.2, 0.05]
    got = fig06.moving(ts, tan_psi, 1e-3)
    np.testing.assert_array_equal(got, [np.nan, 0.1, np.nan, 0.2, 0.05])


def test_fig13_fit(runs, tmp_path):
    res = fig13.make(runs, str(tmp_path / "fig13"))
    tab = _check_files(res)
    fit = res["fit"]
    # creep_history imposes tan psi+ = 2 (nu0 - 0.585)
    assert abs(fit["a"] - 2.0) < max(3 * fit["a_err"], 0.1)
    assert abs(fit["nu_star"] - 0.585) < max(3 * fit["nu_star_err"], 0.003)
    assert tab[tab.series == "theta=26"]["fitted"].sum() >= 4
    assert not tab[(tab.series == "theta=26") & np.isclose(tab.x, 0.57)]["fitted"].any()   # loose


def test_fig04_maps(runs, tmp_path):
    from postproc.figures import fig04
    tab = _check_files(fig04.make(runs[0], runs[-1], str(tmp_path / "fig04")))
    assert set(tab["quantity"]) == {"vx", "p_f", "h_surface", "t_trig", "t_fail"}
    assert tab["series"].nunique() == 2
    # p_f on the fluid layers up to the top of the fluid, above the bed (H_s = 25 d)
    pf = tab[tab.quantity == "p_f"]
    assert pf["z"].max() > runs[-1].meta["H_s"] + 5 * runs[-1].d
    # the dense bed's trigger line is drawn, the loose bed has none
    tt = tab[tab.quantity == "t_trig"].set_index("series")["t"]
    assert np.isfinite(tt["nu0=0.630"]) and np.isnan(tt["nu0=0.570"])


def test_fig09_fig15_fig16(runs, tmp_path):
    from postproc.figures import fig09, fig15_16
    tab = _check_files(fig09.make(runs, str(tmp_path / "fig09")))
    assert tab.series.str.endswith(":failure").sum() >= 4          # the dense beds 0.60 .. 0.63 fail
    t15 = _check_files(fig15_16.make15(runs, str(tmp_path / "fig15")))
    t16 = _check_files(fig15_16.make16(runs, str(tmp_path / "fig16")))
    d = t15[t15.series != "model"]
    assert (d["t_c_s"] > 0).all() and (d["R_mean"] > 1).all()   # dilating beds: suction
    np.testing.assert_allclose(t15[t15.series == "model"]["y"], 1 - t15[t15.series == "model"]["x"])
    np.testing.assert_allclose(t16[t16.series == "model"]["y"], -t16[t16.series == "model"]["x"])


def test_fig18_fig19(runs, tmp_path):
    from postproc.figures import fig18_19
    t18 = _check_files(fig18_19.make18(runs[-1:], str(tmp_path / "fig18")))
    t19 = _check_files(fig18_19.make19(runs[-1:], str(tmp_path / "fig19")))
    assert set(t18.y_name) == {"Z", "a_c"} and set(t19.y_name) == {"theta_c", "theta_sigma"}
    # synthetic normals: aligned fraction 0.15 -> 0.35 at 90 -> 60 deg
    th = t19[t19.y_name == "theta_c"]["y"].to_numpy()
    assert abs(th[0] - 90) < 10 and abs(th[-1] - 60) < 10
    ac = t18[t18.y_name == "a_c"]["y"].to_numpy()
    assert ac[-1] > ac[0]


# ---------------------------------------------------------------- theta x nu_0 grid
# synthetic.make_grid: dense beds creep at the shear rate that makes <R> follow Eq. 42
# with synthetic.EQ42_TRUTH (s = 0.5, theta_r = 20 deg, mu*(theta_r) = tan 20, ab = 0.5,
# nu* = 0.585); tan psi(t) peaks at a (nu_0 - nu*) at 30 ms, a = 2 (creep_history).
THETAS = [24.0, 26.0, 28.0]
GRID_NU0 = [0.57, 0.60, 0.615, 0.63]
TRUTH = synthetic.EQ42_TRUTH


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    base = tmp_path_factory.mktemp("grid")
    synthetic.make_grid(str(base), THETAS, GRID_NU0)
    out = {}
    for th in THETAS:
        for nu0 in GRID_NU0:
            out[(nu0, th)] = schema.load_run(str(base / f"nu0{nu0:.3f}_th{th:g}"))
    return out


def _truth_history(nu0, th, t):
    """(gamma_dot, eps_dot_zz, tan_psi, t_trig) imposed on the grid run (nu0, th)."""
    meta = synthetic.base_meta(nu_0=nu0, theta_deg=th, eta=0.0025)    # make_grid's viscosity
    g = synthetic.gdot_for_R(meta, synthetic.R_truth(th, nu0), 0.6, 4e-3)
    return synthetic.creep_history(np.asarray(t, float), nu0, gdot_creep=g)


def _tt(nu0):
    return 0.35 * (nu0 - 0.585) / 0.03


def test_gdot_for_R_imposes_R():
    meta = synthetic.base_meta(nu_0=0.61, theta_deg=26.0)
    g = synthetic.gdot_for_R(meta, 1.08)
    assert synthetic.creep_R_mean(meta, g) == pytest.approx(1.08, abs=1e-9)
    with pytest.raises(ValueError, match="R_target"):
        synthetic.gdot_for_R(meta, 0.9)


def test_fig07_theta_series(grid, tmp_path):
    from postproc.figures import fig07
    runs = [grid[(0.63, th)] for th in THETAS]
    tab = _check_files(fig07.make(runs, str(tmp_path / "fig07")))
    assert set(tab.panel) == {"a", "b", "c"}
    for th in THETAS:
        trig = tab[tab.series == f"theta={th:g}:trigger"]["x"].iloc[0]
        assert trig == pytest.approx(_tt(0.63), abs=0.02)
        c = tab[(tab.panel == "c") & (tab.series == f"theta={th:g}") & (tab.x > 0.02) & (tab.x < trig - 0.02)]
        assert len(c) > 20 and (c["y"] < 0).all()           # suction during the creep
    # steeper slope -> faster creep (Eq. 42 imposes a larger <R>) -> more dilation at t_trig
    nu_end = [tab[(tab.panel == "b") & (tab.series == f"theta={th:g}") & (tab.x <= 0.5)]["y"].iloc[-1]
              - tab[(tab.panel == "b") & (tab.series == f"theta={th:g}")]["y"].iloc[0] for th in THETAS]
    assert nu_end[0] > nu_end[1] > nu_end[2]


def test_fig08_trigger_table_and_model_lines(grid, tmp_path):
    from postproc.figures import fig08
    tab = _check_files(fig08.make(list(grid.values()), str(tmp_path / "fig08")))
    for th in THETAS:
        a = tab[(tab.panel == "a") & (tab.series == f"theta={th:g}")]
        assert len(a) == 3                                   # the dense beds 0.60..0.63
        for nu0, tt in zip(a["x"], a["y"]):
            assert tt == pytest.approx(_tt(nu0), abs=0.02)
            # nu_trig/nu(0) = exp(int_0^t_trig eps_dot_zz dt) of the imposed motion
            t = np.linspace(0, tt, 2001)
            _, ezz, _, _ = _truth_history(nu0, th, t)
            want = np.exp(np.trapezoid(ezz, t))
            got = tab[(tab.panel == "b") & (tab.series == f"theta={th:g}") & np.isclose(tab.x, nu0)]["y"]
            # nu(t) follows the bed surface by the top slice's mean displacement (observables.
            # global_packing_fraction), whose grains sit ~2 d below H_s: the dilation is seen
            # ~8 % (2 d / H_s) short of the affine one -> tolerance 10 % of the dilation
            assert got.iloc[0] == pytest.approx(want, abs=max(2e-4, 0.1 * (1 - want)))
        m = tab[(tab.panel == "a") & (tab.series == f"theta={th:g}:Eq36")]
        K, ns = m["K_s"].iloc[0], m["nu_star"].iloc[0]
        x = m["x"].iloc[30]
        assert m["y"].iloc[30] == pytest.approx(K * x ** 2 * (x - ns) / (1 - x) ** 3, rel=1e-12)
        b = tab[(tab.panel == "b") & (tab.series == f"theta={th:g}:Eq37")]
        x, a_, e = b["x"].iloc[30], b["a"].iloc[0], b["eps_zx_trig_mean"].iloc[0]
        assert b["y"].iloc[30] == pytest.approx(1 - a_ * (x - ns) * e, rel=1e-12)
        assert abs(ns - 0.585) < 0.005
    # the dotted line is 1 minus Fig. 17's dotted one (Eq. 35 with the fitted prefactor), not Eq. 13's a
    from postproc.figures import fig17
    t17 = pd.read_csv(fig17.make(list(grid.values()), str(tmp_path / "fig17"))["csv"])
    f17, f08 = t17[t17.series == "Eq35_fit"], tab[tab.series == "Eq37_fit"]
    assert len(f08) == 60 and f08["a"].iloc[0] == pytest.approx(f17["a"].iloc[0], rel=1e-12)
    assert f08["a"].iloc[0] != pytest.approx(tab[tab.series.str.endswith(":Eq37")]["a"].iloc[0], rel=1e-3)
    x = f08["x"].iloc[30]
    assert f08["y"].iloc[30] == pytest.approx(1 - np.interp(x, f17["x"], f17["y"]), abs=1e-6)


def test_fig10_heights(grid, tmp_path):
    from postproc import model
    from postproc.figures import fig10
    run = grid[(0.63, 26.0)]
    tab = _check_files(fig10.make([run], str(tmp_path / "fig10")))
    assert tab.series.nunique() == 6
    m = run.meta
    t0 = 0.25                                                # mid-creep
    gd, ezz, _, _ = _truth_history(0.63, 26.0, [t0])
    for z in sorted(set(tab.z_m))[1:-1]:                     # interior slices (whole slab in the bed)
        a = tab[(tab.panel == "a") & np.isclose(tab.z_m, z)]
        vx = np.interp(t0, a["x"], a["y"])
        assert vx == pytest.approx(gd[0] * z, rel=0.03)      # affine v_x = gamma_dot z
        b = tab[(tab.panel == "b") & np.isclose(tab.z_m, z)]
        pf = np.interp(t0, b["x"], b["y"])
        want = model.pf_profile(z, m["nu_0"], m["H_s"], ezz[0], m["d_mean"], m["eta"])
        assert pf == pytest.approx(want, rel=0.05)           # Eq. 23 imposed (slab average, ~1 %)


def test_fig11_fig12_creep_profiles(grid, tmp_path):
    from postproc.figures import fig11_12
    runs = [grid[(0.63, th)] for th in THETAS] + [grid[(0.57, 26.0)]]   # loose: no creep, skipped
    t11 = _check_files(fig11_12.make11(runs, str(tmp_path / "fig11")))
    t12 = _check_files(fig11_12.make12(runs, str(tmp_path / "fig12")))
    assert set(t11.series) == {f"theta={th:g}" for th in THETAS}
    d = runs[0].d
    for th in THETAS:
        gd, _, _, _ = _truth_history(0.63, th, [0.1])
        a = t11[(t11.panel == "a") & (t11.series == f"theta={th:g}") & (t11.x > 5 * d) & (t11.x < 20 * d)]
        np.testing.assert_allclose(a["y"], gd[0] * a["x"], rtol=0.1)   # creep <v_x> = gamma_dot z (+ post-trigger samples)
        # <tan psi> = mean over the creep window [t0, t_trig] (t0 = 0.02 s, the tilt transient) of
        # creep_history's a (nu0 - nu*) sin(pi t / (2 t_pk)) to t_pk = 0.03 s, then
        # a (nu0 - nu*) cos(pi (t - t_pk) / (2 (t_trig - t_pk))):
        # a (nu0 - nu*) 2 (t_pk cos(pi t0 / (2 t_pk)) + t_trig - t_pk) / (pi (t_trig - t0))
        bed = t12[t12.series == f"theta={th:g}:bed"]["y"].iloc[0]
        tt, t0, tpk = _tt(0.63), 0.02, 0.03
        want = 2.0 * (0.63 - 0.585) * 2 * (tpk * np.cos(np.pi * t0 / (2 * tpk)) + tt - tpk) / (np.pi * (tt - t0))
        assert bed == pytest.approx(want, rel=0.05)
        # Eq. 23 line equals the hand-computed formula at one height
        m = t12[t12.series == f"theta={th:g}:Eq23"]
        r = m.iloc[20]
        want = (150 * r.eta_Pa_s * r.nu_creep ** 2 * (r.H_s_m ** 2 - r.x ** 2) * r.eps_dot_zz_creep_1_s
                / (2 * r.d_m ** 2 * (1 - r.nu_creep) ** 3))
        assert r.y == pytest.approx(want, rel=1e-12)
        # and the creep-averaged measured pressure follows it within 15 % of p_f(0): the line
        # takes the measured creep-mean eps_dot_zz, which the top slice (grains ~2 d below
        # H_s) sees ~8 % short of the imposed one (test_fig08_trigger_table_and_model_lines), and the
        # creep window starts on the 10 ms rise of tan psi sampled every 4 ms (a few % more);
        # the pressure imposed is the exact Eq. 23 (measured / line = 1.10-1.14 at every height)
        data = t12[(t12.panel == "a") & (t12.series == f"theta={th:g}")]
        model_at = np.interp(data["x"], m["x"], m["y"])
        assert np.max(np.abs(data["y"] - model_at)) < 0.15 * abs(m["y"].iloc[0])
        assert m["y"].iloc[0] < 0


def test_fig11_without_creep_is_an_error(grid, tmp_path):
    from postproc.figures import fig11_12
    with pytest.raises(ValueError, match="dense creep regime"):
        fig11_12.make11([grid[(0.57, 26.0)]], str(tmp_path / "fig11"))


def test_fig14_eq28(grid, tmp_path):
    from postproc.figures import fig14
    tab = _check_files(fig14.make(list(grid.values()), str(tmp_path / "fig14")))
    for th in THETAS:
        dat = tab[tab.series == f"theta={th:g}"]
        assert len(dat) == 3
        want = [np.tan(np.deg2rad(th)) / synthetic.R_truth(th, nu) for nu in dat["x"]]
        np.testing.assert_allclose(dat["y"], want, rtol=0.01)   # <R> measured as imposed
        f = tab[tab.series == f"theta={th:g}:Eq28"].iloc[0]
        mu_true = TRUTH["mu_star_r"] + TRUTH["s"] * (np.tan(np.deg2rad(th)) - np.tan(np.deg2rad(20)))
        assert abs(f.mu_star - mu_true) < 0.01
        assert abs(f.ab - TRUTH["ab"]) < 0.15


def test_fig17_eq35(grid, tmp_path):
    from postproc.figures import fig17
    tab = _check_files(fig17.make(list(grid.values()), str(tmp_path / "fig17")))
    d = tab[tab.series.str.startswith("theta=")]
    assert len(d) == 9 and (d["y"] > 0).all()
    np.testing.assert_allclose(d["y"], d["t_trig_s"] / d["t_c_s"], rtol=1e-12)
    m = tab[tab.series == "Eq35"]
    r = m.iloc[10]
    assert r.y == pytest.approx(r.a * (r.x - r.nu_star) * r.eps_zx_trig_mean, rel=1e-12)
    # synthetic creep: t_c = 1/<|eps_dot_zz|> over the creep window [t0, t_trig] (Eqs. 23, 26, 30
    # consistent), so t_trig/t_c = <tan psi> gamma_dot t_trig with <tan psi> the window mean of
    # a (nu_0 - nu*) sin(pi t / t_trig): (1 + cos(pi t0 / t_trig)) t_trig / (pi (t_trig - t0)) of it
    tt, t0 = d["t_trig_s"], 0.02
    pred = 2.0 * (d["x"] - 0.585) * d["eps_zx_trig"] * (1 + np.cos(np.pi * t0 / tt)) * tt / (np.pi * (tt - t0))
    np.testing.assert_allclose(d["y"], pred, rtol=0.15)


def test_fig20_theta_series(grid, tmp_path):
    from postproc.figures import fig20
    tab = _check_files(fig20.make([grid[(0.63, th)] for th in THETAS], str(tmp_path / "fig20")))
    for th in THETAS:
        a = tab[tab.series == f"theta={th:g}"]["y"].to_numpy()
        assert len(a) > 30 and a[-1] > a[0] + 0.2            # synthetic: anisotropy grows
        # a_c0: the first contact sample after the tilt transient (20 ms: the sample at 20 ms)
        a0 = tab[tab.series == f"theta={th:g}:a_c0"]["y"].iloc[0]
        assert a0 == pytest.approx(a[2])
    assert tab.series.str.endswith(":failure").sum() == 3
    b = tab[tab.series == "a_c0"]
    np.testing.assert_allclose(b["x"], np.tan(np.deg2rad(THETAS)))
    f = tab[tab.series == "Eq40_fit"]
    np.testing.assert_allclose(f["y"], f["k1"] * f["x"] + f["k0"], rtol=1e-12)


def test_fig21_recovers_s_and_theta_r(grid, tmp_path):
    from postproc.figures import fig21
    res = fig21.make(list(grid.values()), str(tmp_path / "fig21"))
    tab = _check_files(res)
    c = res["constants"]
    assert abs(c["s"] - TRUTH["s"]) < max(3 * c["s_err"], 0.05)
    assert abs(c["theta_r_deg"] - TRUTH["theta_r_deg"]) < max(3 * c["theta_r_deg_err"], 1.0)
    assert c["s_err"] < 0.2 and c["theta_r_deg_err"] < 2.0
    r = tab[tab.series == "nu0=0.615:Eq42"].iloc[40]
    T, Tr = r.x, np.tan(np.deg2rad(r.theta_r_deg))
    want = T / (r.mu_star_r + r.s * (T - Tr) + r.ab * (0.615 - r.nu_star))
    assert r.y == pytest.approx(want, rel=1e-10)
    assert r.mu_star_r == pytest.approx(Tr, rel=1e-12)       # repose condition mu*(theta_r) = tan theta_r
    # the linear approximation is tan theta / tan theta_r: 1 at theta_r, not a tangent of Eq. 42
    lin = tab[tab.series == "linear"]
    np.testing.assert_allclose(lin["y"], lin["x"] / Tr, rtol=1e-12)
    # theta_r from a tilting test given: only s fitted, mu*(theta_r) = tan theta_r fixed
    res2 = fig21.make(list(grid.values()), str(tmp_path / "fig21b"), theta_r_deg=20.0)
    c2 = res2["constants"]
    assert c2["theta_r_deg"] == 20.0 and c2["theta_r_measured"]
    assert abs(c2["s"] - TRUTH["s"]) < 0.05
    assert c2["mu_star_r"] == pytest.approx(np.tan(np.deg2rad(20.0)), rel=1e-12)


def test_fig03_snapshot(runs, tmp_path):
    from postproc.figures import fig03
    run = runs[-1]                                           # nu0 = 0.63, dense
    tab = _check_files(fig03.make([run], str(tmp_path / "fig03"), max_contacts=400))
    t0 = tab["t"].iloc[0]
    assert (tab["t"] == t0).all()
    # default time: strongest base suction of the creep; creep_history's tan psi (x a constant
    # shear rate) peaks at t_pk = 0.03 s (contacts sampled every 10 ms)
    assert t0 == pytest.approx(0.03, abs=0.01)
    tg = np.unique(run.grains["t"])
    g = run.grains[run.grains["t"] == tg[np.argmin(np.abs(tg - t0))]]
    gr = tab[tab.kind.isin(["grain", "base_grain"])]
    assert len(gr) == len(g) and (tab.kind == "base_grain").sum() == int(g["fixed"].sum())
    np.testing.assert_allclose(np.sort(gr["value"]), np.sort(np.sqrt(g.vx ** 2 + g.vy ** 2 + g.vz ** 2)))
    assert (gr["x"] >= 0).all() and (gr["x"] < run.meta["L_x"]).all()   # wrapped into the cell
    ct = tab[tab.kind == "contact"]
    c = run.contacts[np.isclose(run.contacts["t"], t0)]
    assert len(ct) == 400 and ct["value"].min() >= np.sort(c["fn"])[-400]   # the strongest ones
    seg = np.sqrt((ct.x2 - ct.x) ** 2 + (ct.y2 - ct.y) ** 2 + (ct.z2 - ct.z) ** 2)
    np.testing.assert_allclose(seg, run.d, rtol=1e-9)        # |l| = d in the synthetic contacts
    pf = tab[tab.kind == "p_f"]
    tf = np.unique(run.fluid["t"])
    f = run.fluid[run.fluid["t"] == tf[np.argmin(np.abs(tf - t0))]]
    np.testing.assert_allclose(pf["value"].to_numpy(), f["p_f"].to_numpy())
    assert pf["value"].min() < 0


def test_figS3_validation_sheet(tmp_path):
    """LBM validation numbers (postproc.validation_data, same setups and references as
    tests/lbm) with the acceptance levels of those tests, and the sheet made from them.
    Needs the lbmcore module (built by make build; containers/run puts it on PYTHONPATH)."""
    pytest.importorskip("lbmcore", reason="lbmcore not built (make build)")
    from postproc import validation_data
    from postproc.figures import figS3
    df = validation_data.collect(drag_cases=((4, 14),), log=lambda *a: None)
    E = df[df.case == "poiseuille_error"]
    bgk = E[E.series.str.startswith("BGK")]
    assert abs(figS3.order(bgk["x"], bgk["y"]) - 2.0) < 0.15 and (bgk["y"] > 1e-3).all()
    assert (E[E.series.str.startswith("TRT")]["y"] < 1e-11).all()      # TRT: exact parabola
    T = df[df.case == "tgv_error"]
    assert (T["y"] < 0.01).all()                                        # target: 1 %
    for _, g in T.groupby("series"):
        assert abs(figS3.order(g["x"], g["y"]) - 2.0) < 0.3
    D = df[df.case == "sphere_drag"]
    assert len(D) == 2 and (np.abs(D["rel_error"]) < 0.05).all()       # measured +-3 % at a/dx = 4
    np.testing.assert_allclose(D["ref"], D["y"] / (1 + D["rel_error"]), rtol=1e-12)
    tab = _check_files(figS3.make(df, str(tmp_path / "figS3")))
    assert set(tab["case"]) == {"poiseuille_profile", "poiseuille_error", "tgv_error", "sphere_drag"}


def test_figs_08_17_plot_the_paper_range_and_mark_0_59(tmp_path, monkeypatch):
    """Figs. 8 and 17 over nu_0 >= 0.60 as the paper plots them: a failing 0.59 bed is marked
    (series ':below_range') and left out of the fits (Eq. 35's prefactor, Eq. 36's K, the
    mean failure strain), which a 0.59 point far off Eq. 35 (10x) would otherwise move."""
    from postproc.figures import fig08, fig17
    from postproc import model
    a, ns, e, tc = 3.0, 0.585, 0.3, 10.0
    nu0 = np.array([0.59, 0.60, 0.61, 0.62, 0.63])
    tt = tc * model.t_trig_over_tc(nu0, a, ns, e) * np.where(nu0 < 0.595, 10.0, 1.0)
    tab = pd.DataFrame({"nu_0": nu0, "theta_deg": 26.0, "regime": "dense", "fails": 1.0,
                        "tan_psi_plus": 2.0 * (nu0 - ns), "t_trig": tt, "nu_trig": nu0 - 0.01,
                        "eps_zx_trig": np.where(nu0 < 0.595, 3.0, e), "t_fail": np.nan, "nu_fail": np.nan,
                        "eps_zx_fail": np.nan, "R_mean": 1.1, "t_c": tc, "nu_start": nu0})
    for mod in (fig08, fig17):
        monkeypatch.setattr(mod, "run_table", lambda runs: tab)
    t17 = _check_files(fig17.make([], str(tmp_path / "fig17")))
    assert list(t17[t17.series == "theta=26"]["x"]) == [0.60, 0.61, 0.62, 0.63]
    assert list(t17[t17.series == "theta=26:below_range"]["x"]) == [0.59]
    fit = t17[t17.series == "Eq35_fit"]
    assert fit["a"].iloc[0] == pytest.approx(a, rel=1e-9) and fit["eps_zx_trig_mean"].iloc[0] == pytest.approx(e)
    assert fit["x"].min() == pytest.approx(0.585)          # the line reaches the marked point
    t08 = _check_files(fig08.make([], str(tmp_path / "fig08")))
    assert list(t08[(t08.panel == "a") & (t08.series == "theta=26:below_range")]["x"]) == [0.59]
    assert t08[t08.series == "theta=26:Eq37"]["eps_zx_trig_mean"].iloc[0] == pytest.approx(e)
    assert t08[t08.series == "Eq37_fit"]["a"].iloc[0] == pytest.approx(a, rel=1e-9)
    K = t08[t08.series == "theta=26:Eq36"]["K_s"].iloc[0]
    ok = nu0 >= 0.595
    from postproc import fits
    assert K == pytest.approx(fits.fit_trigger_scaling(nu0[ok], tt[ok], t08[t08.series == "theta=26:Eq36"]["nu_star"].iloc[0])["K"])
