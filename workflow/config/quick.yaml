# quick: the README demo. Every figure from a reduced grid (3 angles so that the
# theta fits, Eqs. 41/42, have something to fit); immersed/profiles/prepare/quick.yaml sizes it.
profile: quick
backends: [yade]
grid:
  - theta: 26
    nu0: [0.57, 0.59, 0.61, 0.63]
  - theta: 24
    nu0: [0.61, 0.63]
  - theta: 28
    nu0: [0.61, 0.63]
theta_main: 26
fig04: {loose: 0.57, dense: 0.63}
dense_nu0: 0.63
figures: all
figure_errors: placeholder
repose:                         # dry tilting tests of a loose and a dense bed (cases/yade/repose.py)
  enabled: true
  nu0: [0.57, 0.63]
seed: 1
resources:
  prepare: {threads: 1, mem_mb: 2000, runtime: 60}
  run:     {threads: 1, mem_mb: 4000, runtime: 120}
  repose:  {threads: 1, mem_mb: 2000, runtime: 30}
  analyse: {threads: 1, mem_mb: 2000, runtime: 10}
