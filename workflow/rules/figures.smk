# One job per figure: results/{profile}/figures/fig{NN}.{pdf,png,csv} (+ .json: status
# ok / placeholder / error, caption, inputs). Figures that postproc does not make yet
# (postproc/NOTES.md) are labelled placeholders (workflow/scripts/placeholder.py).


def figure_inputs(wc):
    sel = wfutil.FIGURES[wc.fig][1]
    if sel == "prep":
        return [f"results/{wc.profile}/beds/removal_curve.csv"]
    out = []
    for b, n, t in wfutil.figure_runs(config, wc.fig):
        out += run_inputs(b, n, t)
    if wc.fig == "21" and config["repose"]["enabled"]:   # measured theta_r (dry tilting tests)
        out += [f"results/{wc.profile}/repose/nu{wfutil.nu_tag(v)}/repose.json" for v in config["repose"]["nu0"]]
    return out


rule figure:
    input:
        figure_inputs,
        code=POSTPROC_CODE,
    output:
        multiext("results/{profile}/figures/fig{fig}", ".pdf", ".png", ".csv", ".json"),
    params:
        runs=lambda wc: [wfutil.run_dir(wc.profile, b, n, t) for b, n, t in wfutil.figure_runs(config, wc.fig)],
    log:
        "logs/{profile}/figures/fig{fig}.log",
    threads: 1
    resources:
        mem_mb=res("analyse", "mem_mb", 4000),
        runtime=res("analyse", "runtime", 30),
    script:
        "../scripts/figure.py"
