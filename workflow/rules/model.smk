# Fitted constants of the continuum model (docs/physics.md section 7) per backend, from the per-run
# analysis: a, nu*, mu*(theta), s, theta_r, mean failure strain, loose/dense transition.


rule model_fit:
    input:
        runs=lambda wc: [f"results/{wc.profile}/analysis/{wc.backend}/nu{n}_th{t}.json" for n, t in wfutil.grid(config, wc.backend)],
        repose=lambda wc: [f"results/{wc.profile}/repose/nu{wfutil.nu_tag(v)}/repose.json"
                           for v in config["repose"].get("nu0", [])] if config["repose"]["enabled"] else [],
        code=POSTPROC_CODE,
    output:
        "results/{profile}/analysis/{backend}/constants.json",
    params:
        theta_main=config["theta_main"],
    log:
        "logs/{profile}/analysis/{backend}/constants.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/model_fit.py"
