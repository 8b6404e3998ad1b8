#include "lbm/sphere_boundary.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "lbm/bounce_back_sphere.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/interpolated_bounce_back.hpp"
#include "lbm/momentum_exchange.hpp"

namespace lbm {

namespace {
// All links of the fluid nodes of row (j, k); acc: Fx Fy Fz Tx Ty Tz per sphere (this thread).
// Two stages per block of nodes: the links are listed (node, q) first, then evaluated in a
// loop without data-dependent branches, so that consecutive links overlap in the pipeline.
inline void apply_row(const SphereLinkRows::Ctx& c, int j, int k, double* __restrict__ acc) {
  using namespace d3q19;
  constexpr int kBlock = 64;
  const Geometry& g = *c.g;
  double* __restrict__ f = c.f;
  const std::size_t base = g.idx(0, j, k);
  const double pz = k + 0.5, py = j + 0.5;
  const std::uint32_t* mk = c.mk + base;
  std::uint16_t li[kBlock * 18];
  std::uint8_t lq[kBlock * 18];
  for (int i0 = 0; i0 < g.nx; i0 += kBlock) {
    const int i1 = std::min(g.nx, i0 + kBlock);
    int nl = 0;
    for (int i = i0; i < i1; ++i) {
      const std::uint32_t m = mk[i];
      if (!m) continue;
      for (int q = 1; q < Q; ++q) {  // branch-free listing
        li[nl] = std::uint16_t(i);
        lq[nl] = std::uint8_t(q);
        nl += int((m >> q) & 1u);
      }
    }
    // the populations at x (direction q) are not yet in cache when the links run ahead of
    // the kernel (the kernel reads them for the rows j + c_y, k + c_z): prefetch the block
    const Slots& SL = c.slots;
    for (int l = 0; l < nl; ++l) {
      const int q = lq[l];
      const long x = long(base) + li[l];
      __builtin_prefetch(f + x + SL.post[q]);
      if (c.interpolated) {
        __builtin_prefetch(f + x + SL.post[opp[q]]);
        __builtin_prefetch(f + x - g.off[q] + SL.post[q]);
      }
      __builtin_prefetch(f + x + SL.pull[opp[q]], 1);
    }
    int cur_i = -1, cur_s = -1;  // (node, sphere) of the cached relative position
    const Sphere* Sp = c.sph;
    double d[3] = {0, 0, 0}, rr = 0.0;  // node - centre (minimum image), |d|^2 - r^2
    for (int l = 0; l < nl; ++l) {
      const int i = li[l], q = lq[l];
      const std::size_t x = base + i;
      const int qb = opp[q];
      const long oq = g.off[q];
      const int s = c.own[x + oq];  // owner of the solid node
      if (s != cur_s || i != cur_i) {
        cur_s = s;
        cur_i = i;
        Sp = c.sph + s;
        const double pn[3] = {i + 0.5, py, pz};
        for (int a = 0; a < 3; ++a) {  // minimum image (centres are wrapped into the box)
          d[a] = pn[a] - Sp->x[a];
          if (c.per[a]) d[a] += (d[a] < -c.hL[a] ? c.Ln[a] : 0.0) - (d[a] > c.hL[a] ? c.Ln[a] : 0.0);
        }
        rr = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - Sp->r * Sp->r;
      }
      const Sphere& S = *Sp;
      // link fraction: first crossing of x + t c_q with the sphere surface (|c_q|^2 = 1 or 2)
      const double c3[3] = {double(cx[q]), double(cy[q]), double(cz[q])};
      const bool face = q <= 6;
      const double dc = d[0] * c3[0] + d[1] * c3[1] + d[2] * c3[2];
      double disc = dc * dc - (face ? 1.0 : 2.0) * rr;
      disc = disc < 0 ? 0 : disc;
      double qf = (-dc - std::sqrt(disc)) * (face ? 1.0 : 0.5);
      qf = qf > 1e-6 ? qf : 1e-6;  // also catches NaN
      qf = qf > 1.0 ? 1.0 : qf;
      const double rel[3] = {d[0] + qf * c3[0], d[1] + qf * c3[1], d[2] + qf * c3[2]};
      double uw[3];
      if (S.fixed) {
        uw[0] = uw[1] = uw[2] = 0.0;
      } else {
        uw[0] = S.v[0] + S.w[1] * rel[2] - S.w[2] * rel[1];
        uw[1] = S.v[1] + S.w[2] * rel[0] - S.w[0] * rel[2];
        uw[2] = S.v[2] + S.w[0] * rel[1] - S.w[1] * rel[0];
      }
      const double cu = c3[0] * uw[0] + c3[1] * uw[1] + c3[2] * uw[2];
      const double fq = f[long(x) + SL.post[q]];  // f*_q(x)
      const double fbb = fq - 6.0 * w[q] * cu;  // half-way bounce-back (bounce_back_incoming)
      double fin = fbb;
      if (c.interpolated) {
        // BFL (interpolated_bounce_back.hpp, same expressions), evaluated without branches
        const double fqb = f[long(x) + SL.post[qb]];      // f*_qbar(x)
        const double fxm = f[long(x) - oq + SL.post[q]];  // f*_q(x - c_q) (a valid slot; used if fluid)
        const double i2q = 0.5 / qf;
        const double hi = i2q * (fq - 6.0 * w[q] * cu) + (2.0 * qf - 1.0) * i2q * fqb;
        const double lo = 2.0 * qf * fq + (1.0 - 2.0 * qf) * fxm - 6.0 * w[q] * cu;
        const bool low_ok = c.own[x - oq] == -1;  // x - c_q is a fluid node
        const double flo = low_ok ? lo : fbb;
        fin = qf >= 0.5 ? hi : flo;
      }
      f[long(x) + SL.pull[qb]] = fin;  // slot pulled by x along qbar
      // momentum exchange (momentum_exchange.hpp), force on the sphere, less the reference
      // pressure's share 2 w_q rho0 c_q (rho0 = 1): exactly zero summed over a sphere wetted
      // all round, it removes the push of p0 on surface hidden by a contact (see there)
      const double sm = fq + fin - 2.0 * w[q], df = fq - fin;
      const double fx = c3[0] * sm - uw[0] * df, fy = c3[1] * sm - uw[1] * df, fz = c3[2] * sm - uw[2] * df;
      double* A = acc + 6 * s;
      A[0] += fx;
      A[1] += fy;
      A[2] += fz;
      A[3] += rel[1] * fz - rel[2] * fy;
      A[4] += rel[2] * fx - rel[0] * fz;
      A[5] += rel[0] * fy - rel[1] * fx;
    }
  }
}
}  // namespace

void SphereLinkRows::setup(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask,
                           bool interpolated, std::vector<double>& work_, int nthreads) {
  const Geometry& g = L.g;
  ns = spheres.size();
  active = ns > 0 && mask.size() == g.N;
  c.f = L.fA.data();
  c.own = L.owner.data();
  c.mk = mask.data();
  c.sph = spheres.data();
  c.g = &g;
  c.N = g.N;
  c.interpolated = interpolated;
  c.slots = L.slots();
  for (int a = 0; a < 3; ++a) {
    c.per[a] = g.periodic[a];
    c.Ln[a] = g.n(a);
    c.iLn[a] = 1.0 / g.n(a);
    c.hL[a] = 0.5 * g.n(a);
  }
  nt = nthreads < 1 ? 1 : nthreads;
  work_.resize(std::size_t(nt) * (6 * ns + 8));
  work = work_.data();
  std::fill(work_.begin(), work_.end(), 0.0);
}

void SphereLinkRows::row(int j, int k, int tid) const {
  if (!active) return;
  apply_row(c, j, k, work + std::size_t(tid) * (6 * ns + 8));
}

void SphereLinkRows::finish(std::vector<double>& F, std::vector<double>& T, double* bc_seconds) const {
  F.assign(3 * ns, 0.0);
  T.assign(3 * ns, 0.0);
  double tsum = 0.0;
  for (int t = 0; t < nt; ++t) {
    const double* acc = work + std::size_t(t) * (6 * ns + 8);
    for (std::size_t s = 0; s < ns; ++s)
      for (int a = 0; a < 3; ++a) {
        F[3 * s + a] += acc[6 * s + a];
        T[3 * s + a] += acc[6 * s + 3 + a];
      }
    tsum += acc[6 * ns];
  }
  if (bc_seconds) *bc_seconds = tsum / nt;
}

void apply_sphere_links(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask,
                        bool interpolated, std::vector<double>& F, std::vector<double>& T, std::vector<double>& work) {
  const Geometry& g = L.g;
  SphereLinkRows R;
  const int nt = omp_get_max_threads();
  R.setup(L, spheres, mask, interpolated, work, nt);
  if (R.active) {
#pragma omp parallel for schedule(static, 2) num_threads(nt) if (g.interior() >= 32768)
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j) R.row(j, k, omp_get_thread_num());
  }
  R.finish(F, T, nullptr);
}

}  // namespace lbm
