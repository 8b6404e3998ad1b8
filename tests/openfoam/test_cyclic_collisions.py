"""Pair collisions across the cyclic patches of DPMFoam v1912 (not known beforehand).

Three pairs of equal grains, each pair overlapping by the same delta0 = 1e-3 d: one in
the interior, one across the periodic x faces, one across the periodic y faces. If
pairCollision sees grains across cyclic patches, every pair is pushed apart along its
line of centres with the same speed; if not, the two periodic pairs do not move
sideways at all (gravity is along -z, theta = 0).
"""
import numpy as np
import pandas as pd

from of_helpers import D, avalanche, needs_openfoam, write_bed


def test_pairs_repel_across_cyclic_faces(tmp_path):
    needs_openfoam()
    L, r = 4 * D, D / 2
    h = r - 0.5e-3 * D                      # half the centre distance: overlap 1e-3 d
    rows = [(2 * D, 2 * D, r, r, 1),                          # 0: base grain (far from the pairs)
            (2 * D - h, 2 * D, 3 * D, r, 0), (2 * D + h, 2 * D, 3 * D, r, 0),    # 1, 2: interior, along x
            (h, 1 * D, 5 * D, r, 0), (L - h, 1 * D, 5 * D, r, 0),              # 3, 4: across x = 0 / L
            (3 * D, h, 7 * D, r, 0), (3 * D, L - h, 7 * D, r, 0)]              # 5, 6: across y = 0 / L
    bed = write_bed(tmp_path, "bed_pairs", rows, L, z_base=D, H_s=6.5 * D)
    out = tmp_path / "run"
    p = avalanche("--bed", bed, "--profile", "smoke", "--theta", 0, "--out", out, "--set", "t_end=2e-5",
                  "--set", "sample_grains=1e-5", "--set", "sample_fluid=1e-5")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    g = pd.read_parquet(out / "grains.parquet")
    e = g[g.t == g.t.max()].set_index("id")
    v_int = e.vx[2] - e.vx[1]               # separation speed of the interior pair (> 0: apart)
    assert v_int > 0
    # across x: grain 3 (near x = 0) has its partner at x = -h (image of 4): pushed to +x
    v_x = e.vx[3] - e.vx[4]
    v_y = e.vy[5] - e.vy[6]
    # same overlap, same masses: same speeds (the one-cell fluid is symmetric; tolerance
    # 1 % for the small differences of drag between heights)
    assert abs(v_x / v_int - 1) < 0.01, (v_x, v_int)
    assert abs(v_y / v_int - 1) < 0.01, (v_y, v_int)
    # and the grains did not slip through each other: centre distances grew
    unwrap = lambda a, b: abs(((a - b) + L / 2) % L - L / 2)  # noqa: E731
    assert unwrap(e.x[3], e.x[4]) > 2 * h and unwrap(e.y[5], e.y[6]) > 2 * h
