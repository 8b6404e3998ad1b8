# OpenFOAM-only parameters of the campaign profile (those of paper.yaml). The physical parameters (rho_f, eta,
# rho_s, g, mu_s, kn, gamma_n, kt_over_kn, gamma_t, dt_dem, t_end, sample_*, H_f_extra_d)
# are read from immersed/profiles/run/campaign.yaml: one source for every backend.
solver: DPMFoamLayered  # DPMFoamLayered (plugins/openfoam: void fraction averaged over the cell layers, each grain
                        # split by its sphere-slab volumes) or DPMFoam (the packaged v1912 solver: each grain's whole
                        # volume in the cell of its centre; blows up at paper size at the first face crossing)
tile: 1               # the periodic bed is tiled tile x tile in x, y (1: the bed itself)
cells_per_L: 2        # fluid cells across one bed period L (x and y): 3 d x 3 d cells on the 6 d paper section. With
                      # DPMFoamLayered the void fraction is the layer's, so a grain crossing between the two cells
                      # changes nothing; with solver DPMFoam set 1 (each crossing steps the fraction of both cells:
                      # cases/openfoam/README.md, 'Solid fraction steps'). One cell across costs ~4x per step
dz_d: 1.0             # fluid cell height / d_mean (z_top rounded up to whole cells)
poisson: 0.3          # Poisson ratio: sets G* and so the (overlap-dependent) tangential stiffness
mu_wall: 1.0          # friction of the flat floor under the base layer (> tan theta: no basal sliding)
dt_factor: 0.25       # time step (fluid and DEM) = dt_factor * dt_dem. v1912 damps the tangential
                      # contact with eta_T = eta_N (docs/physics.md section 2: gamma_t = 0), integrated explicitly: the
                      # grain rotation blew up within 33 steps at 0.5 dt_dem (smoke), stable at 0.25
length_unit: 0        # [m] length unit of the OpenFOAM case; 0: the unit that gives k_t/k_n =
                      # kt_over_kn at the reference overlap (README.md, "Contacts"); 1: SI metres
settle_time: 0.0      # [s] untilted settling before the tilt (the settled state is t = 0); 0: none
alphaMax: 0.99        # DPMFoam: fluid fraction >= 1 - alphaMax
mesh_L_x: 0.0         # [m] mesh size in x; 0: tile * L_x of the bed (a different value is refused)
mesh_L_y: 0.0         # [m] likewise in y
mesh_z_top: 0.0       # [m] top of the fluid; 0: z_base + H_s + H_f_extra_d d rounded up to whole cells
