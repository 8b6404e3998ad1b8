// Per-node half-way bounce-back on the sphere links (FluidParams::links_per_node): the links of
// rows j0 .. j1 - 1 of z layer k, node by node. For a fluid node x next to sphere s (centre X,
// velocity V, angular velocity Omega; minimum image d = x - X), the wall of each link
// x -> x + c_q is at the link's midpoint x + c_q/2 (half-way bounce-back), where the wall
// moves with u_w = u_x + Omega x c_q/2, u_x = V + Omega x d the rigid velocity at x. Since
// c_q . (Omega x c_q) = 0, the moving-wall term needs only u_x:
//   f_qbar(x, t+1) = f*_q(x) - 6 w_q (c_q . u_x)        (the same value as at the true surface
// point x + qf c_q, which the separate pass uses: c_q . u_w does not depend on where along the
// link the wall is). Momentum exchange (momentum_exchange.hpp, with the reference pressure
// term): F_link = c_q (f*_q + f_qbar - 2 w_q) - u_w delta_q, delta_q = f*_q - f_qbar, torque
// (d + c_q/2) x F_link. Summed per node in closed form from five link sums,
//   S = sum c_q (f*_q + f_qbar - 2 w_q), D = sum delta_q, C = sum delta_q c_q,
//   M = sum delta_q c_q c_q^T:
//   F = S - D u_x - (Omega x C)/2,
//   T = d x F - (C x u_x)/2 - (Omega tr M - M Omega)/4,
// so that a link costs one load, one store and a few vector additions into the sums; the
// sphere's data are read once per node (again only where a node's links reach another sphere).
// The slots a link touches lie with the solid node, which no kernel update brings into the
// cache: the link nodes of the next row block are listed and their slots prefetched before the
// current block's links are applied (per thread, keyed by layer, first row and populations). Force and torque
// differ from the separate pass (wall point x + qf c_q) only by the wall velocity's
// Omega x (qf - 1/2) c_q and the lever arm's (qf - 1/2) c_q, terms of order delta u ~ w u^2.
// acc: Fx Fy Fz Tx Ty Tz per sphere (SphereLinkRows::kAcc apart), this thread's, in node order.
// Where it may run in the sweep: stream_collide.hpp (FusedLinks::same_rows).
#pragma once
#include "lbm/sphere_boundary.hpp"

namespace lbm {

// the variant for the instruction set kernel_isa() chose
void (*per_node_link_rows_fn())(const SphereLinkRows::Ctx& c, int k, int j0, int j1, double* acc);

}  // namespace lbm
