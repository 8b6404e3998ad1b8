"""postproc.checks: a check run against its baseline on the window both cover."""
import pytest

from postproc import checks, schema, synthetic


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    """The same synthetic dense bed twice: a short check (0.2 s, lattice velocity 3) and a
    longer baseline (0.4 s, lattice velocity 6), as in the compressibility check."""
    base = tmp_path_factory.mktemp("checks")
    runs = {}
    for name, t_end, c in (("check", 0.2, 3.0), ("baseline", 0.4, 6.0)):
        meta = synthetic.base_meta(nu_0=0.62, parameters={"lattice_velocity": c, "t_end": t_end, "threads": 1})
        synthetic.make_run(str(base / name), meta, t_end=t_end, dt=4e-3, seed=1, noise_v=1e-4)
        runs[name] = schema.load_run(str(base / name))
    return runs


def test_window_is_the_shorter_run(pair):
    tab = checks.compare(pair["check"], pair["baseline"], "compressibility").set_index("quantity")
    assert tab["T_s"].iloc[0] == pytest.approx(0.2, abs=1e-9)
    ts_b, _ = checks.run_summary.analyse(pair["baseline"])
    at_T = ts_b[ts_b.t <= 0.2 + 1e-9].iloc[-1]
    # the baseline is read at T, not at its own end (where it has sheared twice as long)
    assert tab.loc["eps_zx_T", "baseline_value"] == pytest.approx(at_T["eps_zx"])
    assert ts_b["eps_zx"].iloc[-1] > 1.5 * at_T["eps_zx"]
    # the same bed and history: both runs agree on their common window (noise 1e-4 m/s only)
    assert abs(tab.loc["eps_zx_T", "rel_diff"]) < 0.02
    assert tab.loc["dnu_T", "check_value"] == pytest.approx(tab.loc["dnu_T", "baseline_value"], rel=0.05)
    # only the numerical choice shows, not t_end or threads
    assert set(tab["differs"]) == {"lattice_velocity 3.0 vs 6.0"}


def test_window_numbers_signs():
    import pandas as pd
    ts = pd.DataFrame({"t": [0.0, 0.1, 0.2, 0.3], "vx_cm": [0.0, 2e-3, 1e-3, 9.0], "eps_zx": [0.0, 0.01, 0.02, 5.0],
                       "nu": [0.63, 0.629, 0.628, 0.5], "p_f0": [0.0, -19.0, -5.0, -99.0]})
    got = checks.window_numbers(ts, 0.2)
    assert got == {"vx_cm_max_m_s": 2e-3, "eps_zx_T": 0.02, "dnu_T": pytest.approx(-0.002), "p_f0_min_Pa": -19.0,
                   "t_p_f0_min_s": 0.1}


def test_bad_pairs_file(tmp_path, capsys):
    f = tmp_path / "pairs.yaml"
    f.write_text("check: a\n")
    assert checks.main([str(f), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "must be a list" in err[0]
    assert not (tmp_path / "out.csv").exists()
    f.write_text("- {check: nope, baseline: nope2, what: x}\n")
    assert checks.main([str(f), "--out", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out.csv").exists()


def test_a_parameter_added_later_reads_as_its_old_value():
    """A record made before pre_relax existed was relaxed (runident.ADDED_PARAMETERS): against
    a pre_relax false check the pair differs in False vs True, and not at all against true."""
    from postproc.checks import differing_parameters
    old = {"parameters": {"kn": 1e4}}
    assert differing_parameters({"parameters": {"kn": 1e4, "pre_relax": False}}, old) == {"pre_relax": (False, True)}
    assert differing_parameters({"parameters": {"kn": 1e4, "pre_relax": True}}, old) == {}
    assert differing_parameters({"parameters": {"kn": 1e4, "x": 1}}, old) == {"x": (1, None)}
