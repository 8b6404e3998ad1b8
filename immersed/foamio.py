"""Reading and writing the ASCII OpenFOAM files this case needs (no OpenFOAM import).

Only what DPMFoam v1912 writes with `writeFormat ascii`:
  - lagrangian fields: `N ( v v ... )` or the uniform short form `N{v}`; v a scalar,
    a label or a vector `(a b c)`; the old-format `positions` file `(x y z) celli`.
  - the internalField of a volScalarField / volVectorField (`uniform v` or
    `nonuniform List<...> N ( ... )`).
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

_HEADER_END = re.compile(r"^// \* \* .*$", re.M)


def header(cls, obj, location=None):
    loc = f'    location    "{location}";\n' if location else ""
    return ("/*--------------------------------*- C++ -*----------------------------------*\\\n"
            "  Written by cases/openfoam (immersed avalanches)\n"
            "\\*---------------------------------------------------------------------------*/\n"
            "FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
            f"    class       {cls};\n{loc}    object      {obj};\n}}\n"
            "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n")


def _body(text):
    """Text after the FoamFile header block."""
    i = text.find("FoamFile")
    if i < 0:
        return text
    j = text.find("}", i)
    return text[j + 1:]


def _strip_comments(s):
    s = re.sub(r"/\*.*?\*/", " ", s, flags=re.S)
    return re.sub(r"//[^\n]*", " ", s)


def _parse_list(s):
    """The first `N(...)` or `N{v}` list in s -> numpy array (N,) or (N, k)."""
    m = re.search(r"(\d+)\s*([({])", s)
    if not m:
        # an empty cloud is written as `0()` but some writers drop the count
        raise ValueError("no OpenFOAM list found")
    n = int(m.group(1))
    if m.group(2) == "{":
        end = s.index("}", m.end())
        v = np.array(s[m.end():end].replace("(", " ").replace(")", " ").split(), dtype=float)
        return np.tile(v, (n, 1)) if v.size > 1 else np.full(n, v[0])
    # matching closing parenthesis of the outer list
    depth, k = 0, m.end() - 1
    for k in range(m.end() - 1, len(s)):
        c = s[k]
        if c == "(":
            depth += 1
        elif c == ")":
            depth -= 1
            if depth == 0:
                break
    inner = s[m.end():k]
    if n == 0:
        return np.empty(0)
    vec = "(" in inner
    vals = np.array(inner.replace("(", " ").replace(")", " ").split(), dtype=float)
    if vec:
        vals = vals.reshape(n, -1)
    elif vals.size != n:
        raise ValueError(f"list of {n} values holds {vals.size}")
    return vals


def read_lagrangian_field(path):
    """A lagrangian field file -> array (N,) or (N, 3)."""
    return _parse_list(_strip_comments(_body(Path(path).read_text())))


def read_positions(path):
    """Old-format `positions` file -> (N, 3) positions (the cell labels dropped)."""
    s = _strip_comments(_body(Path(path).read_text()))
    m = re.search(r"(\d+)\s*\(", s)
    n = int(m.group(1))
    rows = re.findall(r"\(\s*([-+0-9.eE]+)\s+([-+0-9.eE]+)\s+([-+0-9.eE]+)\s*\)\s*-?\d+", s[m.end():])
    a = np.array(rows, dtype=float).reshape(-1, 3)
    if len(a) != n:
        raise ValueError(f"{path}: {n} positions announced, {len(a)} read")
    return a


def write_lagrangian_field(path, cls, obj, values, location):
    """Write a scalar/label (N,) or vector (N, 3) lagrangian field in full list form."""
    values = np.asarray(values)
    lines = []
    if values.ndim == 1:
        if cls == "labelField":
            lines = [str(int(v)) for v in values]
        else:
            lines = [repr(float(v)) for v in values]
    else:
        lines = ["(" + " ".join(repr(float(x)) for x in row) + ")" for row in values]
    Path(path).write_text(header(cls, obj, location) + f"{len(values)}\n(\n" + "\n".join(lines) + "\n)\n")


def read_internal_field(path, ncells):
    """internalField of a vol field -> (ncells,) or (ncells, 3)."""
    s = _strip_comments(_body(Path(path).read_text()))
    i = s.index("internalField")
    rest = s[i + len("internalField"):]
    m = re.match(r"\s*uniform\s+([^;]+);", rest)
    if m:
        v = np.array(m.group(1).replace("(", " ").replace(")", " ").split(), dtype=float)
        return np.tile(v, (ncells, 1)) if v.size > 1 else np.full(ncells, v[0])
    a = _parse_list(rest[: rest.index(";")] if "boundaryField" not in rest[:50] else rest)
    if len(a) != ncells:
        raise ValueError(f"{path}: {len(a)} values for {ncells} cells")
    return a
