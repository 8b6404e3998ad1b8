# Dry controls (postproc.dry): each config.dry_controls record (a YADE run without fluid, tilted
# at once like the immersed runs) classified avalanches / stands: results/{profile}/dry/controls.{json,csv},
# read by the report (beside the immersed outcome of the same bed and angle).


rule dry_controls:
    input:
        [f"{d}/{f}" for d in config["dry_controls"] for f in ("run.json", "timeseries.csv")],
        code=POSTPROC_CODE,
    output:
        multiext("results/{profile}/dry/controls", ".json", ".csv"),
    params:
        runs=config["dry_controls"],
        out=lambda wc: f"results/{wc.profile}/dry/controls",
    log:
        "logs/{profile}/dry/controls.log",
    threads: 1
    resources:
        mem_mb=res("analyse", "mem_mb", 2000),
        runtime=res("analyse", "runtime", 10),
    shell:
        "python -m postproc.dry {params.runs} --out {params.out} > {log} 2>&1"
