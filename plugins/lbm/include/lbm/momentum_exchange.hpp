// Momentum exchange on one sphere link (Galilean-invariant form of Wen et al., 2014):
//   F_link = (c_q - u_w) f*_q(x) + (c_q + u_w) f_qbar(x, t+1)
// (reduces to Ladd's c_q (f*_q + f_qbar) for a wall at rest). Torque = r_b x F_link with r_b
// the boundary point relative to the sphere centre. Lattice units; force on the SPHERE.
//
// Reference pressure: the sum is taken with f - w_q rho0 in place of f on both populations,
// i.e. F_link -= 2 w_q rho0 c_q. Along every lattice line the fluid enters and leaves a
// body once each, so sum_links w_q c_q = 0 exactly for a body wetted all round: nothing
// changes for an isolated sphere. Where a sphere touches another solid (a grain in contact
// closer than ~dx, a fixed base grain, a wall), the lattice hides a patch of its surface of
// order dx^2 that the real contact does not; without the correction the reference pressure
// p0 = rho0 c_s^2 (3000 Pa at c = 3 m/s, against excess pressures of a few Pa) pushes on the
// wetted rest of the surface as if the hidden patch were a hole. Measured on the quick loose
// bed (328 grains resting on each other): the total vertical hydrodynamic force was -3.5x
// their buoyant weight before the correction (the bed could not fail at 26 deg).
#pragma once

namespace lbm {

inline void link_momentum(const double c[3], double w_q, const double uw[3], double fout, double fin,
                          const double rel[3], double F[3], double T[3]) {
  const double s = fout + fin - 2.0 * w_q, d = fout - fin;
  const double fx = c[0] * s - uw[0] * d;
  const double fy = c[1] * s - uw[1] * d;
  const double fz = c[2] * s - uw[2] * d;
  F[0] += fx;
  F[1] += fy;
  F[2] += fz;
  T[0] += rel[1] * fz - rel[2] * fy;
  T[1] += rel[2] * fx - rel[0] * fz;
  T[2] += rel[0] * fy - rel[1] * fx;
}

}  // namespace lbm
