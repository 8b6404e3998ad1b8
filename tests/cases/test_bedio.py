"""Unit tests of immersed/bedio.py: exact sphere-slab volumes, bed packing fraction,
bed round trip and atomic writes."""
import json
import math
import os

import numpy as np
import pandas as pd
import pytest

from immersed import bedio


def sphere(r):
    return 4.0 / 3.0 * math.pi * r ** 3


def cap(r, h):  # volume of a cap of height h
    return math.pi * h * h * (3 * r - h) / 3


def test_sphere_fully_inside_and_outside():
    r = 0.3
    assert bedio.sphere_slab_volume(0.0, r, -1, 1) == pytest.approx(sphere(r), rel=1e-14)
    assert bedio.sphere_slab_volume(0.0, r, -r, r) == pytest.approx(sphere(r), rel=1e-14)
    assert bedio.sphere_slab_volume(0.0, r, r, 2) == 0.0
    assert bedio.sphere_slab_volume(0.0, r, -2, -r) == 0.0


def test_half_sphere():
    r = 0.7
    assert bedio.sphere_slab_volume(1.0, r, 1.0, 5.0) == pytest.approx(sphere(r) / 2, rel=1e-14)
    assert bedio.sphere_slab_volume(1.0, r, -5.0, 1.0) == pytest.approx(sphere(r) / 2, rel=1e-14)


@pytest.mark.parametrize("h_over_r", [0.01, 0.25, 0.5, 1.0, 1.3, 1.75, 1.99])
def test_cap_formula(h_over_r):
    r, z = 0.5, 2.0
    h = h_over_r * r
    # slab above the plane z - r + h... cap of height h at the bottom of the sphere
    assert bedio.sphere_slab_volume(z, r, -10, z - r + h) == pytest.approx(cap(r, h), rel=1e-13)
    # cap of height h at the top
    assert bedio.sphere_slab_volume(z, r, z + r - h, 10) == pytest.approx(cap(r, h), rel=1e-13)
    # independent check by numerical integration of the disk areas
    zs = np.linspace(z - r, z - r + h, 200001)
    area = math.pi * np.clip(r * r - (zs - z) ** 2, 0, None)
    assert bedio.sphere_slab_volume(z, r, -10, z - r + h) == pytest.approx(np.trapezoid(area, zs), rel=1e-8)


def test_adjacent_slabs_sum_to_sphere():
    rng = np.random.default_rng(3)
    z = rng.uniform(0, 1, 50)
    r = rng.uniform(0.05, 0.3, 50)
    cuts = np.sort(np.concatenate([[-1.0, 2.0], rng.uniform(-0.2, 1.2, 7)]))
    parts = sum(bedio.sphere_slab_volume(z, r, a, b) for a, b in zip(cuts[:-1], cuts[1:]))
    np.testing.assert_allclose(parts, 4 / 3 * np.pi * r ** 3, rtol=1e-12)


def test_vectorised_equals_scalar():
    z, r = np.array([0.1, 0.5, 0.9]), np.array([0.2, 0.3, 0.25])
    v = bedio.sphere_slab_volume(z, r, 0.3, 0.8)
    for k in range(3):
        assert v[k] == pytest.approx(bedio.sphere_slab_volume(z[k], r[k], 0.3, 0.8))


def test_bad_slab_refused():
    with pytest.raises(ValueError, match="z_hi"):
        bedio.sphere_slab_volume(0.0, 1.0, 1.0, 0.0)


def test_packing_fraction_simple_cubic_lattice():
    # simple cubic lattice of touching spheres, spacing a = 2 r: nu = pi/6 in any slab
    # that is a whole number of layers, and also between layer mid-planes
    r, n, layers = 0.5, 4, 6
    a = 2 * r
    ii, jj, kk = np.meshgrid(np.arange(n), np.arange(n), np.arange(layers), indexing="ij")
    z = (kk.ravel() + 0.5) * a
    rr = np.full(z.size, r)
    L = n * a
    assert bedio.slab_packing_fraction(z, rr, L, L, 0, layers * a) == pytest.approx(math.pi / 6, rel=1e-13)
    assert bedio.slab_packing_fraction(z, rr, L, L, a, 4 * a) == pytest.approx(math.pi / 6, rel=1e-13)
    assert bedio.slab_packing_fraction(z, rr, L, L, 1.5 * a, 3.5 * a) == pytest.approx(math.pi / 6, rel=1e-13)
    # slab from a layer's centre plane to the next centre plane: also pi/6 by symmetry
    assert bedio.slab_packing_fraction(z, rr, L, L, 0.5 * a, 1.5 * a) == pytest.approx(math.pi / 6, rel=1e-13)
    # the upper half of the top layer only: half a layer of spheres over r
    assert bedio.slab_packing_fraction(z, rr, L, L, (layers - 0.5) * a, layers * a) == pytest.approx(math.pi / 6, rel=1e-13)


def make_bed(n_fixed=4, n_mobile=10, L=4e-3, seed=0):
    rng = np.random.default_rng(seed)
    r = rng.uniform(3e-4, 4e-4, n_fixed + n_mobile)
    z = np.concatenate([r[:n_fixed], 1e-3 + np.arange(n_mobile) * 2e-4])
    df = pd.DataFrame({"id": np.arange(n_fixed + n_mobile), "x": rng.uniform(0, L, r.size),
                       "y": rng.uniform(0, L, r.size), "z": z, "r": r,
                       "fixed": np.arange(r.size) < n_fixed})
    z_base = float(2 * r[:n_fixed].max())
    H_s = float(z.max() - z_base + 1e-5)
    meta = {"L_x": L, "L_y": L, "z_base": z_base, "H_s": H_s, "nu_0": 0.0, "N_mobile": n_mobile,
            "N_fixed": n_fixed, "d_mean": 6.9e-4, "seed": seed, "preparation": {"profile": "test"},
            "code_version": "test"}
    meta["nu_0"] = bedio.bed_packing_fraction(df, meta)
    return df, meta


def test_bed_packing_fraction_counts_mobile_only():
    df, meta = make_bed()
    mob = df[~df.fixed]
    expect = bedio.sphere_slab_volume(mob.z.to_numpy(), mob.r.to_numpy(), meta["z_base"],
                                      meta["z_base"] + meta["H_s"]).sum() / (meta["L_x"] * meta["L_y"] * meta["H_s"])
    assert bedio.bed_packing_fraction(df, meta) == pytest.approx(expect, rel=1e-14)


def test_round_trip(tmp_path):
    df, meta = make_bed()
    p, j = bedio.write_bed(tmp_path, bedio.bed_stem(0.6), df, meta)
    assert p.name == "bed_nu0.60.parquet" and j.name == "bed_nu0.60.json"
    df2, meta2 = bedio.read_bed(p)
    assert list(df2.columns) == bedio.COLUMNS
    assert df2["id"].dtype == np.int64 and df2["fixed"].dtype == bool
    pd.testing.assert_frame_equal(df2, df[bedio.COLUMNS].astype({"id": "int64"}))
    for k, v in meta.items():
        assert meta2[k] == v
    assert meta2["format"] == bedio.FORMAT
    assert bedio.bed_packing_fraction(df2, meta2) == pytest.approx(meta["nu_0"], rel=1e-14)
    assert sorted(os.listdir(tmp_path)) == ["bed_nu0.60.json", "bed_nu0.60.parquet"]
    df3, _ = bedio.read_bed(j)   # by json path too
    pd.testing.assert_frame_equal(df3, df2)


def test_stems():
    assert bedio.bed_stem(0.56) == "bed_nu0.56"
    assert bedio.bed_stem(0.6) == "bed_nu0.60"
    assert bedio.bed_stem(0.625) == "bed_nu0.625"


def test_inconsistent_bed_refused(tmp_path):
    df, meta = make_bed()
    bad = dict(meta, N_mobile=meta["N_mobile"] + 1)
    with pytest.raises(ValueError, match="N_mobile"):
        bedio.write_bed(tmp_path, "b", df, bad)
    bad = {k: v for k, v in meta.items() if k != "z_base"}
    with pytest.raises(ValueError, match="z_base"):
        bedio.write_bed(tmp_path, "b", df, bad)
    df2 = df.copy()
    df2.loc[df2.index[-1], "z"] = meta["z_base"] + meta["H_s"] + 1e-3
    with pytest.raises(ValueError, match="z_base \\+ H_s"):
        bedio.write_bed(tmp_path, "b", df2, meta)
    assert os.listdir(tmp_path) == []


def test_atomic_write_leaves_nothing_on_error(tmp_path):
    target = tmp_path / "x.json"

    def boom(tmp):
        with open(tmp, "w") as f:
            f.write('{"partial": ')
        raise RuntimeError("killed mid-write")

    with pytest.raises(RuntimeError):
        bedio.atomic_write(target, boom)
    assert os.listdir(tmp_path) == []
    # an existing file is left untouched by a failed rewrite
    bedio.write_json(target, {"a": 1})
    with pytest.raises(RuntimeError):
        bedio.atomic_write(target, boom)
    assert json.loads(target.read_text()) == {"a": 1}
    assert os.listdir(tmp_path) == ["x.json"]


def test_table_not_serialisable_leaves_nothing(tmp_path):
    df = pd.DataFrame({"a": [object(), object()]})
    with pytest.raises(Exception):
        bedio.write_table(tmp_path / "t.parquet", df)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("change, words", [
    (lambda df, m: m.update(L_x=None), "L_x must be a finite number"),
    (lambda df, m: m.update(H_s="0.01"), "H_s must be a finite number"),
    (lambda df, m: m.update(N_mobile=3.5), "N_mobile must be an integer"),
    (lambda df, m: m.update(format="other/2"), "format 'other/2'"),
    (lambda df, m: df.__setitem__("z", df["z"].where(df.index != 5, np.nan)), "column z holds a non-finite"),
])
def test_a_bed_that_lies_is_refused(tmp_path, change, words):
    """bedio.check_bed checks the json (types, format; counts and positions were checked before)
    and refuses non-finite coordinates, on writing and on reading."""
    df, meta = make_bed()
    bedio.write_bed(tmp_path, "ok", df, meta)
    change(df, meta)
    with pytest.raises(ValueError, match=words):
        bedio.check_bed(df, meta)
    import json
    good = json.loads((tmp_path / "ok.json").read_text())
    (tmp_path / "ok.json").write_text("null")
    with pytest.raises(ValueError, match="must be an object"):
        bedio.read_bed(tmp_path / "ok.parquet")
    (tmp_path / "ok.json").write_text(json.dumps(good))
    bedio.read_bed(tmp_path / "ok.parquet")
