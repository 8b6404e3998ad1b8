# One job per figure: results/{profile}/figures/fig{NN}.{pdf,png,csv} (+ .json: status
# ok / placeholder / error, caption, inputs). Figures that postproc does not make yet
# (postproc.figures.FIGURES) are labelled placeholders (postproc/figures/placeholder.py).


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
