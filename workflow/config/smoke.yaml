# smoke: CI. Tiny beds (immersed/profiles/prepare/smoke.yaml: L = 4 d, H_s = 6 d), two runs
# at 26 deg and the dense one at 28 deg too (two angles: Eqs. 41/42, Fig. 21), per backend;
# everything should fit in <= 10 min on 2 cores. NOT physics.
profile: smoke
backends: [yade, liggghts]     # both backends on the same beds: figure S1
grid:
  - theta: 26
    nu0: [0.57, 0.62]
  - theta: 28
    nu0: [0.62]
theta_main: 26
fig04: {loose: 0.57, dense: 0.62}
dense_nu0: 0.62
figures: all
figure_errors: placeholder     # a fit the runs cannot support: that figure becomes a labelled placeholder
repose: {enabled: false}        # theta_r fitted from Eq. 41 with mu*(theta_r) = tan theta_r (2 angles)
seed: 1
resources:
  prepare: {threads: 1, mem_mb: 1000, runtime: 10}
  run:     {threads: 1, mem_mb: 2000, runtime: 10}
  analyse: {threads: 1, mem_mb: 1000, runtime: 5}
