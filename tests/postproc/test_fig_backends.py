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


def _runs(base, backend_b_factor=1.0, backend_b_nu_shift=0.0, backend_b_t_end=0.6):
    out = []
    for backend, f, dn, t_end in (("yade", 1.0, 0.0, 0.6), ("liggghts", backend_b_factor, backend_b_nu_shift,
                                                               backend_b_t_end)):
        for k, nu0 in enumerate((0.57, 0.62)):
            folder = base / backend / f"nu{nu0}_th26"
            meta = synthetic.base_meta(nu_0=nu0 + dn, theta_deg=26.0)

            def hist(t, nu0=nu0, f=f):
                gd, ezz, tpsi, tt = synthetic.creep_history(t, nu0)
                return gd * f, ezz * f, tpsi, tt
            synthetic.make_run(str(folder), meta, t_end=t_end, dt=4e-3, seed=k, history=hist)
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


def test_same_bed_from_a_relaxed_state_pairs_another_bed_does_not(tmp_path):
    """A run started from the reference run's relaxed t = 0 grains records that state's nu_0
    (moved by ~1e-3): it is still the same bed (one colour, relative differences computed);
    a bed 5e-3 away (the next grid point is 1e-2 away) is another bed (NaN, own colour)."""
    cmp = fig_backends.compare(_runs(tmp_path / "a", backend_b_nu_shift=1e-3))
    lig = cmp[cmp.backend == "liggghts"]
    # the same creep history on a bed 1e-3 denser: differences of a few 1e-3 (the slabs hold more solid)
    assert (lig["rel_vx_cm_creep"].abs() < 0.01).all() and np.allclose(lig["bed_nu_0"], [0.57, 0.62])
    runs = _runs(tmp_path / "b", backend_b_nu_shift=5e-3)
    lig = fig_backends.compare(runs).query("backend == 'liggghts'")
    assert lig["rel_vx_cm_creep"].isna().all()
    tab = pd.read_csv(fig_backends.make(runs, str(tmp_path / "figS1"))["csv"])
    assert tab[tab.panel == "a"].series.nunique() == 4


def test_a_shorter_record_compares_over_the_common_window(tmp_path):
    """The loose bed flows faster and faster and has no trigger: each run's own creep window
    runs to the end of its record, so a 0.3 s record against a 0.6 s one would compare
    different times (the longer one's mean is faster). Over the bed's common window the
    same history compares equal, and the time axis ends with the shorter record."""
    runs = _runs(tmp_path, backend_b_t_end=0.3)
    cmp = fig_backends.compare(runs).set_index(["backend", "nu_0"])
    own = {b: fig_backends.summary(r)["vx_cm_creep"] for b, r in zip(("y", "y", "l", "l"), runs) if r.nu_0 < 0.6}
    assert own["y"] > 1.2 * own["l"]                 # the mistake this guards against is not small
    assert cmp.loc[("liggghts", 0.57), "window_end"] == pytest.approx(0.3, abs=5e-3)
    assert cmp.loc[("yade", 0.57), "window_end"] == cmp.loc[("liggghts", 0.57), "window_end"]
    for q in ("rel_vx_cm_creep", "rel_nu_creep", "rel_p_f0_creep"):
        assert cmp.loc[("liggghts", 0.57), q] == pytest.approx(0.0, abs=1e-12), q
    tab = pd.read_csv(fig_backends.make(runs, str(tmp_path / "figS1"))["csv"])
    assert tab[tab.panel == "a"]["x"].max() <= 0.3 + 1e-9
