"""immersed/runparams.py: --set values are checked, not trusted (one line naming the
parameter, exit 2): non-finite numbers (1e400 parses to inf), booleans other than true/false,
non-integer thread counts; the range check refuses inf even where the upper bound is inf."""
import pytest

from immersed import runparams


class Died(Exception):
    pass


def die(msg):
    raise Died(msg)


@pytest.mark.parametrize("kv, words", [
    ("eta=1e400", "eta must be a finite number"),
    ("kn=nan", "kn must be a finite number"),
    ("t_end=-inf", "t_end must be a finite number"),
    ("interpolated=yes", "interpolated must be true or false"),
    ("interpolated=1", "interpolated must be true or false"),
    ("threads=2.5", "threads must be a whole number"),
    ("eta=abc", "eta must be a number"),
    # a sampling interval of 1e300 s is finite but overflows the step count (OverflowError)
    ("sample_grains=1e300", r"sample_grains = 1e\+300 must be in \(0, 1000.0\]"),
    ("fluid=dry", "fluid = dry must be lbm .* or none"),
])
def test_bad_values_are_refused(kv, words):
    with pytest.raises(Died, match=words):
        runparams.load("smoke", [kv], die)


def test_good_values():
    P = runparams.load("smoke", ["interpolated=False", "threads=2.0", "eta=2.5e-3"], die)
    assert P["interpolated"] is False and P["threads"] == 2 and isinstance(P["threads"], int)
    assert P["eta"] == 2.5e-3
    P = runparams.load("smoke", ["interpolated=true"], die)
    assert P["interpolated"] is True


def test_range_refuses_inf_in_a_profile_value(tmp_path, monkeypatch):
    """A profile file holding .inf (YAML's infinity) for a parameter whose upper bound is inf:
    refused by the range check, not accepted as 'inf <= inf'."""
    src = runparams.RUN_PROFILES / "smoke.yaml"
    (tmp_path / "inf.yaml").write_text(src.read_text() + "\nkn: .inf\n")
    monkeypatch.setattr(runparams, "RUN_PROFILES", tmp_path)
    with pytest.raises(Died, match=r"kn = inf must be in"):
        runparams.load("inf", [], die)
