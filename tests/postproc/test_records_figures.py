"""Figures from reduced records (postproc.records) are the figures from the raw runs: every
figure that does not draw individual grains plots the same numbers (its CSV) from a record
folder as from the run folder it was reduced from; Fig. 3 (a snapshot of the grains) from
a record is an error naming what is missing."""
import numpy as np
import pandas as pd
import pytest

from postproc import records, synthetic
from postproc.figures import FIGURES, fig03

NU0 = [0.57, 0.60, 0.62, 0.63]
THETAS = [24.0, 26.0, 28.0]
# every figure made from runs (not 2: the removal curve; not S3: no runs; 4: two runs)
FROM_RUNS = ["3", "5", "6", "7", "8", "9", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "S1"]


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    """The synthetic grid of runs (creep then failure of the dense beds, Eq. 42 for <R>), and
    the record of each."""
    base = tmp_path_factory.mktemp("grid")
    raw = synthetic.make_grid(str(base / "raw"), THETAS, NU0)
    rec = []
    for r in raw:
        out = str(base / "rec" / r.split("/")[-1])
        records.reduce_run(r, out)
        rec.append(out)
    return raw, rec


# A record keeps the fluid profiles' values in single precision (rounding 6e-8 relative), so
# what a figure draws from them agrees to ~1e-7 of the column's scale; everything else is exact.
# A wrong quantity, window or run differs by far more.
RTOL = 1e-6


def _same_table(a: pd.DataFrame, b: pd.DataFrame, name: str):
    assert list(a.columns) == list(b.columns) and len(a) == len(b), name
    for c in a.columns:
        if pd.api.types.is_numeric_dtype(a[c]) and pd.api.types.is_numeric_dtype(b[c]):
            x, y = a[c].to_numpy(float), b[c].to_numpy(float)
            scale = np.nanmax(np.abs(x)) if np.isfinite(x).any() else 0.0
            np.testing.assert_allclose(x, y, rtol=RTOL, atol=RTOL * scale + 1e-12,
                                       equal_nan=True, err_msg=f"{name}: column {c}")
        else:
            pd.testing.assert_series_equal(a[c], b[c], obj=f"{name}: column {c}")


def test_record_is_a_record(folders):
    raw, rec = folders
    assert records.is_record(rec[0]) and not records.is_record(raw[0])
    run = records.load_record(rec[0])
    assert run.grains is None and run.contacts is None and run.fluid is not None
    import os
    import pyarrow.parquet as pq
    kinds = {f.name: str(f.type) for f in pq.read_schema(os.path.join(rec[0], "fluid_profiles.parquet"))}
    assert kinds["t"] == kinds["z"] == "double" and kinds["p_f"] == kinds["ux"] == "float"
    raw_fluid = pd.read_parquet(os.path.join(raw[0], "fluid_profiles.parquet")).sort_values(["t", "z"])
    np.testing.assert_allclose(run.fluid["p_f"], raw_fluid["p_f"], rtol=1e-7, atol=1e-7 * raw_fluid["p_f"].abs().max())


@pytest.mark.parametrize("key", FROM_RUNS)
def test_figure_from_records_equals_figure_from_raw_runs(folders, tmp_path, key):
    raw, rec = folders
    a = FIGURES[key](raw, str(tmp_path / "raw"))
    b = FIGURES[key](rec, str(tmp_path / "rec"))
    _same_table(pd.read_csv(a["csv"]), pd.read_csv(b["csv"]), f"fig {key}")


def test_fig04_from_records(folders, tmp_path):
    raw, rec = folders
    i, j = 0, len(raw) - 1                      # the loosest and the densest bed (first theta)
    a = FIGURES["4"](raw[i], raw[j], str(tmp_path / "raw"))
    b = FIGURES["4"](rec[i], rec[j], str(tmp_path / "rec"))
    _same_table(pd.read_csv(a["csv"]), pd.read_csv(b["csv"]), "fig 4")


def test_fig03_from_a_record_without_its_snapshot_names_what_is_missing(folders, tmp_path):
    import os
    import shutil
    _, rec = folders
    bare = str(tmp_path / "bare")
    shutil.copytree(rec[0], bare)
    os.remove(os.path.join(bare, "snapshot.parquet"))      # a record made before snapshots were kept
    with pytest.raises(ValueError, match="raw grains"):
        fig03.make([bare], str(tmp_path / "fig03"))
    with pytest.raises(ValueError, match="raw grains"):       # another time than the one it keeps
        fig03.make([rec[0]], str(tmp_path / "fig03t"), t=0.1)
