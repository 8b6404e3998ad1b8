# Avalanche run parameters of the paper (docs/physics.md sections 1-3, 5), exactly.
d_over_dx: 10            # lattice: dx = d_mean / 10
lattice_velocity: 3.0    # c = dx / dt_LBM [m/s] -> dt_LBM = 2.3e-5 s
H_f_extra_d: 10.0        # fluid top = bed surface + 10 d (docs/physics.md section 1 default), rounded up to whole dx
collision: TRT           # TRT, magic 3/16 (the project's default; the paper used BGK)
fluid: lbm               # lbm: the LBM fluid; none: a dry control (YADE only: no fluid, buoyant weight)
dry_drag: 0.0            # dry control only (fluid: none): a drag on every grain, x the mean drag of the bed at nu_0
                         # (immersed.yadescene.bed_drag_viscosity; 0: none)
base: grains             # grains: the bed's fixed grains; wall: a flat floor of the grains' material (dry control only)
interpolated: true       # linear interpolated bounce-back (BFL) on sphere links: measured, with
                         # half-way bounce-back a fluid node trapped between two grains in near
                         # contact reached 0.35 m/s (Mach 0.3) in a smoke dense bed at t = 15 ms
                         # (grains at 4e-4 m/s); with BFL the same run stays at Mach 0.028
radius_shift_dx: 0.0     # the fluid sees radius r + shift dx; 0.03 puts k within 2.6 % at d/dx 10 for half-way (any
                         # tau) and BFL at tau 0.518; BFL at tau 0.86 needs more (records/paper/checks/permeability)
links_per_node: false    # true: half-way links per node in the LBM kernel's sweep (needs interpolated: false;
                         # faster than the separate half-way pass: docs/performance.md)
pre_relax: true          # bring the bed to rest under this contact law before t = 0 (false: start the bed
                         # as given, e.g. another backend's relaxed t = 0 state: cases/README.md)
rho_f: 1000.0            # [kg/m3]
eta: 0.025               # [Pa s]
rho_s: 2600.0            # [kg/m3]
g: 9.81                  # [m/s2]
mu_s: 0.4                # friction grain-grain and grain-base
kn: 1.0e+6               # per-contact normal stiffness [N/m]
gamma_n: 0.57            # per-contact normal damping [N s/m] (restitution ~0.2)
kt_over_kn: 0.8
gamma_t: 0.0             # [N s/m]
dt_dem: 1.0e-7           # [s]
t_end: 1.5               # [s]
sample_grains: 1.0e-3    # [s]
sample_fluid: 1.0e-3     # [s]
sample_contacts: 1.0e-2  # [s]
checkpoint_every: 0.02    # [s] simulated time between checkpoints (the run reloads each one: exact resume)
progress_wall_s: 30      # wall seconds between progress lines
threads: 1               # OpenMP threads of the fluid (YADE: LBMFluidEngine.threads; its DEM runs with yade -j, default 1; LIGGGHTS: the whole process)
