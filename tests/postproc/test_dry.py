"""postproc.dry: the verdict of a dry control (avalanches / stands / undecided) and its table
beside the immersed record. The cases are the mistakes a verdict can make: a slip that
decays after the tilt is not an avalanche, a slow but accelerating bed is, the sign of v_x
does not matter, a record shorter than MIN_HOLD_S says nothing, and an immersed run is
not a dry control."""
import json
import math

import numpy as np
import pandas as pd
import pytest

from postproc import dry

G, D = 9.81, 6.9e-4
V_FLOW = 0.01 * math.sqrt(G * D)


def write_record(folder, t, vx, fluid="none", nu_0=0.62, theta=26.0, drag=0.0, base="grains"):
    folder.mkdir(parents=True)
    run = {"nu_0": nu_0, "theta_deg": theta, "d_mean": D, "wall_per_simulated_s": 400.0,
           "parameters": {"fluid": fluid, "kn": 1e4, "gamma_n": 0.057, "mu_s": 0.4, "g": G, "dry_drag": drag,
                          "base": base},
           "derived": {"dry_drag_nu": 0.0378 * drag} if drag else {},
           "versions": {"git_commit": "abc"}}
    (folder / "run.json").write_text(json.dumps(run))
    pd.DataFrame({"t": t, "vx_cm": vx, "eps_zx": np.cumsum(np.abs(vx)) * 1e-3, "nu": 0.62 - 0 * t}).to_csv(
        folder / "timeseries.csv", index=False)
    return str(folder)


T = np.linspace(0, 0.6, 301)


@pytest.mark.parametrize("vx, want", [
    (0.05 * V_FLOW + 30 * V_FLOW * T * np.exp(-T / 0.02), "stands"),     # a slip of the tilt that decays
    (2 * V_FLOW * (1 + T / 0.3), "avalanches"),                            # slow, accelerating
    (-2 * V_FLOW * (1 + T / 0.3), "avalanches"),                           # the sign does not matter
    (3 * V_FLOW * np.exp(-T / 0.4), "stands"),                             # above v_flow but slowing down
    (0.5 * V_FLOW * np.ones_like(T), "stands"),                            # steady creep below v_flow
])
def test_verdict(vx, want):
    assert dry.verdict(T, vx, G, D) == want


def test_short_record_is_undecided():
    t = np.linspace(0, 0.2, 101)
    assert dry.verdict(t, 5 * V_FLOW * (1 + t), G, D) == "undecided"
    # a hold of exactly MIN_HOLD_S whose clock summed dt (0.39999999999...) decides
    t = np.linspace(0, dry.MIN_HOLD_S - 1e-12, 201)
    assert dry.verdict(t, 5 * V_FLOW * (1 + t), G, D) == "avalanches"
    assert dry.verdict(t[:-2], 5 * V_FLOW * (1 + t[:-2]), G, D) == "undecided"


def test_table_with_immersed_and_dry_angles(tmp_path):
    a = write_record(tmp_path / "dry" / "nu0.62_th24_dry_kn1e4", T, 0.1 * V_FLOW * np.ones_like(T), theta=24.0)
    b = write_record(tmp_path / "dry" / "nu0.62_th26_dry_kn1e4", T, 2 * V_FLOW * (1 + T), theta=26.0)
    imm = tmp_path / "grid" / "nu0.62_th26_eta0.0025_c6"
    imm.mkdir(parents=True)
    (imm / "summary.json").write_text(json.dumps({"fails": False}))
    pd.DataFrame({"t": T, "vx_cm": 1e-9 + 0 * T, "eps_zx": 0 * T, "p_f0": 0 * T}).to_csv(imm / "timeseries.csv",
                                                                                      index=False)
    df = dry.table([a, b], str(tmp_path / "grid"), "eta0.0025_c6")
    assert list(df.verdict) == ["stands", "avalanches"]
    assert pd.isna(df.immersed_record.iloc[0]) and df.immersed_outcome.iloc[1] == "arrests"
    ang = dry.dry_angles(df)
    assert ang.stands_up_to_deg.iloc[0] == 24 and ang.avalanches_from_deg.iloc[0] == 26


def test_a_drag_control_is_its_own_law(tmp_path):
    """A control with a grain-level drag (dry_drag > 0) that stands is not mixed with the
    plain control of the same bed that avalanches: its law names the drag, and the dry
    angles are per law."""
    a = write_record(tmp_path / "nu0.60_th24_dry_kn1e4", T, 2 * V_FLOW * (1 + T), theta=24.0)
    b = write_record(tmp_path / "nu0.60_th24_dry_kn1e4_drag1", T, 3 * V_FLOW * np.exp(-T / 0.1), theta=24.0, drag=1.0)
    df = dry.table([a, b])
    assert list(df.dry_drag) == [0.0, 1.0] and list(df.verdict) == ["avalanches", "stands"]
    assert "drag 1 x the bed's (0.0378 Pa s)" in df.law.iloc[1] and "drag" not in df.law.iloc[0]
    ang = dry.dry_angles(df).set_index("law")
    assert ang.loc[df.law.iloc[0], "avalanches_from_deg"] == 24 and ang.loc[df.law.iloc[1], "stands_up_to_deg"] == 24
    c = write_record(tmp_path / "nu0.60_th24_dry_kn1e4_wall", T, 0 * T, theta=24.0, base="wall")
    assert dry.summarise(c)["law"].endswith(", flat base")


def test_analysed_as_immersed(tmp_path):
    """The failure analysis' outcome of the record rides along (summary.json fails: 1 fails,
    0 stops, null undecided); a record without summary.json has none."""
    rows = []
    for k, fails in enumerate((1.0, 0.0, None)):
        f = write_record(tmp_path / f"nu0.6{k}_th26_dry_kn1e4", T, 0.5 * V_FLOW * np.ones_like(T), nu_0=0.60 + 0.01 * k)
        (tmp_path / f"nu0.6{k}_th26_dry_kn1e4" / "summary.json").write_text(json.dumps({"fails": fails, "t_stop": 0.3}))
        rows.append(f)
    rows.append(write_record(tmp_path / "nu0.63_th26_dry_kn1e4", T, 0 * T, nu_0=0.63))
    df = dry.table(rows)
    assert list(df.creep_outcome.iloc[:3]) == ["fails", "stops", "undecided"] and pd.isna(df.creep_outcome.iloc[3])


def test_an_immersed_run_is_not_a_dry_control(tmp_path):
    a = write_record(tmp_path / "x", T, 0 * T, fluid="lbm")
    with pytest.raises(ValueError, match="not a dry control"):
        dry.summarise(a)
    assert dry.main([a, "--out", str(tmp_path / "o")]) == 2
