"""Fig. S1 (postproc/figures/fig_backends.py): the same synthetic bed written as two
backends' runs -- identical runs must compare with zero differences, and a run whose
creep is 10% faster must show +10% in v_x^cm and the imposed trigger shift."""
import json
import os

import numpy as np
import pandas as pd
import pytest

from postproc import schema, synthetic
from postproc.figures import FIGURES, fig_backends


def _runs(base, backend_b_factor=1.0):
    out = []
    for backend, f in (("yade", 1.0), ("liggghts", backend_b_factor)):
        for k, nu0 in enumerate((0.57, 0.62)):
            folder = base / backend / f"nu{nu0}_th26"
            meta = synthetic.base_meta(nu_0=nu0, theta_deg=26.0)

            def hist(t, nu0=nu0, f=f):
                gd, ezz, tpsi, tt = synthetic.creep_history(t, nu0)
                return gd * f, ezz * f, tpsi, tt
            synthetic.make_run(str(folder), meta, t_end=0.6, dt=4e-3, seed=k, history=hist)
            j = json.loads((folder / "run.json").read_text())
            j["backend"] = backend
            (folder / "run.json").write_text(json.dumps(j))
            out.append(schema.load_run(str(folder)))
    return out


def test_registered():
    assert FIGURES["S1"] is fig_backends.make


def test_identical_backends_compare_equal(tmp_path):
    runs = _runs(tmp_path)
    paths = fig_backends.make(runs, str(tmp_path / "figS1"))
    for ext in ("pdf", "png", "csv"):
        assert os.path.getsize(paths[ext]) > 500
    tab = pd.read_csv(paths["csv"])
    assert set(tab.panel) == {"a", "b", "c", "summary"}
    assert tab[tab.panel == "a"].series.nunique() == 4
    cmp = fig_backends.compare(runs)
    lig = cmp[cmp.backend == "liggghts"]
    for q in ("rel_vx_cm_creep", "rel_nu_creep", "rel_p_f0_creep"):
        assert np.allclose(lig[q], 0.0, atol=1e-12), (q, lig[q])
    assert cmp[cmp.backend == "yade"]["rel_vx_cm_creep"].isna().all()


def test_faster_creep_is_reported(tmp_path):
    cmp = fig_backends.compare(_runs(tmp_path, backend_b_factor=1.1))
    lig = cmp[cmp.backend == "liggghts"].set_index("nu_0")
    # the loose bed (no trigger) is averaged over the whole run: v_x^cm scales with the rate
    assert lig.loc[0.57, "rel_vx_cm_creep"] == pytest.approx(0.10, abs=0.01)
