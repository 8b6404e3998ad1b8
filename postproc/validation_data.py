"""Numbers of the LBM fluid-solver validation sheet (Fig. S3), from short lbmcore runs
set up exactly as the solver's tests (tests/lbm/, reference values and definitions in
immersed/lbmcases.py; lattice units dx = 1 mm, dt = 1 ms, rho = 1000 kg/m^3, so
every number below is SI):

  poiseuille_profile  steady body-force driven channel between two no-slip walls
                      (half-way bounce-back), nz = 16, BGK tau = 1.5 and TRT tau = 1.5:
                      u_x(z) vs the parabola u = g z (H - z) / (2 nu)
  poiseuille_error    max |u - u_exact| / max u_exact vs nz = 8, 16, 32 (BGK, tau = 1.5:
                      second order; TRT is exact to round-off)
  tgv_error           Taylor-Green vortex decay-rate error |k_meas/k_exact - 1| vs
                      N = 16, 32, 64 (TRT tau = 0.6 and BGK tau = 0.8, diffusive scaling)
  sphere_drag         fixed sphere in a periodic cube (simple cubic array, solid fraction
                      c = 0.0335) at a/dx = 4 (L = 20) and 6 (L = 30), interpolated (BFL)
                      and simple bounce-back: K = F/(6 pi eta a U_s) vs the
                      Sangani-Acrivos series

Long CSV: case, series, x_name, x, y_name, y, ref (the analytic/published value where
one exists), plus the case parameters. Runtime ~1 min on one core.

    python3 -m postproc.validation_data --out results/validation/lbm_validation.csv
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np
import pandas as pd

from immersed.bedio import atomic_write

def _helpers():
    """lbmcore and the validation cases (immersed.lbmcases: the same definitions and reference
    values as the solver's tests). ImportError with the reason when lbmcore is not built."""
    try:
        import lbmcore
    except ImportError as e:
        raise ImportError(f"validation_data needs the lbmcore module (make build; PYTHONPATH=build/python): {e}") from e
    from immersed import lbmcases
    return lbmcore, lbmcases


def _rows(case, series, xname, x, yname, y, ref=None, **extra):
    x = np.atleast_1d(np.asarray(x, float))
    df = pd.DataFrame({"case": case, "series": series, "x_name": xname, "x": x, "y_name": yname,
                       "y": np.atleast_1d(np.asarray(y, float)),
                       "ref": np.nan if ref is None else np.atleast_1d(np.asarray(ref, float))})
    for k, v in extra.items():
        df[k] = v
    return df


def poiseuille(nz, tau, collision, g_lat=1e-5):
    """Steady force-driven channel (lbmcases.poiseuille_channel, the tests' setup).
    Returns z (m), u_x (m/s), u_exact (m/s)."""
    _, H = _helpers()
    z, u, exact = H.poiseuille_channel(nz, tau, collision, g_lat)
    return z, u[0, 0, :, 0].copy(), exact


def collect(drag_cases=((4, 20), (6, 30)), log=print) -> pd.DataFrame:
    lbmcore, H = _helpers()
    C = lbmcore.Collision
    out = []
    t0 = time.time()
    for name, col in (("BGK", C.BGK), ("TRT", C.TRT)):
        z, u, ex = poiseuille(16, 1.5, col)
        out.append(_rows("poiseuille_profile", f"{name} tau=1.5 nz=16", "z_m", z, "u_x_m_s", u, ex,
                         H_m=16 * H.DX))
    for name, col in (("BGK", C.BGK), ("TRT", C.TRT)):
        for nz in (8, 16, 32):
            z, u, ex = poiseuille(nz, 1.5, col)
            out.append(_rows("poiseuille_error", f"{name} tau=1.5", "nz", nz, "max_rel_error",
                             np.max(np.abs(u - ex)) / ex.max()))
    log(f"validation_data: Poiseuille done ({time.time() - t0:.1f} s)")
    for name, col, tau in (("TRT", C.TRT, 0.6), ("BGK", C.BGK, 0.8)):
        for N in (16, 32, 64):
            e = H.tgv_rate_error(N, tau, col)
            out.append(_rows("tgv_error", f"{name} tau={tau}", "N", N, "rate_rel_error", abs(e),
                             signed_error=e))
    log(f"validation_data: Taylor-Green done ({time.time() - t0:.1f} s)")
    for bfl in (True, False):
        for a, L in drag_cases:
            r = H.fixed_sphere_drag(a, L, bfl)
            out.append(_rows("sphere_drag", "interpolated BB (BFL)" if bfl else "simple bounce-back",
                             "a_over_dx", a, "K", r["K"], r["K_SA"], L_over_dx=L, c=r["c"],
                             rel_error=r["err"], steps=r["steps"]))
            log(f"validation_data: drag a/dx = {a}, BFL = {bfl}: K = {r['K']:.4f} "
                f"(SA {r['K_SA']:.4f}, {100 * r['err']:+.2f} %), {time.time() - t0:.1f} s")
    return pd.concat(out, ignore_index=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="CSV file to write")
    a = ap.parse_args(argv)
    if not a.out.endswith(".csv"):
        ap.error(f"--out {a.out!r}: must end in .csv")
    df = collect()
    d = os.path.dirname(a.out)
    if d:
        os.makedirs(d, exist_ok=True)
    atomic_write(a.out, lambda tmp: df.to_csv(tmp, index=False))
    print(f"validation_data: wrote {a.out} ({len(df)} rows)")


if __name__ == "__main__":
    main()
