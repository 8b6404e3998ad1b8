"""Labelled placeholder figures for the figures postproc does not make yet (or cannot
make from the runs at hand). Writes out_base.pdf/.png (a grey panel that says
PLACEHOLDER, the caption, what is missing, the inputs it will read) and out_base.csv
(one row: figure, status, reason) so that every figure target of the workflow exists."""
from __future__ import annotations

import os
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


class NotSupported(ValueError):
    """The runs given cannot support this figure (too few runs of a regime, no trigger, no fluid
    or contact record, raw files not kept): a labelled placeholder with this reason, not a
    failure of the code (workflow/scripts/figure.py: status "placeholder"; any other exception
    is status "error")."""


def make(out_base: str, fig: str, caption: str, reason: str, inputs=(), status="placeholder") -> dict:
    d = os.path.dirname(out_base)
    if d:
        os.makedirs(d, exist_ok=True)
    f, ax = plt.subplots(figsize=(6.0, 4.0))
    ax.set_facecolor("#eeeeee")
    ax.set_xticks([])
    ax.set_yticks([])
    title = "PLACEHOLDER" if status == "placeholder" else "NOT MADE (error)"
    ax.text(0.5, 0.86, f"{title} - Fig. {fig.lstrip('0')}", ha="center", va="center",
            fontsize=16, color="#aa0000", weight="bold", transform=ax.transAxes)
    ax.text(0.5, 0.70, "\n".join(textwrap.wrap(caption, 60)), ha="center", va="center",
            fontsize=10, transform=ax.transAxes)
    ax.text(0.5, 0.48, "missing: " + "\n".join(textwrap.wrap(reason, 70)), ha="center",
            va="center", fontsize=8.5, transform=ax.transAxes)
    runs = sorted({os.path.dirname(p) or p for p in inputs})
    if runs:
        shown = runs[:6] + ([f"... ({len(runs) - 6} more)"] if len(runs) > 6 else [])
        ax.text(0.5, 0.18, "inputs:\n" + "\n".join(shown), ha="center", va="center",
                fontsize=7, family="monospace", transform=ax.transAxes)
    paths = {ext: f"{out_base}.{ext}" for ext in ("pdf", "png", "csv")}
    f.savefig(paths["pdf"])
    f.savefig(paths["png"], dpi=100)
    plt.close(f)
    pd.DataFrame([{"figure": fig, "status": status, "reason": reason}]).to_csv(paths["csv"], index=False)
    return paths
