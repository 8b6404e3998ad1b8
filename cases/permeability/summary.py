"""Table of a permeability campaign (permeability.py's CSV): the converged permeability of
each packing and the error of every lattice set-up against it.

Converged value k_inf: half-way bounce-back under TRT (Lambda = 3/16) does not depend on
tau, so its rows at one packing differ only in d/dx; they are fitted by
k = k_inf + a h + b h^2, h = dx/d (a + b h^2 dropped to a + ... with two points). The
interpolated scheme is compared with the same k_inf (its own rows depend on tau as well).

    python3 cases/permeability/summary.py records/paper/checks/permeability/permeability.csv

prints a markdown table and writes summary.csv beside the input.
"""
from __future__ import annotations

import os
import sys

import numpy as np
import pandas as pd


def k_converged(rows: pd.DataFrame) -> tuple[float, int]:
    """(k_inf, number of points) from the half-way rows of one packing."""
    h = 1.0 / rows["d_over_dx"].to_numpy()
    k = rows["k"].to_numpy()
    deg = 2 if len(h) >= 3 else 1
    return float(np.polyfit(h, k, deg)[-1]), len(h)


def summarise(df: pd.DataFrame) -> pd.DataFrame:
    out = []
    for phi, g in df.groupby(df["phi"].round(4)):
        hw = g[g.scheme == "halfway"].drop_duplicates("n_cells")
        if len(hw) < 2:
            continue
        k_inf, n = k_converged(hw)
        k_vdh = float(g["k_vdH"].iloc[0])
        for r in g.itertuples():
            out.append(dict(phi=phi, k_inf_over_vdH=k_inf / k_vdh, n_fit=n, scheme=r.scheme,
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
