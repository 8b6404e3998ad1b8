# Numerical checks of the production set-up: each check record against the run it differs
# from in one numerical choice (python -m postproc.checks; make paper-figures).
- check: nu0.63_th26_eta0.0025_c3
  baseline: nu0.63_th26_eta0.0025_c6
  what: fluid compressibility (lattice velocity 3 vs 6 m/s)
- check: nu0.63_th26_eta0.0025_c3_dx14
  baseline: nu0.63_th26_eta0.0025_c3
  what: resolution (d/dx 14 vs 10)
- check: nu0.63_th26_eta0.0025_c6_rs0.03_kn1e6
  baseline: ../grid/nu0.63_th26_eta0.0025_c6_rs0.03
  what: contact stiffness (the paper's kn 1e6 N/m vs 1e4 N/m)
- check: nu0.63_th26_eta0.0025_c6_rs0.03_notanhist
  baseline: ../grid/nu0.63_th26_eta0.0025_c6_rs0.03
  what: tangential contact history at t = 0 (none, as LIGGGHTS starts for S1, the run's own t = 0 bed with pre_relax false, vs the relaxation's)
- check: nu0.63_th26_eta0.0025_c6_rs0.03_notanhist_knpert
  baseline: nu0.63_th26_eta0.0025_c6_rs0.03_notanhist
  what: sensitivity of the first slip to a perturbation (kn x (1 + 1e-10), YADE, same t = 0 state)
- check: nu0.63_th26_eta0.0025_c6_rs0.03_liggghts_knpert
  baseline: ../liggghts/nu0.63_th26_eta0.0025_c6_rs0.03
  what: sensitivity of the first slip to a perturbation (kn x (1 + 1e-10), LIGGGHTS, same t = 0 state)
