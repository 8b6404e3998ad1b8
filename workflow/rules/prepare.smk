# Dry bed preparation (docs/physics.md section 4): ONE YADE job per profile writes every bed of the grid
# (the beds are states of the same removal sequence) and the removal curve (Fig. 2).
# The beds are backend independent: results/{profile}/beds/.


if not FROM_RECORDS:   # config inputs: records: the records are the inputs, nothing is simulated

    rule prepare:
        output:
            beds=expand("results/{{profile}}/beds/bed_nu{nu0}.{ext}", nu0=wfutil.beds(config),
                        ext=["parquet", "json"]),
            curve="results/{profile}/beds/removal_curve.csv",
        params:
            nu0=" ".join(wfutil.beds(config)),
            seed=config["seed"],
            out=lambda wc, output: os.path.dirname(output.curve),
            profile=prepare_parameters,     # the preparation profile's values: a change re-prepares
        log:
            "logs/{profile}/prepare.log",
        threads: res("prepare", "threads", 1)
        resources:
            mem_mb=res("prepare", "mem_mb", 4000),
            runtime=res("prepare", "runtime", 120),
        shell:
            "OMP_NUM_THREADS={threads} ${{IMMERSED_YADE:-yade}} -n -x cases/yade/prepare.py --profile {wildcards.profile}"
            " --out {params.out} --nu0 {params.nu0} --seed {params.seed} > {log} 2>&1"


    # Angle of repose theta_r of a bed by a dry tilting test (docs/physics.md section 7, Eq. 41), optional
    # (config repose.enabled); without it theta_r is fitted (model rule).
    rule repose:
        input:
            bed="results/{profile}/beds/bed_nu{nu0}.parquet",
        output:
            "results/{profile}/repose/nu{nu0}/repose.json",
        params:
            run_profile=RUN_PROFILE,
            physics=repose_parameters,      # the YADE run profile's values (contact law, time step)
        log:
            "logs/{profile}/repose/nu{nu0}.log",
        threads: res("repose", "threads", 1)
        resources:
            mem_mb=res("repose", "mem_mb", 4000),
            runtime=res("repose", "runtime", 240),
        shell:
            "OMP_NUM_THREADS={threads} ${{IMMERSED_YADE:-yade}} -n -x cases/yade/repose.py --bed {input.bed}"
            " --profile {params.run_profile} --out $(dirname {output}) > {log} 2>&1"
