"""The workflow over committed reduced records (`make paper-figures`): every figure and the
report from records/, without simulating.

    python -m immersed.records_tree --records records/paper/grid --set-up eta0.0025_c6_rs0.03 \\
        --beds records/paper/beds_seed1 --repose records/paper/repose --scaling records/paper/scaling \\
        --base workflow/config/paper.yaml --config results/paper-records.yaml
    snakemake -c2 --configfile results/paper-records.yaml

For every record folder named nu<nu0>_th<theta>_<set-up> (postproc.records) it links
results/<profile>/<backend>/nu<nu0>_th<theta> to it, links the bed files and the removal
curve of --beds into results/<profile>/beds/ and the dry tilting tests of --repose into
results/<profile>/repose/; with --backend-records liggghts=FOLDER it links that backend's
records the same way (each on a bed and angle of --records: its part of the grid,
`backend_grids`, which figure S1 compares); with --scaling FOLDER it links every record
nu<nu0>_th<theta>_<other set-up> there (the same bed and angle at another viscosity) into
results/<profile>/scaling_runs/ and lists them per bed and angle in the config's `scaling`
(the report's viscosity-scaling section compares them with the grid's run); and writes a workflow config: the --base config with
`inputs: records` (the analysis reads the records: no prepare, run or repose job), the grid
of the records found, the dry tilting tests of its beds, and `figure_errors: placeholder`
(a figure the records cannot support says so). An existing results folder that is not such
a link is never replaced (one line, exit 2).
"""
from __future__ import annotations

import argparse
import glob
import os
import re
import sys

import yaml

from immersed import bedio

PROG = "records_tree.py"


def die(msg: str) -> None:
    print(f"{PROG}: error: {msg}", file=sys.stderr)
    sys.exit(2)


def _records_matching(folder: str, pattern: str) -> list[tuple[re.Match, str]]:
    """(match, path) of every record folder in `folder` whose name matches `pattern`."""
    from postproc.records import is_record
    pat = re.compile(pattern)
    return [(m, os.path.join(folder, name)) for name in sorted(os.listdir(folder))
            if (m := pat.match(name)) and is_record(os.path.join(folder, name))]


def find_records(records: str, set_up: str) -> list[tuple[str, str, str]]:
    """(nu0 tag, theta tag, folder) of every record nu<nu0>_th<theta>_<set_up> in `records`."""
    return [(m.group(1), m.group(2), path) for m, path in
            _records_matching(records, r"nu(0\.\d{2,3})_th(\d+(?:\.\d+)?)_" + re.escape(set_up) + r"$")]


def find_scaling_records(folder: str, set_up: str) -> list[tuple[str, str, str]]:
    """(nu0 tag, theta tag, folder) of every record nu<nu0>_th<theta>_<suffix> in `folder` whose
    suffix is not `set_up` (the same bed and angle under another set-up, e.g. viscosity)."""
    return [(m.group(1), m.group(2), path) for m, path in
            _records_matching(folder, r"nu(0\.\d{2,3})_th(\d+(?:\.\d+)?)_(.+)$") if m.group(3) != set_up]


def link(target: str, name: str) -> None:
    """Symlink name -> target (relative); an existing link is replaced, anything else refused."""
    if os.path.lexists(name):
        if not os.path.islink(name):
            die(f"{name} exists and is not a link to a record: move it away first (it may hold raw outputs)")
        os.unlink(name)
    os.makedirs(os.path.dirname(name), exist_ok=True)
    os.symlink(os.path.relpath(target, os.path.dirname(name)), name)


def parse_backend_records(specs) -> dict[str, str]:
    """['liggghts=records/paper/liggghts', ...] -> {backend: folder}."""
    from immersed import wfutil
    out = {}
    for spec in specs or []:
        name, sep, folder = spec.partition("=")
        if not sep or not folder or name not in wfutil.KNOWN_BACKENDS:
            die(f"--backend-records: {spec!r} must be BACKEND=FOLDER with BACKEND one of "
                f"{', '.join(wfutil.KNOWN_BACKENDS)}")
        out[name] = folder
    return out


def build(records: str, set_up: str, beds: str, repose: str | None, base: str, config_out: str,
          backend: str = "yade", others: dict[str, str] | None = None, scaling: str | None = None,
          dry: str | None = None) -> dict:
    """Link the records of `backend` (the reference: the figures' runs) from `records` and of
    every other backend from others[backend]; a record of another backend must be on a bed and
    angle the reference also has (it becomes that backend's part of the grid, backend_grids);
    the records of `scaling` likewise (config scaling)."""
    from immersed import wfutil
    others = dict(others or {})
    if backend in others:
        die(f"--backend-records: {backend} is the reference backend, its records are --records")
    for path, what in ((records, "--records"), (beds, "--beds"), (base, "--base"),
                       *((f, f"--backend-records {b}") for b, f in others.items()),
                       *(((scaling, "--scaling"),) if scaling else ()), *(((dry, "--dry"),) if dry else ())):
        if not os.path.exists(path):
            die(f"{what}: no such file or folder '{path}'")
    found = find_records(records, set_up)
    if not found:
        die(f"--records: no record named nu<nu0>_th<theta>_{set_up} in {records}")
    with open(base) as fh:
        cfg = yaml.safe_load(fh)
    prof = cfg["profile"]
    grid: dict[str, list[float]] = {}
    for nu, th, folder in found:
        link(folder, wfutil.run_dir(prof, backend, nu, th))
        grid.setdefault(th, []).append(float(nu))
    bed_tags = sorted({nu for nu, _, _ in found})
    for nu in bed_tags:
        for ext in ("parquet", "json"):
            src = os.path.join(beds, f"bed_nu{nu}.{ext}")
            if not os.path.exists(src):
                die(f"--beds: {src} is missing (the bed of a record)")
            link(src, wfutil.bed_file(prof, nu, ext))
    link(os.path.join(beds, "removal_curve.csv"), f"results/{prof}/beds/removal_curve.csv")
    ref_points = {(nu, th) for nu, th, _ in found}
    sub_grids: dict[str, dict[str, list[float]]] = {}
    for b, folder in others.items():
        recs = find_records(folder, set_up)
        if not recs:
            die(f"--backend-records {b}: no record named nu<nu0>_th<theta>_{set_up} in {folder}")
        for nu, th, rec in recs:
            if (nu, th) not in ref_points:
                die(f"--backend-records {b}: {rec} has no {backend} record on the same bed and angle "
                    f"(nu{nu}_th{th}_{set_up} in {records}): a cross-check backend compares with the reference")
            link(rec, wfutil.run_dir(prof, b, nu, th))
            sub_grids.setdefault(b, {}).setdefault(th, []).append(float(nu))
    scal: dict[tuple[str, str], list[str]] = {}
    for nu, th, rec in find_scaling_records(scaling, set_up) if scaling else []:
        if (nu, th) not in ref_points:
            die(f"--scaling: {rec} has no {backend} record on the same bed and angle (nu{nu}_th{th}_{set_up} "
                f"in {records}): a scaling record is compared with the grid's run")
        name = f"results/{prof}/scaling_runs/{os.path.basename(rec)}"
        link(rec, name)
        scal.setdefault((nu, th), []).append(name)
    cfg["scaling"] = [{"nu0": float(nu), "theta": float(th), "runs": r} for (nu, th), r in sorted(scal.items())]
    cfg["dry_controls"] = []
    for rec in sorted(glob.glob(os.path.join(dry, "nu*_th*_dry_*"))) if dry else []:
        if os.path.exists(os.path.join(rec, "summary.json")):
            name = f"results/{prof}/dry_runs/{os.path.basename(rec)}"
            link(rec, name)
            cfg["dry_controls"].append(name)
    cfg["inputs"] = "records"
    cfg["backends"] = [backend, *sub_grids]
    cfg["reference_backend"] = backend

    def as_grid(g):
        return [{"theta": float(th), "nu0": sorted(v)} for th, v in sorted(g.items(), key=lambda kv: float(kv[0]))]
    cfg["grid"] = as_grid(grid)
    if sub_grids:
        cfg["backend_grids"] = {b: as_grid(g) for b, g in sub_grids.items()}
    else:
        cfg.pop("backend_grids", None)
    ths = [float(th) for th in grid]
    if float(cfg.get("theta_main", 26)) not in ths:
        cfg["theta_main"] = min(ths, key=lambda t: abs(t - float(cfg.get("theta_main", 26))))
    cfg["figure_errors"] = "placeholder"
    rep = cfg.get("repose", {})
    if rep.get("enabled") and repose:
        have = [v for v in rep.get("nu0", []) if wfutil.nu_tag(v) in bed_tags and
                os.path.exists(os.path.join(repose, f"nu{wfutil.nu_tag(v)}", "repose.json"))]
        for v in have:
            t = wfutil.nu_tag(v)
            link(os.path.join(repose, f"nu{t}", "repose.json"), f"results/{prof}/repose/nu{t}/repose.json")
        cfg["repose"] = {"enabled": bool(have), "nu0": have} if have else {"enabled": False}
    else:
        cfg["repose"] = {"enabled": False}
    d = os.path.dirname(config_out)
    if d:
        os.makedirs(d, exist_ok=True)
    bedio.write_text(config_out, f"# written by python -m immersed.records_tree from {base} and the records in "
                                 f"{records}\n" + yaml.safe_dump(cfg, sort_keys=False))
    return cfg


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    ap.add_argument("--records", required=True, help="folder of record folders nu<nu0>_th<theta>_<set-up>")
    ap.add_argument("--set-up", required=True, help="the records' name suffix, e.g. eta0.0025_c6_rs0.03")
    ap.add_argument("--beds", required=True, help="folder of the beds and removal curve (records/paper/beds_seed1)")
    ap.add_argument("--repose", default=None, help="folder of the dry tilting tests nu<nu0>/repose.json")
    ap.add_argument("--base", required=True, help="workflow config to start from (workflow/config/paper.yaml)")
    ap.add_argument("--config", required=True, help="workflow config to write")
    ap.add_argument("--backend-records", action="append", metavar="BACKEND=FOLDER",
                    help="records of another backend on some of the same beds and angles (figure S1), "
                         "e.g. liggghts=records/paper/liggghts; repeatable")
    ap.add_argument("--scaling", default=None, help="folder of records of grid beds and angles under another "
                                                    "set-up (viscosity), e.g. records/paper/scaling")
    ap.add_argument("--dry", default=None, help="folder of dry control records nu<nu0>_th<theta>_dry_<law> "
                                                "(fluid=none runs, postproc.dry), e.g. records/paper/dry")
    a = ap.parse_args(argv)
    cfg = build(a.records, a.set_up, a.beds, a.repose, a.base, a.config, others=parse_backend_records(a.backend_records),
                scaling=a.scaling, dry=a.dry)
    n = sum(len(g["nu0"]) for g in cfg["grid"])
    m = {b: sum(len(g["nu0"]) for g in sub) for b, sub in cfg.get("backend_grids", {}).items()}
    print(f"{PROG}: {n} records linked under results/{cfg['profile']}/"
          + "".join(f", {k} of {b}" for b, k in m.items())
          + (f", {sum(len(e['runs']) for e in cfg['scaling'])} scaling records" if cfg["scaling"] else "")
          + (f", {len(cfg['dry_controls'])} dry controls" if cfg["dry_controls"] else "")
          + f"; config {a.config}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
