# paper: docs/physics.md section 1 sizes (L ~ 6 d, H_s ~ 25 d -> N_s ~ 870..970). Stiffness scaled (kappa >= 1e4).
# One grain is a step of ~0.0007 in nu; H_s is tuned by at most 0.5 d per bed.
#
L_d: 6.0              # cell side L / d_mean (square section, periodic x, y)
H_s_d: 25.0           # nominal bed thickness above z_base, / d_mean
H_s_tol_d: 0.5        # H_s may move by this much (in d) per bed to hit nu_0
margin_d: 5.0         # packing height dropped above z_base + H_s (room for compaction)
d_mean: 6.9e-4        # [m] docs/physics.md section 1
d_ratio: 1.33         # d_max / d_min, diameters uniform in [d_min, d_max]
rho_s: 2600.0         # [kg/m3]
g: 9.81               # [m/s2], dry preparation, no buoyancy
mu_s: 0.4             # friction after the drop, grain-grain and grain-base
kn: 3.0e+3            # per-contact k_n [N/m] (paper 1e6), scaled: kappa checked >= kappa_min
kt_over_kn: 0.8
kn_paper: 1.0e+6      # gamma_n = gamma_n_paper sqrt(kn / kn_paper): same restitution as the paper
gamma_n_paper: 0.57
kappa_min: 1.0e+4
dt_per_contact: 15    # dt = contact duration of the lightest pair / 15 (paper: ~12-15)
damping_drop: 0.0     # NewtonIntegrator damping during the frictionless drop (0: denser, cases/README.md)
damping_relax: 0.2    # ... during the relaxations after friction is on
base_area_fraction: 0.80
gas_spacing: 1.05     # initial gas: jittered cubic lattice, spacing 1.05 d_max
nu_guess: 0.62        # sizes the drop
relax_tol: 0.02       # equilibrium: max unbalanced-force ratio
check_every: 100
relax_min_steps: 200
relax_max_steps: 20000
drop_max_steps: 600000
drop_min_time: 0.60    # [s] the drop lasts at least this long (compaction continues after the fall)
drop_tol: 0.03        # the frictionless drop ends when the MEAN unbalanced ratio < drop_tol (a
                      # frictionless packing keeps shuffling; friction on + relax_tol follows)
nu_stop: 0.555
max_removals: 1500
nu_range: [0.50, 0.66]
nu_default: [0.56, 0.57, 0.58, 0.59, 0.60, 0.61, 0.62, 0.63]
nu_accuracy: 0.001
nu_tolerance: 0.003
