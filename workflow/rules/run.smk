# One avalanche run per (backend, nu0, theta) (docs/physics.md section 5). The YADE executable is $IMMERSED_YADE
# (default yade), read at run time so that changing it never invalidates finished runs. The backend script checkpoints
# itself; immersed/run_backend.py passes --resume when a checkpoint is in the
# run folder and checks that run.json (written last) says status "done". A finished
# run is never recomputed: its declared outputs exist and are newer than its bed.
# Only the four schema files are declared outputs, so the checkpoints (and VTK
# snapshots) survive a failed or killed job (snakemake deletes declared outputs only).


if not FROM_RECORDS:   # config inputs: records: the records are the inputs, nothing is simulated

    rule run:
        input:
            bed="results/{profile}/beds/bed_nu{nu0}.parquet",
            bedmeta="results/{profile}/beds/bed_nu{nu0}.json",
        output:
            expand("results/{{profile}}/{{backend}}/nu{{nu0}}_th{{theta}}/{f}", f=wfutil.RAW_FILES),
        params:
            out=lambda wc, output: os.path.dirname(output[0]),
            run_profile=RUN_PROFILE,
            physics=run_parameters,         # the run profile's values: a change reruns these runs
        log:
            "logs/{profile}/{backend}/nu{nu0}_th{theta}.log",
        threads: res("run", "threads", 1)
        resources:
            mem_mb=res("run", "mem_mb", 8000),
            runtime=res("run", "runtime", 1440),
        shell:
            "OMP_NUM_THREADS={threads} exec python -m immersed.run_backend --backend {wildcards.backend}"
            " --bed {input.bed} --profile {params.run_profile} --theta {wildcards.theta}"
            " --out {params.out} >> {log} 2>&1"
