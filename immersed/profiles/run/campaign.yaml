# Run parameters of the paper campaign (workflow/config/paper.yaml: run_profile campaign) on
# the paper's beds (prepare profile paper). Against paper.yaml:
#  - contacts as in quick.yaml (kn = 1e4 N/m, kappa >= 1e4 on beds up to H_s ~ 25 d; dt_DEM
#    1e-6 s; restitution as the paper's), ~2.7x cheaper than the paper's kn = 1e6 N/m (dt_DEM
#    1e-7 s); on the dense 0.63 bed's first 0.1 s kn = 1e6 gives the same strain within 9 %
#    and nu change within 3 %, a first slip 52 % faster under a 49 % deeper suction
#    (records/paper/checks, postproc/checks.py);
#  - viscosity eta/10 (0.0025 Pa s): the paper's own Eqs. 30 and 35 put the failure of a
#    dense bed at ~10-20 s at its viscosity, beyond any budget here; the creep time scale
#    t_c of Eq. 30 is proportional to eta, so the runs are compared on t/t_c (the scaling is
#    checked on the 0.59 bed at eta/20 and eta/5, the 0.60 bed at eta/20 and the 0.63 bed at
#    eta/5: records/paper/scaling, the report's "Viscosity scaling" section);
#  - lattice velocity 6 m/s (tau 0.518 at eta/10): the fluid's bulk modulus rho c^2/3 is
#    12,000 Pa against suctions of 50-90 Pa; at c = 3 m/s (3,000 Pa) the dense 0.63 bed's
#    early base suction is 16 % weaker (-12.6 against -15.0 Pa; records/paper/checks);
#  - hydrodynamic radius r + 0.03 dx: at d/dx 10 it puts the permeability of the
#    project's packings within 2.6 % of the converged lattice value (BFL at tau 0.518;
#    records/paper/checks/permeability);
#  - t_end 2 s, long enough for the dense beds' creep and failure at eta/10 (or a stated cap).
d_over_dx: 10
lattice_velocity: 6.0
H_f_extra_d: 6.0
collision: TRT
fluid: lbm               # lbm: the LBM fluid; none: a dry control (YADE only: no fluid, buoyant weight)
dry_drag: 0.0            # dry control only (fluid: none): a drag on every grain, x the mean drag of the bed at nu_0
                         # (immersed.yadescene.bed_drag_viscosity; 0: none)
base: grains             # grains: the bed's fixed grains; wall: a flat floor of the grains' material (dry control only)
interpolated: true       # BFL: see paper.yaml (half-way bounce-back: trapped-node instability)
radius_shift_dx: 0.03    # hydrodynamic radius r + 0.03 dx (see the head of this file)
links_per_node: false    # see paper.yaml
pre_relax: true          # bring the bed to rest under this contact law before t = 0 (false: start the bed
                         # as given, e.g. another backend's relaxed t = 0 state: cases/README.md)
rho_f: 1000.0
eta: 0.0025             # eta/10 (see the head of this file)
rho_s: 2600.0
g: 9.81
mu_s: 0.4
kn: 1.0e+4
gamma_n: 0.057
kt_over_kn: 0.8
gamma_t: 0.0
dt_dem: 1.0e-6
t_end: 2.0
sample_grains: 2.0e-3
sample_fluid: 2.0e-3
sample_contacts: 2.0e-2
checkpoint_every: 0.02    # [s] simulated time between checkpoints
progress_wall_s: 15
threads: 1
