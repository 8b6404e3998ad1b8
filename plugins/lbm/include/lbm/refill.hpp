// Refilling of nodes uncovered by a moving sphere: equilibrium at the mean density of the
// neighbouring (old) fluid nodes and the velocity of the sphere surface at the node.
#pragma once
#include <vector>

#include "lbm/lattice.hpp"
#include "lbm/particle_flagging.hpp"
#include "lbm/particles.hpp"

namespace lbm {

// `uncovered` lists nodes that were solid (owner = previous sphere) and are fluid now.
void refill_uncovered(Lattice& L, const SphereSet& spheres, const std::vector<ClearedNode>& uncovered);

// Excess mass (rho - rho0, lattice units) of the fluid at the nodes a flagging covered, summed per
// sphere (their owner now); called after the flagging, before anything writes those nodes.
void covered_excess_mass(const Lattice& L, const std::vector<std::size_t>& covered, std::size_t n_spheres,
                         std::vector<double>& mc);

// Mass balance of each sphere's moving footprint (after the refill): the nodes a sphere covers
// ahead hold compressed fluid (rho ~ 1.02 at u = 0.02 dx/dt) whose mass the covering drops, the
// nodes it uncovers behind are refilled at the local mean (~0.99), so without a balance a moving
// sphere is a mass sink (1.2e-4 of a closed 30^3 box in 400 steps; under an open top it sucks
// fluid in through a bed). The excess mass sum(rho_c - 1) of the covered nodes less that of the
// refilled ones, sum(rho_u - 1), is spread evenly, as rest-state mass (w_q dm: no momentum), over
// the refilled nodes of the sphere and the fluid neighbours of the nodes it covered. Only the
// excess is balanced: the footprint's node count itself changes by +-2 nodes from step to step
// (a whole node mass on a few nodes makes the fluid unstable), and averages out.
void balance_footprint_mass(Lattice& L, const std::vector<ClearedNode>& uncovered,
                            const std::vector<std::size_t>& covered, const std::vector<double>& mc);

}  // namespace lbm
