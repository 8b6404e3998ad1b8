# Scaled run parameters for the README demo (every figure on a laptop).
# Scaling against paper.yaml:
#  - lattice NOT coarsened: d/dx = 10 as in the paper. Measured: at d/dx = 5 the fluid in
#    one-node gaps between grains in contact becomes unstable (Mach > 0.3 within ~4 ms
#    of settling), at d/dx = 10 the same packing stays at Mach < 0.01.
#  - contacts 100x softer (kn = 1e4 N/m): kappa = kn/(sigma_zz d) stays >= 1e4 for beds
#    up to H_s ~ 25 d; dt_DEM from the contact duration / 15; gamma_n scaled by
#    sqrt(kn/kn_paper) so the restitution (~0.2) is the paper's.
#  - shorter runs (t_end) and the smaller beds of the quick preparation profile.
d_over_dx: 10
lattice_velocity: 3.0
H_f_extra_d: 6.0
collision: TRT
fluid: lbm               # lbm: the LBM fluid; none: a dry control (YADE only: no fluid, buoyant weight)
dry_drag: 0.0            # dry control only (fluid: none): a drag on every grain, x the mean drag of the bed at nu_0
                         # (immersed.yadescene.bed_drag_viscosity; 0: none)
base: grains             # grains: the bed's fixed grains; wall: a flat floor of the grains' material (dry control only)
interpolated: true       # BFL: see paper.yaml (half-way bounce-back: trapped-node instability)
radius_shift_dx: 0.0     # the fluid sees radius r + shift dx; 0.03 puts k within 2.6 % at d/dx 10 for half-way (any
                         # tau) and BFL at tau 0.518; BFL at tau 0.86 needs more (records/paper/checks/permeability)
links_per_node: false    # see paper.yaml
pre_relax: true          # bring the bed to rest under this contact law before t = 0 (false: start the bed
                         # as given, e.g. another backend's relaxed t = 0 state: cases/README.md)
rho_f: 1000.0
eta: 0.025
rho_s: 2600.0
g: 9.81
mu_s: 0.4
kn: 1.0e+4
gamma_n: 0.057
kt_over_kn: 0.8
gamma_t: 0.0
dt_dem: 1.0e-6
t_end: 0.3
sample_grains: 2.0e-3
sample_fluid: 2.0e-3
sample_contacts: 2.0e-2
checkpoint_every: 0.01    # [s] simulated time between checkpoints
progress_wall_s: 15
threads: 1
