"""Table of a permeability campaign (permeability.py's CSV): the converged permeability of
each packing and the error of every lattice set-up against it.

Converged value k_inf: half-way bounce-back under TRT (Lambda = 3/16) does not depend on
tau, so its rows at one packing differ only in d/dx. Their apparent order of convergence is
~2 (measured on these packings: the differences between d/dx 10, 14, 20, 28 fall as h^1.8 to
h^3, the staircase makes it irregular), so k_inf is the Richardson extrapolation of the two
finest lattices with order 2, k_inf = k_2 + (k_2 - k_1) h_2^2 / (h_1^2 - h_2^2), and the
change between them is reported as its uncertainty (k_inf_unc). The interpolated scheme is
compared with the same k_inf (its rows depend on tau as well as on d/dx).

    python3 cases/permeability/summary.py records/paper/checks/permeability/permeability.csv

prints a markdown table and writes summary.csv beside the input.
"""
from __future__ import annotations

import os
import sys

import numpy as np
import pandas as pd


def k_converged(rows: pd.DataFrame) -> tuple[float, float, float]:
    """(k_inf, its uncertainty, finest d/dx) from the half-way rows of one packing."""
    r = rows.sort_values("d_over_dx")
    (h1, k1), (h2, k2) = [(1.0 / a, b) for a, b in zip(r["d_over_dx"].to_numpy()[-2:], r["k"].to_numpy()[-2:])]
    k_inf = k2 + (k2 - k1) * h2 ** 2 / (h1 ** 2 - h2 ** 2)
    return float(k_inf), float(abs(k_inf - k2)), float(1.0 / h2)


def summarise(df: pd.DataFrame) -> pd.DataFrame:
    out = []
    for phi, g in df.groupby(df["phi"].round(4)):
        shift = g["radius_shift_dx"].fillna(0.0) if "radius_shift_dx" in g else pd.Series(0.0, index=g.index)
        hw = g[(g.scheme == "halfway") & (shift == 0.0)].drop_duplicates("n_cells")
        if len(hw) < 2:
            continue
        k_inf, unc, finest = k_converged(hw)
        k_vdh = float(g["k_vdH"].iloc[0])
        for r in g.itertuples():
            out.append(dict(phi=phi, k_inf_over_vdH=k_inf / k_vdh, k_inf_unc=unc / k_inf, finest=round(finest, 2),
                            scheme=r.scheme, radius_shift_dx=float(getattr(r, "radius_shift_dx", 0.0) or 0.0),
                            d_over_dx=round(r.d_over_dx, 2), tau=round(r.tau, 4), eta=r.eta, c=r.c,
                            k_over_vdH=r.k / k_vdh, err_vs_k_inf=r.k / k_inf - 1))
    return pd.DataFrame(out)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1 or not os.path.isfile(argv[0]):
        print("summary.py: error: give the permeability.csv of a campaign", file=sys.stderr)
        return 2
    s = summarise(pd.read_csv(argv[0]))
    s.to_csv(os.path.join(os.path.dirname(os.path.abspath(argv[0])), "summary.csv"), index=False)
    print(s.to_markdown(index=False, floatfmt=".4f") if hasattr(s, "to_markdown") else s.to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
