# smoke: CI. Tiny beds (cases/yade/profiles/smoke.yaml: L = 4 d, H_s = 6 d), two runs
# at 26 deg; everything should fit in <= 10 min on 2 cores. NOT physics.
profile: smoke
backends: [yade, liggghts]     # both backends on the same beds: figure S1
grid:
  - theta: 26
    nu0: [0.57, 0.62]
theta_main: 26
fig04: {loose: 0.57, dense: 0.62}
dense_nu0: 0.62
figures: all
figure_errors: placeholder     # 2 runs cannot support every fit: those figures become labelled placeholders
repose: {enabled: false}        # theta_r fitted (needs >= 2 angles: reported NaN here)
seed: 1
resources:
  prepare: {threads: 1, mem_mb: 1000, runtime: 10}
  run:     {threads: 1, mem_mb: 2000, runtime: 10}
  analyse: {threads: 1, mem_mb: 1000, runtime: 5}
