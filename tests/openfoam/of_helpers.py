"""Shared helpers of the OpenFOAM backend tests (cases/openfoam). They run inside the
project runtime (containers/run), which has OpenFOAM v1912 (DPMFoam, blockMesh)."""
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
DRIVER = ROOT / "cases" / "openfoam" / "avalanche.py"

from immersed import bedio

D = 6.9e-4          # docs/physics.md section 1 mean diameter [m]


def avalanche(*args, timeout=900):
    """Run the OpenFOAM driver; returns the CompletedProcess."""
    return subprocess.run([sys.executable, str(DRIVER), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def error_lines(p):
    return [l for l in p.stderr.splitlines() if l.startswith("avalanche.py: error:")]


def needs_openfoam():
    if shutil.which("DPMFoam") is None:
        pytest.skip("DPMFoam not on PATH: run inside the project runtime (containers/run)")


def write_bed(folder, stem, rows, L, z_base, H_s, nu_0=0.5):
    """A hand-made bed in the common format: rows of (x, y, z, r, fixed)."""
    a = np.array(rows, dtype=float)
    df = pd.DataFrame({"id": np.arange(len(a)), "x": a[:, 0], "y": a[:, 1], "z": a[:, 2], "r": a[:, 3],
                       "fixed": a[:, 4].astype(bool)})
    meta = {"L_x": L, "L_y": L, "z_base": z_base, "H_s": H_s, "nu_0": nu_0,
            "N_mobile": int((~df.fixed).sum()), "N_fixed": int(df.fixed.sum()), "d_mean": D, "seed": 0,
            "preparation": {"profile": "hand-made test bed"}, "code_version": "test"}
    return bedio.write_bed(folder, stem, df, meta)[0]


def load(out):
    run = json.loads((Path(out) / "run.json").read_text())
    from immersed import runjson
    assert list(run)[:len(runjson.KEYS)] == list(runjson.KEYS)   # the run contract's key set
    g = pd.read_parquet(Path(out) / "grains.parquet")
    f = pd.read_parquet(Path(out) / "fluid_profiles.parquet")
    return run, g, f


def sigma_zz_base(run):
    return run["nu_0"] * (run["rho_s"] - run["rho_f"]) * run["g"] * run["H_s"] * math.cos(math.radians(run["theta_deg"]))
