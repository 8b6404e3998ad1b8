# SLURM profile without a container image: every job runs in the environment snakemake
# runs in (the project runtime, `containers/run`, or an environment with YADE, LIGGGHTS,
# the built plugins and containers/requirements.txt installed), as on a cluster whose
# nodes share that environment:
#   snakemake --profile workflow/profiles/slurm-native --configfile workflow/config/paper.yaml
# Tested on a single-node SLURM started by tests/workflow/test_slurm_local.py.
# Site settings (account, partition) go in default-resources below or on the command line:
#   --default-resources slurm_account=<acct> slurm_partition=<part>   (or --slurm-no-account)
executor: slurm
jobs: 50                       # jobs queued at once
latency-wait: 60               # shared file systems lag
retries: 2                     # a run killed at its time limit resumes from its checkpoint
rerun-incomplete: true         # a job cut off by a crash of snakemake is redone (run: resumes)
keep-going: true
printshellcmds: true
# The jobs after the runs take seconds each: one SLURM job does all of them (a group),
# instead of one allocation per figure.
groups:
  - analyse_run=analysis
  - model_fit=analysis
  - figure=analysis
  - report=analysis
group-components:
  - analysis=1000
# The largest job, in cores: a group job stacks its jobs in series to ask for at most this
# many (else one core per figure), and no rule gets more threads. Set it to a node's cores
# (--cores N on the command line).
cores: 8
default-resources:
  runtime: 60                  # minutes; the rules set their own from config resources
  mem_mb: 4000
  # slurm_account: myaccount
  # slurm_partition: compute
