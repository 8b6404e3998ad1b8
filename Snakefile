# Immersed granular avalanches: beds -> runs -> analysis -> model fits -> figures -> report.
#   snakemake -c2 --configfile workflow/config/quick.yaml          (local)
#   snakemake --profile workflow/profiles/slurm --configfile workflow/config/paper.yaml
# Documentation: workflow/README.md. Outputs: results/{profile}/...
import re
import shutil
import sys

from snakemake.utils import min_version

min_version("9.0")

if "profile" not in config:
    configfile: "workflow/config/smoke.yaml"


include: "workflow/rules/common.smk"   # config validation, constants, input and param functions


DEPLOY_APPTAINER = "apptainer" in str(workflow.deployment_settings.deployment_method).lower()

# Jobs run in the Apptainer image with --sdm apptainer (the SLURM profile). Snakemake
# demands the apptainer binary even for a dry run: a dry run on a machine without it
# (CI) plans the same jobs without the container directive.
# (workflow.dryrun is not known yet while the Snakefile is parsed: read the command line.)
DRYRUN = workflow.dryrun or any(a in ("--dry-run", "--dryrun") or re.fullmatch(r"-[A-Za-z]*n[A-Za-z]*", a)
                                for a in sys.argv[1:])
if shutil.which("apptainer") or shutil.which("singularity") or not (DRYRUN and DEPLOY_APPTAINER):
    container: config["container"]
else:
    print(f"note: no apptainer here: dry run planned without the container {config['container']}",
          file=sys.stderr)

wildcard_constraints:
    profile=PROFILE,
    backend="|".join(wfutil.KNOWN_BACKENDS),
    nu0=r"0\.\d{2,3}",
    theta=r"\d+(\.\d+)?",
    fig="|".join(wfutil.FIGURES),


include: "workflow/rules/prepare.smk"
include: "workflow/rules/run.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/model.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/scaling.smk"
include: "workflow/rules/dry.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        f"{R}/report.md",
