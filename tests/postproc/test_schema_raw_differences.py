"""postproc.schema.raw_differences: the comparison of two runs' raw outputs used by the
restart tests of every backend."""
import numpy as np
import pandas as pd
import pytest

from postproc.schema import SchemaError, raw_differences


def _write(folder, dx=0.0, ids=(1, 2)):
    folder.mkdir()
    pd.DataFrame({"t": [0.0, 0.0], "id": list(ids), "x": [0.1, 0.2 + dx], "vx": [0.0, 1e-3]}).to_parquet(folder / "grains.parquet")
    return folder


def test_raw_differences(tmp_path):
    a = _write(tmp_path / "a")
    b = _write(tmp_path / "b", dx=3e-13)
    w = raw_differences(a, b, {"x": 1e-12, "vx": 1e-7}, tables=("grains",), check=True)
    assert w["x"] == pytest.approx(3e-13, rel=1e-3) and w["vx"] == 0.0
    c = _write(tmp_path / "c", dx=5e-12)
    with pytest.raises(SchemaError, match="x 5e-12 > 1e-12"):
        raw_differences(a, c, {"x": 1e-12, "vx": 1e-7}, tables=("grains",), check=True)
    assert np.isclose(raw_differences(a, c, {"x": 1e-12, "vx": 1e-7}, tables=("grains",))["x"], 5e-12)
    d = _write(tmp_path / "d", ids=(1, 3))   # an exact column (id) differs
    with pytest.raises(SchemaError, match="grains.id"):
        raw_differences(a, d, {"x": 1e-12, "vx": 1e-7}, tables=("grains",))
