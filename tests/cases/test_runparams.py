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


def test_links_per_node_key():
    """every run profile has links_per_node, off; on only with half-way bounce-back"""
    for prof in runparams.known_profiles():
        assert runparams.load(prof, [], die)["links_per_node"] is False
    P = runparams.load("smoke", ["interpolated=false", "links_per_node=true"], die)
    assert P["links_per_node"] is True and P["interpolated"] is False
    with pytest.raises(Died, match="links_per_node = true needs interpolated = false"):
        runparams.load("smoke", ["links_per_node=true"], die)   # the profiles use BFL


def test_range_refuses_inf_in_a_profile_value(tmp_path, monkeypatch):
    """A profile file holding .inf (YAML's infinity) for a parameter whose upper bound is inf:
    refused by the range check, not accepted as 'inf <= inf'."""
    src = runparams.RUN_PROFILES / "smoke.yaml"
    (tmp_path / "inf.yaml").write_text(src.read_text() + "\nkn: .inf\n")
    monkeypatch.setattr(runparams, "RUN_PROFILES", tmp_path)
    with pytest.raises(Died, match=r"kn = inf must be in"):
        runparams.load("inf", [], die)


def test_start_packing_checked_against_nu_0():
    """runsetup.check_start: nu at t = 0 within NU_START_TOL of the bed's nu_0 (a relaxation that
    threw grains out of the slab started at nu 0.597 for a bed of nu_0 0.618)."""
    from immersed import runsetup
    runsetup.check_start(0.6181, {"nu_0": 0.618}, die)
    with pytest.raises(Died, match=r"fills nu = 0.5970 .* nu_0 = 0.6180 \(allowed: within 0.0025"):
        runsetup.check_start(0.597, {"nu_0": 0.618}, die)


def test_lattice_velocity_range_follows_the_physics():
    """The bounds of check_coupling at the campaign profile on the paper's grains (d 0.69 mm):
    c_s >= 10 sqrt(g d), dt_LBM <= t_p / 10, dt_LBM >= dt_dem."""
    import math
    from immersed import runsetup
    P = runparams.load("campaign", [], die)
    meta = {"d_mean": 6.9e-4}
    runsetup.check_coupling(meta, P, die)                     # c = 6 m/s
    lo = 10 * math.sqrt(3 * 9.81 * 6.9e-4)
    hi = 6.9e-5 / 1e-6
    for c in (0.99 * lo, 1.01 * hi):
        with pytest.raises(Died, match="lattice_velocity"):
            runsetup.check_coupling(meta, dict(P, lattice_velocity=c), die)
    for c in (1.01 * lo, 0.99 * hi):
        runsetup.check_coupling(meta, dict(P, lattice_velocity=c), die)
    # in a fluid 400x more viscous (eta 1 Pa s) the drag time sets the low end, 10 dx / t_p with
    # t_p = rho_s d^2 / (18 eta) = 6.9e-5 s: about 10 m/s, above the Mach bound
    eta = 1.0
    t_p = 2600 * 6.9e-4 ** 2 / (18 * eta)
    assert 10 * 6.9e-5 / t_p > 1.1 * lo
    with pytest.raises(Died, match="lattice_velocity = 6 m/s"):
        runsetup.check_coupling(meta, dict(P, eta=eta), die)
    runsetup.check_coupling(meta, dict(P, eta=eta, lattice_velocity=1.01 * 10 * 6.9e-5 / t_p), die)
    runsetup.check_coupling(meta, dict(P, fluid="none", lattice_velocity=1e-6), die)   # dry: no lattice
