import json

import numpy as np
import pandas as pd
import pytest

from postproc import schema, slices


def test_cap_formula_hand_values():
    r = 1.0
    # half sphere below the equator
    assert slices.cap_volume(1.0, r) == pytest.approx(2 / 3 * np.pi)
    # cap of height 0.5: pi h^2 (3r - h)/3 = pi 0.25 * 2.5 / 3
    assert slices.cap_volume(0.5, r) == pytest.approx(np.pi * 0.25 * 2.5 / 3)
    assert slices.cap_volume(-1.0, r) == 0.0
    assert slices.cap_volume(5.0, r) == pytest.approx(4 / 3 * np.pi)


def test_slab_cut_by_planes_and_sum_to_sphere():
    r, zc = 0.37, 1.234
    planes = np.array([zc - r - 0.1, zc - 0.2, zc + 0.05, zc + 0.3, zc + r + 0.5])
    parts = slices.sphere_slab_volume(zc, r, planes[:-1], planes[1:])
    assert np.all(parts >= 0)
    assert parts.sum() == pytest.approx(4 / 3 * np.pi * r ** 3, rel=1e-12)
    # a thin slab through the centre: V ~ pi r^2 dz
    dz = 1e-5
    v = slices.sphere_slab_volume(zc, r, zc - dz / 2, zc + dz / 2)
    assert v == pytest.approx(np.pi * r * r * dz, rel=1e-8)
    # slab [zc, zc + h]: half sphere minus cap above
    h = 0.2
    expected = 2 / 3 * np.pi * r ** 3 - np.pi * (r - h) ** 2 * (3 * r - (r - h)) / 3
    assert slices.sphere_slab_volume(zc, r, zc, zc + h) == pytest.approx(expected, rel=1e-12)


def test_sphere_inside_and_outside_slice():
    r = 0.5
    assert slices.sphere_slab_volume(2.0, r, 0.0, 4.0) == pytest.approx(4 / 3 * np.pi * r ** 3)
    assert slices.sphere_slab_volume(10.0, r, 0.0, 4.0) == 0.0
    with pytest.raises(ValueError):
        slices.sphere_slab_volume(0.0, r, 1.0, 0.0)


def test_random_spheres_partition_of_unity():
    rng = np.random.default_rng(1)
    zc = rng.uniform(0, 10, 200)
    r = rng.uniform(0.2, 0.4, 200)
    edges = np.linspace(-1, 11, 13)
    V = slices.sphere_slab_volume(zc[None, :], r[None, :], edges[:-1, None], edges[1:, None])
    np.testing.assert_allclose(V.sum(axis=0), 4 / 3 * np.pi * r ** 3, rtol=1e-12)


def test_slice_averages_packing_fraction_and_velocity():
    # one sphere fully inside a slice of a unit-area cell
    r = 0.1
    df = slices.slice_averages([0.5], [r], 1.0, [0.5, 2.0], 0.4, {"vx": [3.0]})
    assert df["nu"][0] == pytest.approx(4 / 3 * np.pi * r ** 3 / 0.4)
    assert df["vx"][0] == 3.0 and np.isnan(df["vx"][1]) and df["nu"][1] == 0.0


def test_slice_centres_cover_bed():
    c = slices.slice_centres(25.0, 1.0)
    assert c[0] == 2.0 and c[-1] == 23.0
    c = slices.slice_centres(25.0, 1.0, step=1.0)
    assert len(c) == 22 and c[-1] == 23.0


def _grains_df():
    return pd.DataFrame({"t": [0.0, 0.0], "id": [1, 2], "x": [0.0, 1.0], "y": [0.0, 0.0],
                         "z": [1.0, 1.0], "vx": 0.0, "vy": 0.0, "vz": 0.0, "wx": 0.0,
                         "wy": 0.0, "wz": 0.0, "r": [0.5, 0.5], "fixed": [0, 1]})


def test_schema_validation_and_errors(tmp_path):
    df = _grains_df()
    p = tmp_path / "grains.parquet"
    df.to_parquet(p)
    g = schema.read_grains(str(p))
    assert g["fixed"].dtype == bool and g["id"].dtype == np.int64
    with pytest.raises(schema.SchemaError, match="missing column.*'vz'"):
        schema.validate_frame(df.drop(columns="vz"), schema.GRAINS, "grains")
    bad = df.copy()
    bad["id"] = bad["id"].astype(float)
    with pytest.raises(schema.SchemaError, match="'id' must be integer"):
        schema.validate_frame(bad, schema.GRAINS, "grains")
    bad = df.copy()
    bad.loc[0, "x"] = np.nan
    with pytest.raises(schema.SchemaError, match="non-finite"):
        schema.validate_frame(bad, schema.GRAINS, "grains")
    bad = df.copy()
    bad["fixed"] = [0, 2]
    with pytest.raises(schema.SchemaError, match="bool"):
        schema.validate_frame(bad, schema.GRAINS, "grains")
    meta = {k: 1.0 for k in schema.RUN_REQUIRED}
    (tmp_path / "run.json").write_text(json.dumps(meta))
    run = schema.load_run(str(tmp_path))
    assert run.contacts is None and run.fluid is None and len(run.grains) == 2
    del meta["eta"]
    (tmp_path / "run.json").write_text(json.dumps(meta))
    with pytest.raises(schema.SchemaError, match="eta"):
        schema.load_run(str(tmp_path))
    with pytest.raises(schema.SchemaError, match="not found"):
        schema.read_contacts(str(tmp_path / "contacts.parquet"))


def test_reduced_record_of_a_run(tmp_path):
    """postproc.records: the reduced record holds run.json unchanged, the time series and the
    summary exactly as run_summary computes them from the raw files, the slice profiles, the
    raw fluid profiles and the contact series; a second call replaces the folder."""
    import json
    import pandas as pd
    from postproc import records, run_summary, schema, synthetic
    run_dir = tmp_path / "run"
    synthetic.make_run(str(run_dir), synthetic.base_meta(nu_0=0.62, eta=0.0025), t_end=0.6, dt=4e-3)
    out = tmp_path / "rec"
    s = records.reduce_run(str(run_dir), str(out))
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["run.json", "timeseries.csv", "summary.json", "grain_profiles.parquet", "fluid_profiles.parquet",
         "contact_series.csv", "snapshot.parquet"])
    assert (out / "run.json").read_bytes() == (run_dir / "run.json").read_bytes()
    ts, _ = run_summary.analyse(schema.load_run(str(run_dir)))
    back = pd.read_csv(out / "timeseries.csv")
    np.testing.assert_allclose(back["tan_psi"], ts["tan_psi"], rtol=1e-12, equal_nan=True)
    summ = json.loads((out / "summary.json").read_text())
    assert summ["regime"] == s["regime"] == "dense" and summ["fails"] == 1.0
    assert summ["t_trig"] == pytest.approx(s["t_trig"]) and np.isfinite(s["t_trig"])
    c = pd.read_csv(out / "contact_series.csv")
    assert {"Z", "a_c", "theta_c", "theta_sigma", "mu"} <= set(c.columns) and len(c) == 61
    records.reduce_run(str(run_dir), str(out))
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".record.")]


def test_refresh_summary_of_a_record_recomputes_it_with_the_current_rules(tmp_path):
    """--refresh: a record whose summary.json was written by other rules (here: an edited
    regime, outcome and tan psi+, as a record made before a change of postproc/failure.py)
    gets the summary that reduce_run writes today, from the record's own files; its source
    is kept; a folder that is not a record is refused."""
    import json
    import subprocess
    import sys
    from postproc import records, synthetic
    run_dir = tmp_path / "run"
    synthetic.make_run(str(run_dir), synthetic.base_meta(nu_0=0.62, eta=0.0025), t_end=0.6, dt=4e-3)
    out = tmp_path / "rec"
    records.reduce_run(str(run_dir), str(out))
    fresh = json.loads((out / "summary.json").read_text())
    stale = fresh | {"regime": "loose", "fails": 0.0, "tan_psi_plus": 9.9}
    (out / "summary.json").write_text(json.dumps(stale))
    r = subprocess.run([sys.executable, "-m", "postproc.records", "--refresh", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    got = json.loads((out / "summary.json").read_text())
    assert got["regime"] == "dense" and got["fails"] == 1.0 and got["source"] == fresh["source"]
    for k in ("tan_psi_plus", "t_trig", "R_mean", "t_c"):
        assert got[k] == pytest.approx(fresh[k], rel=1e-9), k
    assert not [p for p in out.iterdir() if p.name.startswith(".")]      # no temporary file left
    with pytest.raises(FileNotFoundError, match="not a reduced record"):
        records.refresh_summary(str(run_dir))
