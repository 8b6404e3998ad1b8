# results/{profile}/report.md: every figure (with its status), the fitted constants
# per backend, and the key numbers of every run.


rule report:
    input:
        figures=expand("results/{{profile}}/figures/fig{fig}.json", fig=FIGS),
        constants=expand("results/{{profile}}/analysis/{backend}/constants.json", backend=BACKENDS),
        runs=[f"results/{{profile}}/analysis/{b}/nu{n}_th{t}.json" for b in BACKENDS for n, t in wfutil.grid(config, b)],
        repose=[f"results/{{profile}}/repose/nu{wfutil.nu_tag(v)}/repose.json" for v in config["repose"].get("nu0", [])]
        if config["repose"]["enabled"] else [],
        scaling=[f"results/{{profile}}/scaling/nu{n}_th{t}.json" for n, t in wfutil.scaling_points(config)],
        dry=["results/{profile}/dry/controls.json"] if config["dry_controls"] else [],
    output:
        "results/{profile}/report.md",
    log:
        "logs/{profile}/report.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/report.py"
