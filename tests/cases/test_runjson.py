"""immersed.runjson: the key set of run.json that every backend writes."""
import pytest

from immersed import runjson
from postproc import schema

GEOM = {"L_x": 4e-3, "L_y": 4e-3, "z_base": 7e-4, "H_s": 1.7e-2, "N_mobile": 900, "N_fixed": 36, "d_mean": 6.9e-4}
P = {"rho_s": 2600.0, "rho_f": 1000.0, "eta": 0.025, "g": 9.81, "mu_s": 0.4, "kn": 1e4, "gamma_n": 0.057,
     "kt_over_kn": 0.8, "gamma_t": 0.0}


def test_keys_in_order_and_what_the_analysis_needs():
    r = runjson.make("done", "yade", "quick", "b.parquet", 26, 0.6, GEOM | {"seed": 1}, P, (4.3, 0, -8.8), 0.1,
                     {"kappa": 2e4}, {"git_commit": "abc"})
    assert tuple(r) == runjson.KEYS
    assert set(schema.RUN_REQUIRED) <= set(r)
    assert r["kt"] == pytest.approx(0.8e4) and r["gravity"] == [4.3, 0.0, -8.8] and "seed" not in r


@pytest.mark.parametrize("status,geom,msg", [("finished", GEOM, "status"),
                                             ("done", {k: v for k, v in GEOM.items() if k != "H_s"}, "H_s")])
def test_bad_record_refused(status, geom, msg):
    with pytest.raises(ValueError, match=msg):
        runjson.make(status, "yade", "quick", "b", 26, 0.6, geom, P, (0, 0, -9.81), 0.1, {}, {})
