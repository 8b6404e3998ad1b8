"""The bed format's fixed column: bool, 0/1 or true/false; anything else is refused naming the
value (a CSV with fixed = yes/no was read as all True and refused with grain counts that hid
the cause)."""
import json

import pandas as pd
import pytest

from immersed import bedio


def _csv(tmp_path, values):
    g = pd.DataFrame({"id": [0, 1], "x": [1e-4, 3e-4], "y": [1e-4, 1e-4], "z": [1e-4, 4e-4], "r": [1e-4, 1e-4],
                      "fixed": values})
    g.to_csv(tmp_path / "b.csv", index=False)
    meta = {"L_x": 4e-4, "L_y": 4e-4, "z_base": 2e-4, "H_s": 4e-4, "nu_0": 0.1, "d_mean": 2e-4, "N_mobile": 1,
            "N_fixed": 1}
    (tmp_path / "b.json").write_text(json.dumps(meta))
    return tmp_path / "b.csv"


@pytest.mark.parametrize("values", [[True, False], [1, 0], ["true", "false"], ["TRUE", "False"]])
def test_fixed_flags_read(tmp_path, values):
    g = bedio._grains_frame(pd.read_csv(_csv(tmp_path, values)))
    assert g.fixed.tolist() == [True, False]


@pytest.mark.parametrize("values, shown", [(["yes", "no"], "'yes'"), ([1, 2], "2")])
def test_other_fixed_values_refused(tmp_path, values, shown):
    with pytest.raises(ValueError, match=f"column fixed holds {shown}.*must be true/false or 1/0"):
        bedio.read_bed(_csv(tmp_path, values))
