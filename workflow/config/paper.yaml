# paper: the grid of docs/physics.md section 5 / Mutabaruka et al. 2014 at paper size
# (immersed/profiles/prepare/paper.yaml): nu0 0.56..0.63 at 26 deg, dense 0.60..0.63 also
# at 24 and 28 deg = 16 runs per backend. theta_r from dry tilting tests (repose.py).
profile: paper                  # the paper's preparation (beds L = 6 d, H_s = 25 d)
run_profile: campaign           # the campaign's runs: quick contacts, eta/10, c 6, r + 0.03 dx (immersed/profiles/run/campaign.yaml)
backends: [yade]
grid:
  - theta: 26
    nu0: [0.56, 0.57, 0.58, 0.59, 0.60, 0.61, 0.62, 0.63]
  - theta: 24
    nu0: [0.60, 0.61, 0.62, 0.63]
  - theta: 28
    nu0: [0.60, 0.61, 0.62, 0.63]
theta_main: 26
fig04: {loose: 0.57, dense: 0.63}
dense_nu0: 0.63
figures: all
figure_errors: fail             # the paper grid must support every implemented figure
repose:
  enabled: true
  nu0: [0.56, 0.60, 0.63]
seed: 1
resources:
  prepare: {threads: 1, mem_mb: 8000, runtime: 1440}
  run:     {threads: 4, mem_mb: 16000, runtime: 2880}
  repose:  {threads: 1, mem_mb: 4000, runtime: 720}
  analyse: {threads: 1, mem_mb: 8000, runtime: 60}
