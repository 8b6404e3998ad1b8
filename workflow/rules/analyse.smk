# Per-run analysis (postproc observables): key numbers (JSON) and the time series (CSV).


rule analyse_run:
    input:
        lambda wc: run_inputs(wc.backend, wc.nu0, wc.theta),
        code=POSTPROC_CODE,
    output:
        json="results/{profile}/analysis/{backend}/nu{nu0}_th{theta}.json",
        ts="results/{profile}/analysis/{backend}/nu{nu0}_th{theta}.ts.csv",
    params:
        run_dir=lambda wc: wfutil.run_dir(wc.profile, wc.backend, wc.nu0, wc.theta),
    log:
        "logs/{profile}/analysis/{backend}/nu{nu0}_th{theta}.log",
    threads: 1
    resources:
        mem_mb=res("analyse", "mem_mb", 4000),
        runtime=res("analyse", "runtime", 30),
    script:
        "../scripts/analyse_run.py"
