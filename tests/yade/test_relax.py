"""immersed/yadescene.relax: a stiff law reached in stages brings a softly prepared bed to
rest with its contacts, and a bed that is not at rest is refused, not handed on."""
from immersed import yadescene


def test_stages():
    assert yadescene.relax_stages(None, 1e4) == [1e4]          # preparation unknown: one stage
    assert yadescene.relax_stages(3e3, 1e4) == [1e4]           # the campaign: within x10, one stage
    assert yadescene.relax_stages(1.2e3, 1e4) == [1e4]
    assert yadescene.relax_stages(3e3, 1e6) == [3e4, 3e5, 1e6]  # the paper's law on a paper bed
    assert yadescene.relax_stages(1e3, 1e4) == [1e4]           # exactly x10: one stage
    assert yadescene.relax_stages(2e4, 1e4) == [1e4]           # a softer run law


def test_staged_relax_rests_on_its_contacts(run_yade):
    r = run_yade("yade_relax.py", timeout=900)
    assert r["stages"] == [100.0, 1000.0, 10000.0]
    assert r["unbalanced"] < 0.01
    # at rest, the base carries the whole weight: the unbalanced ratio (< 1 %) bounds the
    # net force left on the mobile grains, so 2 % covers it with a margin
    assert abs(r["base_over_weight"] - 1) < 0.02, r
    # the last stage is the run's law, on every contact and the material (twice, in series)
    assert r["kn_contacts"] == [10000.0] and r["kn_material"] == 2e4
    # the bed keeps its contact network: a stiffer law loses only the near-touching contacts
    # (here Z 5.24 -> 4.40); a bed thrown apart and handed on unrelaxed keeps about half
    assert r["z_stiff"] > 0.8 * r["z_soft"], r
    assert r["refusal"] and r["refusal"].startswith("pre-relaxation did not reach rest: unbalanced force ratio")
    assert "stage 1 of 3" in r["refusal"] and "kn = 100 N/m" in r["refusal"]
