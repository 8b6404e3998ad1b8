"""Rule figure: make fig{NN} with postproc.figures.FIGURES when postproc has it, else
a labelled placeholder (placeholder.py). A figure that these runs cannot support (the
figure raises placeholder.NotSupported: e.g. a fit with too few runs, no failing dense bed
in the smoke grid) is a labelled placeholder with the reason (status "placeholder"). Any
other exception is a failure of the code: with figure_errors = placeholder a labelled
placeholder of status "error" (the exception in the log and in the .json), with
figure_errors = fail the job fails."""
import json
import os
import traceback

from immersed import wfutil

wfutil.script_setup(snakemake)  # noqa: F821

from postproc.figures import placeholder
from postproc.figures import FIGURES as PP

smk = snakemake  # noqa: F821
os.environ.setdefault("OMP_NUM_THREADS", str(smk.threads))   # S3 runs lbmcore (OpenMP) here
fig = smk.wildcards.fig
caption, sel = wfutil.FIGURES[fig]
missing = "postproc has no function for this figure (postproc.figures.FIGURES)"
out_base = str(smk.output[0])[: -len(".pdf")]
key = str(int(fig)) if fig.isdigit() else fig
runs = list(smk.params.runs)
code = set(map(str, smk.input.code))
data_inputs = [str(p) for p in smk.input if str(p) not in code]   # not the postproc sources
info = {"figure": fig, "caption": caption, "inputs": runs or data_inputs,
        "status": "ok", "reason": ""}
if fig == "S2" and "openfoam" not in smk.config.get("backends", []):
    missing = ("OpenFOAM cross-check: openfoam is not among this config's backends (add it: "
               "backends: [yade, openfoam]; ~40x the LBM smoke cost; at paper size ~1.1e5-1.4e5 CPU s per "
               "simulated s with DPMFoamLayered: cases/openfoam/README.md)")
    key = None
elif fig in ("S1", "S2") and not wfutil.figure_runs(smk.config, fig):
    missing = ("backend comparison: no bed of the grid is run by more than one backend (list two in "
               "backends; backend_grids gives a cross-check backend a part of the grid)")
    key = None
if key in PP:
    try:
        if fig == "02":
            PP[key](data_inputs[0], out_base)
        elif fig == "04":
            PP[key](runs[0], runs[1], out_base)
        elif fig == "21":   # theta_r of the dry tilting tests when the workflow ran them (as model_fit)
            rep, _ = wfutil.repose_angles([json.load(open(p)) for p in data_inputs if p.endswith("repose.json")])
            PP[key](runs, out_base, theta_r_deg=sum(rep) / len(rep) if rep else None)
        else:
            PP[key](runs, out_base)
    except placeholder.NotSupported as e:   # these runs cannot support it: a placeholder with the reason
        info |= {"status": "placeholder", "reason": f"not supported by these runs: {e}"}
        placeholder.make(out_base, fig, caption, info["reason"], data_inputs)
    except Exception as e:  # noqa: BLE001
        traceback.print_exc()
        if smk.config.get("figure_errors", "placeholder") == "fail":   # not a param: no rerun trigger
            raise
        info |= {"status": "error", "reason": f"could not be made from these runs: {type(e).__name__}: {e}"}
        placeholder.make(out_base, fig, caption, info["reason"], data_inputs, status="error")
else:
    info |= {"status": "placeholder", "reason": missing}
    placeholder.make(out_base, fig, caption, missing, data_inputs)
wfutil.write_json(str(smk.output[3]), info)
print("figure:", info)
