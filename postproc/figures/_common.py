"""Shared helpers of the figure modules: saving (PDF + PNG + CSV of the plotted
numbers), per-run analysis, labels."""
from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .. import observables as ob  # noqa: E402
from .. import run_summary  # noqa: E402
from ..schema import Run  # noqa: E402
from .placeholder import NotSupported

plt.rcParams.update({"font.size": 10, "axes.labelsize": 10, "legend.fontsize": 8,
                     "figure.dpi": 100})


def as_run(r) -> Run:
    """A Run, a run folder (raw outputs) or a reduced record folder (postproc.records)."""
    if isinstance(r, Run):
        return r
    from ..records import load_any
    return load_any(str(r))


def record(run: Run) -> dict | None:
    """The reduced record's tables of a run read from a record (None for raw outputs)."""
    return run.extra.get("record")


def needs_grains(run: Run, what: str) -> None:
    """ValueError naming the figure when `run` is a record (no raw grains)."""
    if run.grains is None:
        raise NotSupported(f"{what} draws individual grains: it needs the raw grains file of {run.path}, "
                         f"which a reduced record does not keep")


def fine_profiles(run: Run) -> pd.DataFrame:
    """Grain slice profiles on 4 d slices every d (observables.profiles(step=d); the record's)."""
    rec = record(run)
    if rec is not None:
        return rec["grain_profiles"]
    cache = run.extra.setdefault("_analysis", {})
    if "fine_profiles" not in cache:
        cache["fine_profiles"] = ob.profiles(run.grains, run.meta, step=run.d)
    return cache["fine_profiles"]


def save(fig, out_base: str, table: pd.DataFrame) -> dict[str, str]:
    """Write out_base.pdf, out_base.png (150 dpi) and out_base.csv (the plotted
    numbers, long format). Returns the three paths."""
    d = os.path.dirname(out_base)
    if d:
        os.makedirs(d, exist_ok=True)
    paths = {ext: f"{out_base}.{ext}" for ext in ("pdf", "png", "csv")}
    fig.savefig(paths["pdf"], bbox_inches="tight")
    fig.savefig(paths["png"], dpi=150, bbox_inches="tight")
    plt.close(fig)
    table.to_csv(paths["csv"], index=False)
    return paths


def long_table(panel, series, x, y, xname="x", yname="y", **extra) -> pd.DataFrame:
    x = np.asarray(x, float)
    df = pd.DataFrame({"panel": panel, "series": series, "x_name": xname, "x": x,
                       "y_name": yname, "y": np.asarray(y, float)})
    for k, v in extra.items():
        df[k] = v
    return df


def analyse(run: Run) -> tuple[pd.DataFrame, dict]:
    """Time series and regime/trigger/failure info of a run (postproc.run_summary.analyse,
    cached on the Run object)."""
    return run_summary.analyse(run)


def label_run(run: Run, theta=False) -> str:
    s = rf"$\nu_0$ = {run.nu_0:.2f}"
    return s + rf", $\theta$ = {run.theta_deg:g}°" if theta else s


def colours(n):
    return plt.cm.viridis(np.linspace(0, 0.9, max(n, 1)))


def slice_profiles(run: Run) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """Slice profiles of every sample on the default slices (4 d thick, every 4 d):
    grains (observables.profiles: t, z, z_mean, nu, vx, vy, vz) and fluid
    (observables.fluid_profiles: t, z, p_f, ux, uy, uz; None without fluid).
    z = slice centre above the base (m). Cached on the Run object."""
    cache = run.extra.setdefault("_analysis", {})
    if "profiles" not in cache:
        rec = record(run)
        if rec is not None:   # the default slices are every fourth of the record's (same thickness)
            from ..slices import slice_centres
            g = ob.geometry(run.meta)
            c = slice_centres(g["H_s"], g["d"])
            fine = rec["grain_profiles"]
            zs = fine["z"].to_numpy(float)
            keep = np.isclose(zs[:, None], c[None, :], rtol=0, atol=1e-9 * g["H_s"]).any(axis=1)
            pr = fine[keep].reset_index(drop=True)
        else:
            pr = ob.profiles(run.grains, run.meta)
        fl = ob.fluid_profiles(run.fluid, run.meta) if run.fluid is not None and len(run.fluid) else None
        cache["profiles"] = (pr, fl)
    return cache["profiles"]
