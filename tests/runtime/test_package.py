"""The project's Python is one installable package (pyproject.toml: immersed + postproc),
found through the package, never through sys.path edits in the code."""
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def tracked(*patterns):
    out = subprocess.run(["git", "-c", "core.fsmonitor=false", "-C", str(ROOT), "ls-files", *patterns],
                         capture_output=True, text=True)
    if out.returncode != 0:
        pytest.skip("not a git checkout")
    return [ROOT / p for p in out.stdout.split()]


def test_no_sys_path_manipulation():
    """No module, script, test or Snakefile edits sys.path (the runtime's PYTHONPATH has the
    checkout; elsewhere `pip install -e .`)."""
    bad = []
    for p in tracked("*.py", "*.smk", "Snakefile"):
        for n, line in enumerate(p.read_text(errors="replace").splitlines(), 1):
            if re.search(r"sys\.path\.(insert|append|extend)|sys\.path\s*(\+?=)", line):
                bad.append(f"{p.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not bad, "\n".join(bad)


def test_production_code_never_imports_the_tests():
    bad = []
    for p in tracked("immersed/*.py", "postproc/*.py", "postproc/**/*.py", "cases/*.py", "cases/**/*.py",
                     "workflow/*.py", "workflow/**/*.py", "bench/*.py"):
        for n, line in enumerate(p.read_text(errors="replace").splitlines(), 1):
            if re.match(r"\s*(from|import)\s+tests\b", line) or "tests/lbm" in line and "import" in line:
                bad.append(f"{p.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not bad, "\n".join(bad)


def test_editable_install(tmp_path):
    """`pip install -e .` into a fresh virtual environment (no network: no dependencies, the
    build backend from the runtime): the packages import from the checkout, outside it, with
    the checkout taken off PYTHONPATH (the runtime's pinned libraries stay on it), and the
    profiles come as package data."""
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    py = venv / "bin" / "python"
    env = dict(os.environ)
    keep = [d for d in env.get("PYTHONPATH", "").split(os.pathsep)
            if d and not Path(d).resolve().is_relative_to(ROOT)]
    env["PYTHONPATH"] = os.pathsep.join(keep)
    p = subprocess.run([str(py), "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation", "-e", str(ROOT)],
                       capture_output=True, text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    code = ("import immersed, postproc, immersed.runparams as r; "
            "print(immersed.__file__); print(postproc.__file__); print(r.known_profiles())")
    p = subprocess.run([str(py), "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    lines = p.stdout.splitlines()
    assert Path(lines[0]) == ROOT / "immersed" / "__init__.py"
    assert Path(lines[1]) == ROOT / "postproc" / "__init__.py"
    assert {"paper", "quick", "smoke"} <= set(lines[2].strip("[]").replace("'", "").split(", "))
