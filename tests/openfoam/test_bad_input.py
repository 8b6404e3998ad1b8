"""cases/openfoam/avalanche.py refuses bad input before OpenFOAM starts: one-line error
naming the problem, non-zero exit, nothing written."""
import pytest

from of_helpers import D, avalanche, error_lines, write_bed


@pytest.fixture
def bed(tmp_path):
    """A valid hand-made bed: one base grain, two mobile grains, L = 4 d."""
    L, r = 4 * D, D / 2
    return write_bed(tmp_path, "bed_ok", [(2 * D, 2 * D, r, r, 1), (1 * D, 1 * D, 2 * D, r, 0),
                                          (3 * D, 3 * D, 3 * D, r, 0)], L, z_base=D, H_s=3 * D)


def refused(tmp_path, *args, match):
    out = tmp_path / "run"
    p = avalanche(*args, "--out", out)
    assert p.returncode != 0
    lines = error_lines(p)
    assert len(lines) == 1 and match in lines[0], p.stderr
    assert not out.exists(), "a refused run must write nothing"
    return lines[0]


def test_missing_bed(tmp_path):
    refused(tmp_path, "--bed", tmp_path / "nope.parquet", "--profile", "smoke", "--theta", 26,
            match="no such bed file")


def test_bed_wider_than_mesh(tmp_path, bed):
    msg = refused(tmp_path, "--bed", bed, "--profile", "smoke", "--theta", 26, "--set", f"mesh_L_x={3 * D}",
                  match="is wider than the mesh")
    assert "mesh_L_x" in msg


def test_mesh_must_match_tiled_bed(tmp_path, bed):
    refused(tmp_path, "--bed", bed, "--profile", "smoke", "--theta", 26, "--set", f"mesh_L_y={9 * D}",
            match="is narrower than the mesh")


def test_particle_outside_domain_top(tmp_path, bed):
    # a mesh top below the highest grain (z + r = 3.5 d)
    msg = refused(tmp_path, "--bed", bed, "--profile", "smoke", "--theta", 26, "--set", f"mesh_z_top={3.2 * D}",
                  match="lies outside the mesh")
    assert "grain 2" in msg


def test_particle_outside_domain_x(tmp_path):
    L, r = 4 * D, D / 2
    bad = write_bed(tmp_path, "bed_ok", [(2 * D, 2 * D, r, r, 1), (1 * D, 1 * D, 2 * D, r, 0)], L, D, 3 * D)
    import pandas as pd
    df = pd.read_parquet(bad)
    df.loc[1, "x"] = 4.5 * D                          # beyond L_x
    df.to_parquet(bad, index=False)
    msg = refused(tmp_path, "--bed", bad, "--profile", "smoke", "--theta", 26, match="lies outside the mesh")
    assert "grain 1" in msg


@pytest.mark.parametrize("args,match", [
    (("--theta", 50), "--theta = 50.0 must be in [0, 45)"),
    (("--theta", 26, "--profile", "huge"), "--profile = 'huge'"),
    (("--theta", 26, "--set", "kn=-1"), "kn = -1.0 must be in (0,"),
    (("--theta", 26, "--set", "bogus=1"), "unknown parameter 'bogus'"),
    (("--theta", 26, "--set", "t_end=1e-4"), "t_end = 0.0001 s must be >="),
    (("--theta", 26, "--set", "dt_factor=4"), "dt_factor = 4.0 must be in (0, 1]"),
    (("--theta", 26, "--set", "solver=simpleFoam"), "solver = simpleFoam must be one of DPMFoamLayered, DPMFoam"),
])
def test_bad_parameters(tmp_path, bed, args, match):
    a = list(args)
    if "--profile" not in a:
        a += ["--profile", "smoke"]
    refused(tmp_path, "--bed", bed, *a, match=match)
