"""Helpers of the workflow tests (imported by the tests as wf_helpers): a scratch checkout (symlinks to the Snakefile,
workflow/, postproc/, cases/, immersed/ of this checkout; results/, logs/, .snakemake/ private)
and a runner for snakemake in it. Everything here is fast: dry runs, and the
downstream stages on synthetic runs (postproc.synthetic)."""
import json
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

LINKED = ("Snakefile", "workflow", "postproc", "cases", "immersed")


def make_tree(path):
    os.makedirs(path, exist_ok=True)
    for name in LINKED:
        dst = os.path.join(path, name)
        if not os.path.lexists(dst):
            os.symlink(os.path.join(ROOT, name), dst)
    return str(path)


def snakemake(tree, *args, env=None, check=True, timeout=600):
    e = dict(os.environ)
    e.pop("IMMERSED_YADE", None)
    e.update(env or {})
    e["MPLBACKEND"] = "Agg"
    p = subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=tree, env=e,
                       capture_output=True, text=True, timeout=timeout)
    if check and p.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed ({p.returncode}):\n"
                             f"{p.stdout[-4000:]}\n{p.stderr[-6000:]}")
    return p


def job_counts(text):
    """{rule: count} from the 'Job stats' table of a (dry) run; {} when nothing to do."""
    out, on = {}, False
    for line in text.splitlines():
        s = line.split()
        if line.startswith("job ") and "count" in line:
            on = True
            continue
        if on:
            if not s or line.startswith("total"):
                if line.startswith("total"):
                    break
                continue
            if len(s) == 2 and s[1].isdigit():
                out[s[0]] = int(s[1])
    return out


def config_of(name):
    import yaml
    with open(os.path.join(ROOT, "workflow", "config", f"{name}.yaml")) as fh:
        return yaml.safe_load(fh)


def write_synthetic_results(tree, config, t_end=0.7, dt=4e-3, L=4.0, H=8.0):
    """Beds (+ removal curve) and synthetic run folders (raw schema) of every run of
    `config`, with mtimes beds < runs, as if the prepare and run rules had run. Dense
    beds creep at the rate that makes <R> follow Eq. 42 with synthetic.EQ42_TRUTH."""
    from immersed import wfutil
    from postproc import synthetic
    prof = config["profile"]
    bdir = os.path.join(tree, "results", prof, "beds")
    os.makedirs(bdir, exist_ok=True)
    paths_bed, paths_run = [], []
    for n in wfutil.beds(config):
        meta = synthetic.base_meta(nu_0=float(n), L=L, H=H)
        bed = synthetic.make_bed(meta)
        p = os.path.join(bdir, f"bed_nu{n}.parquet")
        bed[["id", "x", "y", "z", "r", "fixed"]].to_parquet(p)
        with open(p[:-8] + ".json", "w") as fh:
            json.dump({k: meta[k] for k in ("L_x", "L_y", "z_base", "H_s", "nu_0", "d_mean")}
                      | {"N_mobile": int((~bed.fixed).sum()), "N_fixed": int(bed.fixed.sum()), "seed": 1}, fh)
        paths_bed += [p, p[:-8] + ".json"]
    curve = os.path.join(bdir, "removal_curve.csv")
    synthetic.make_prep_history(n_steps=120).to_csv(curve, index=False)
    paths_bed.append(curve)
    for k, (n, th) in enumerate(wfutil.grid(config)):
        for b in config["backends"]:
            d = os.path.join(tree, wfutil.run_dir(prof, b, n, th))
            meta = synthetic.base_meta(nu_0=float(n), theta_deg=float(th), L=L, H=H, backend=b,
                                       kappa=2.0e4, wall_time_s=1.0, eta=0.0025)   # as synthetic.make_grid
            hist = None
            if float(n) > synthetic.EQ42_TRUTH["nu_star"]:   # <R> follows Eq. 42 (known s, theta_r)
                g = synthetic.gdot_for_R(meta, synthetic.R_truth(float(th), float(n)), t_end, dt)
                hist = (lambda t, nu0=float(n), g=g: synthetic.creep_history(t, nu0, gdot_creep=g))
            synthetic.make_run(d, meta, t_end=t_end, dt=dt, seed=k, noise_v=1e-5, history=hist)
            paths_run += [os.path.join(d, f) for f in wfutil.RAW_FILES]
    if config.get("repose", {}).get("enabled"):   # dry tilting tests: theta_r = the synthetic truth
        for n in config["repose"]["nu0"]:
            d = os.path.join(tree, "results", prof, "repose", f"nu{wfutil.nu_tag(n)}")
            os.makedirs(d, exist_ok=True)
            p = os.path.join(d, "repose.json")
            with open(p, "w") as fh:
                tr = synthetic.EQ42_TRUTH["theta_r_deg"]   # the stop angle; start angles per bed above it
                json.dump({"status": "done", "nu_0": float(n), "theta_start_deg": tr + 5 + 10 * (float(n) - 0.6),
                           "theta_start_err_deg": 0.5, "theta_stop_deg": tr, "theta_stop_err_deg": 0.5,
                           "theta_r_deg": tr, "theta_r_err_deg": 0.5, "theta_r_from": "stop", "synthetic": True}, fh)
            paths_run.append(p)
    t0 = 1.7e9
    for p in paths_bed:
        os.utime(p, (t0, t0))
    for p in paths_run:
        os.utime(p, (t0 + 100, t0 + 100))
    return paths_bed, paths_run


def write_beds_folder(beds, meta, nu_tag="0.62"):
    """A --beds folder for immersed.records_tree from a synthetic run's meta: the bed
    (postproc.synthetic.make_bed), its json and a removal curve."""
    import json as _json
    from postproc import synthetic
    beds.mkdir()
    synthetic.make_bed(meta)[["id", "x", "y", "z", "r", "fixed"]].to_parquet(beds / f"bed_nu{nu_tag}.parquet")
    (beds / f"bed_nu{nu_tag}.json").write_text(_json.dumps({k: meta[k] for k in ("L_x", "L_y", "z_base", "H_s",
                                                                                 "nu_0", "d_mean")}))
    synthetic.make_prep_history(n_steps=60).to_csv(beds / "removal_curve.csv", index=False)
