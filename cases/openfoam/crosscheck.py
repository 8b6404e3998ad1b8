"""Cross-check figure and table: OpenFOAM (unresolved CFD-DEM) against LBM runs on the same beds.

    python3 cases/openfoam/crosscheck.py --pair LBM_DIR OF_DIR [--pair ...] --out crosscheck

For each pair of run folders (raw schema of docs/physics.md section 5) it plots v_x^cm(t), nu(t) and
p_f(0, t) (postproc.observables, identical for both backends) and writes
<out>.png and <out>.json: per run the peak excess pressure at the base (signed value
of largest magnitude and its time), its sign, the end values, and the trigger time
(postproc's trigger_time; NaN when not reached within the run).
"""
import argparse
import json
import math
from pathlib import Path



def summary(folder):
    import numpy as np
    from postproc import failure, schema
    from postproc import observables as ob
    run = schema.load_run(str(folder))
    ts = ob.time_series(run.grains, run.meta, run.fluid)
    pf = ts["p_f0"].to_numpy()
    i = int(np.nanargmax(np.abs(pf)))
    trig = failure.analyse_failure(ts, run.meta)
    flowing = bool(np.nanmax(np.abs(ts.vx_cm.to_numpy()[-max(1, len(ts) // 4):])) > 1e-4)
    g = run.grains
    base = g[g.fixed.to_numpy(bool)]
    vb = float(base[base.t == base.t.max()].vx.mean()) if len(base) else 0.0
    sig = run.meta["nu_0"] * (run.meta["rho_s"] - run.meta["rho_f"]) * run.meta["g"] * run.meta["H_s"] \
        * math.cos(math.radians(run.meta["theta_deg"]))
    return ts, {"folder": str(folder), "backend": run.meta.get("backend"),
                "solver": (run.meta.get("versions") or {}).get("solver"), "nu_0": run.meta["nu_0"],
                "theta_deg": run.meta["theta_deg"], "t_end": float(ts.t.max()),
                "p_f0_peak": float(pf[i]), "t_peak": float(ts.t.iloc[i]), "sigma_zz0": sig,
                "p_f0_peak_over_sigma": float(pf[i] / sig), "sign": "positive" if pf[i] > 0 else "negative",
                "p_f0_end": float(pf[-1]), "vx_cm_end": float(ts.vx_cm.iloc[-1]),
                "nu_end_minus_nu0": float(ts.nu.iloc[-1] - ts.nu.iloc[0]),
                "regime": trig["regime"], "t_trig": trig["t_trig"], "t_fail": trig["t_fail"],
                "tan_psi_plus": trig["tan_psi_plus"],
                "flowing_at_end": flowing, "vx_base_layer_end": vb,
                "vx_cm_max": float(np.nanmax(ts.vx_cm))}


def main(argv=None):
    ap = argparse.ArgumentParser(prog="crosscheck.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pair", nargs=2, action="append", required=True, metavar=("LBM_DIR", "OF_DIR"))
    ap.add_argument("--out", required=True, help="output stem (.png, .json)")
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, len(a.pair), figsize=(4.5 * len(a.pair), 8), squeeze=False, sharex="col")
    rows = []
    for j, (lbm, of) in enumerate(a.pair):
        for folder, style in ((lbm, "-"), (of, "--")):
            ts, s = summary(folder)
            rows.append(s)
            lab = {"yade": "LBM (YADE)", "liggghts": "LBM (LIGGGHTS)",
                   "openfoam": f"OpenFOAM {s['solver'] or 'DPMFoam'}"}.get(s["backend"], str(s["backend"]))
            ax[0, j].plot(ts.t, ts.vx_cm, style, label=lab)
            ax[1, j].plot(ts.t, ts.nu, style, label=lab)
            ax[2, j].plot(ts.t, ts.p_f0, style, label=lab)
        ax[0, j].set_title(f"nu_0 = {s['nu_0']:.3f}, theta = {s['theta_deg']:g} deg")
        ax[0, j].set_ylabel("v_x^cm [m/s]")
        ax[1, j].set_ylabel("nu")
        ax[2, j].set_ylabel("p_f(0) [Pa]")
        ax[2, j].set_xlabel("t [s]")
        ax[0, j].legend()
    fig.tight_layout()
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out.with_suffix(".png"), dpi=120)
    from immersed import bedio
    bedio.write_json(out.with_suffix(".json"), rows)
    for r in rows:
        print(json.dumps(r))


if __name__ == "__main__":
    main()
