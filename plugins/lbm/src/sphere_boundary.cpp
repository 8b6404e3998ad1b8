#include "lbm/sphere_boundary.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "lbm/bounce_back_sphere.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/interpolated_bounce_back.hpp"
#include "lbm/kernel_isa.hpp"
#include "lbm/momentum_exchange.hpp"

namespace lbm {

namespace {
// All links of the fluid nodes of row (j, k); acc: Fx Fy Fz Tx Ty Tz per sphere (this thread).
// Stages per block of nodes: (1) the links are listed (node, q); then per batch of 64 links
// (2a) the owners, sphere data and populations are gathered into contiguous arrays, (2b) every
// link is evaluated in a loop without branches (SIMD, one lane per link), (3) the bounced
// populations are stored and the momentum exchanged is summed per sphere, in link order
// (deterministic). With BFL each link's incoming population is lowered by its sphere's mass
// shift (bfl_mass_balance.hpp) and the excess over half-way and the link count are summed per
// sphere. Stage 2 only reads slots that no link writes (f*_q at fluid nodes; the
// value read at a solid x - c_q is discarded), so the split changes no result.
template <int kBlock, bool interp>
LBM_INLINE void apply_row_impl(const SphereLinkRows::Ctx& c, int j, int k, double* __restrict__ acc) {
  constexpr int kA = SphereLinkRows::kAcc;
  using namespace d3q19;
  const Geometry& g = *c.g;
  const pop_t* __restrict__ f = c.f;
  pop_t* __restrict__ fw = c.f;
  const std::int32_t* __restrict__ own = c.own;
  const SphereLinkRows::Tab& T = c.tab;
  const SphereLinkRows::SoA& S = c.soa;
  const long base = long(g.idx(0, j, k));
  const double pz = k + 0.5, py = j + 0.5;
  const std::uint32_t* mk = c.mk + base;
  constexpr int kMax = kBlock * 18;
  std::int32_t li[kMax];
  std::uint8_t lq[kMax];
  const double inf = __builtin_inf();
  const double hw0 = c.per[0] ? c.hL[0] : inf, hw1 = c.per[1] ? c.hL[1] : inf, hw2 = c.per[2] ? c.hL[2] : inf;
  const double L0 = c.Ln[0], L1 = c.Ln[1], L2 = c.Ln[2];
  constexpr int kB = 64;  // links per batch of the SIMD stage
  // inputs of the SIMD stage (contiguous per batch) and its outputs
  alignas(64) double D0[kB], D1[kB], D2[kB], R2[kB], C0[kB], C1[kB], C2[kB], CC[kB], ICC[kB], W6[kB], W2[kB];
  alignas(64) double VX[kB], VY[kB], VZ[kB], WX[kB], WY[kB], WZ[kB], FQ[kB], FQB[kB], FXM[kB], LOW[kB];
  alignas(64) double SH[kB], OD[kB];
  alignas(64) double OF[kB], OX[kB], OY[kB], OZ[kB], TX[kB], TY[kB], TZ[kB];
  std::int32_t ls[kB];
  long lw[kB];
  for (int i0 = 0; i0 < g.nx; i0 += kBlock) {
    const int i1 = std::min(g.nx, i0 + kBlock);
    int nl = 0;
    for (int i = i0; i < i1; ++i) {  // (1) branch-free listing
      const std::uint32_t m = mk[i];
      if (!m) continue;
      for (int q = 1; q < Q; ++q) {
        li[nl] = i;
        lq[nl] = std::uint8_t(q);
        nl += int((m >> q) & 1u);
      }
    }
    for (int l0 = 0; l0 < nl; l0 += kB) {
      const int nb = std::min(kB, nl - l0);
      // (2a) gathers: owner, sphere data, populations, per-direction constants
      for (int b = 0; b < nb; ++b) {
        const int i = li[l0 + b], q = lq[l0 + b];
        const long x = base + i;
        const long oq = T.off[q];
        const int s = own[x + oq];  // owner of the solid node
        ls[b] = s;
        lw[b] = x + T.pullb[q];  // slot pulled by x along qbar
        D0[b] = (i + 0.5) - S.x[s];
        D1[b] = py - S.y[s];
        D2[b] = pz - S.z[s];
        R2[b] = S.r2[s];
        VX[b] = S.vx[s];
        VY[b] = S.vy[s];
        VZ[b] = S.vz[s];
        WX[b] = S.wx[s];
        WY[b] = S.wy[s];
        WZ[b] = S.wz[s];
        C0[b] = T.cx[q];
        C1[b] = T.cy[q];
        C2[b] = T.cz[q];
        CC[b] = T.cc[q];
        ICC[b] = T.icc[q];
        W6[b] = T.w6[q];
        W2[b] = T.w2[q];
        FQ[b] = pop_get(f, x + T.post[q], q);  // f*_q(x)
        if constexpr (interp) {
          FQB[b] = pop_get(f, x + T.postb[q], q);     // f*_qbar(x) (w_qbar = w_q)
          FXM[b] = pop_get(f, x - oq + T.post[q], q);  // f*_q(x - c_q) (a valid slot; used if fluid)
          LOW[b] = own[x - oq] == -1 ? 1.0 : 0.0;  // x - c_q is a fluid node
          SH[b] = S.shift[s];
        }
      }
      // (2b) arithmetic, one SIMD lane per link, no branches
#pragma omp simd
      for (int b = 0; b < nb; ++b) {
        // node - centre, minimum image (hw = L/2 along periodic axes, +inf along the others)
        double d0 = D0[b], d1 = D1[b], d2 = D2[b];
        d0 += (d0 < -hw0 ? L0 : 0.0) - (d0 > hw0 ? L0 : 0.0);
        d1 += (d1 < -hw1 ? L1 : 0.0) - (d1 > hw1 ? L1 : 0.0);
        d2 += (d2 < -hw2 ? L2 : 0.0) - (d2 > hw2 ? L2 : 0.0);
        const double rr = d0 * d0 + d1 * d1 + d2 * d2 - R2[b];
        // link fraction: first crossing of x + t c_q with the sphere surface (|c_q|^2 = 1 or 2)
        const double c0 = C0[b], c1 = C1[b], c2 = C2[b];
        const double dc = d0 * c0 + d1 * c1 + d2 * c2;
        double disc = dc * dc - CC[b] * rr;
        disc = disc < 0 ? 0 : disc;
        double qf = (-dc - std::sqrt(disc)) * ICC[b];
        qf = qf > 1e-6 ? qf : 1e-6;  // also catches NaN
        qf = qf > 1.0 ? 1.0 : qf;
        const double r0 = d0 + qf * c0, r1 = d1 + qf * c1, r2 = d2 + qf * c2;  // boundary point - centre
        // wall velocity (zero for fixed spheres: their v, w are stored as zero)
        const double u0 = VX[b] + WY[b] * r2 - WZ[b] * r1;
        const double u1 = VY[b] + WZ[b] * r0 - WX[b] * r2;
        const double u2 = VZ[b] + WX[b] * r1 - WY[b] * r0;
        const double cu = c0 * u0 + c1 * u1 + c2 * u2;
        const double fq = FQ[b];
        const double fbb = fq - W6[b] * cu;  // half-way bounce-back (bounce_back_incoming)
        double fin = fbb;
        if constexpr (interp) {
          // BFL (interpolated_bounce_back.hpp, same expressions)
          const double i2q = 0.5 / qf;
          const double hi = i2q * (fq - W6[b] * cu) + (2.0 * qf - 1.0) * i2q * FQB[b];
          const double lo = 2.0 * qf * fq + (1.0 - 2.0 * qf) * FXM[b] - W6[b] * cu;
          const double flo = LOW[b] != 0.0 ? lo : fbb;
          fin = qf >= 0.5 ? hi : flo;
          OD[b] = fin - fbb;  // BFL's mass excess over half-way on this link
          fin -= SH[b];       // less the sphere's share of the excess not yet taken out
        }
        // momentum exchange (momentum_exchange.hpp), force on the sphere, less the reference
        // pressure's share 2 w_q rho0 c_q (rho0 = 1): exactly zero summed over a sphere wetted
        // all round, it removes the push of p0 on surface hidden by a contact (see there)
        const double sm = fq + fin - W2[b], df = fq - fin;
        const double fx = c0 * sm - u0 * df, fy = c1 * sm - u1 * df, fz = c2 * sm - u2 * df;
        OF[b] = fin;
        OX[b] = fx;
        OY[b] = fy;
        OZ[b] = fz;
        TX[b] = r1 * fz - r2 * fy;
        TY[b] = r2 * fx - r0 * fz;
        TZ[b] = r0 * fy - r1 * fx;
      }
      // (3) stores and sums per sphere, in link order
      for (int b = 0; b < nb; ++b) {
        pop_set(fw, lw[b], lq[l0 + b], OF[b]);
        double* A = acc + kA * ls[b];
        A[0] += OX[b];
        A[1] += OY[b];
        A[2] += OZ[b];
        A[3] += TX[b];
        A[4] += TY[b];
        A[5] += TZ[b];
        if constexpr (interp) {
          A[6] += OD[b];
          A[7] += 1.0;
        }
      }
    }
  }
}
// compiled for each instruction set (as the bulk kernel, kernel_isa.hpp)
__attribute__((target("arch=x86-64-v4"))) void apply_row_v4(const SphereLinkRows::Ctx& c, int j, int k, double* acc) {
  if (c.interpolated) apply_row_impl<64, true>(c, j, k, acc);
  else apply_row_impl<64, false>(c, j, k, acc);
}
__attribute__((target("arch=x86-64-v3"))) void apply_row_v3(const SphereLinkRows::Ctx& c, int j, int k, double* acc) {
  if (c.interpolated) apply_row_impl<64, true>(c, j, k, acc);
  else apply_row_impl<64, false>(c, j, k, acc);
}
void apply_row_v2(const SphereLinkRows::Ctx& c, int j, int k, double* acc) {
  if (c.interpolated) apply_row_impl<64, true>(c, j, k, acc);
  else apply_row_impl<64, false>(c, j, k, acc);
}
}  // namespace

void SphereLinkRows::setup(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask,
                           bool interpolated, const double* bfl_shift, std::vector<double>& work_, int nthreads) {
  const Geometry& g = L.g;
  ns = spheres.size();
  active = ns > 0 && mask.size() == g.N;
  c.f = L.fA.data();
  c.own = L.owner.data();
  c.mk = mask.data();
  c.g = &g;
  c.interpolated = interpolated;
  const Slots SL = L.slots();  // AA layout of the populations at the time of setup
  for (int q = 0; q < d3q19::Q; ++q) {
    using namespace d3q19;
    Tab& T = c.tab;
    T.off[q] = g.off[q];
    T.post[q] = SL.post[q];
    T.postb[q] = SL.post[opp[q]];
    T.pullb[q] = SL.pull[opp[q]];
    T.cx[q] = cx[q];
    T.cy[q] = cy[q];
    T.cz[q] = cz[q];
    const int cc = cx[q] * cx[q] + cy[q] * cy[q] + cz[q] * cz[q];
    T.cc[q] = cc;
    T.icc[q] = cc ? 1.0 / cc : 0.0;
    T.w6[q] = 6.0 * w[q];
    T.w2[q] = 2.0 * w[q];
  }
  row_fn = pick_isa(&apply_row_v4, &apply_row_v3, &apply_row_v2);
  for (int a = 0; a < 3; ++a) {
    c.per[a] = g.periodic[a];
    c.Ln[a] = g.n(a);
    c.hL[a] = 0.5 * g.n(a);
  }
  nt = nthreads < 1 ? 1 : nthreads;
  const std::size_t nacc = std::size_t(nt) * (kAcc * ns + 8);
  work_.resize(nacc + 10 * ns);
  work = work_.data();
  std::fill(work_.begin(), work_.begin() + nacc, 0.0);
  double* so = work + nacc;  // sphere data in SoA, lattice units (v = w = 0 for fixed spheres)
  const double** dst[10] = {&c.soa.x, &c.soa.y, &c.soa.z, &c.soa.r2, &c.soa.vx, &c.soa.vy, &c.soa.vz, &c.soa.wx, &c.soa.wy, &c.soa.wz};
  for (int m = 0; m < 10; ++m) *dst[m] = so + m * ns;
  c.soa.shift = bfl_shift;
  for (std::size_t s = 0; s < ns; ++s) {
    const Sphere& S = spheres[s];
    const double z = S.fixed ? 0.0 : 1.0;
    so[s] = S.x[0];
    so[ns + s] = S.x[1];
    so[2 * ns + s] = S.x[2];
    so[3 * ns + s] = S.r * S.r;
    for (int a = 0; a < 3; ++a) {
      so[(4 + a) * ns + s] = z * S.v[a];
      so[(7 + a) * ns + s] = z * S.w[a];
    }
  }
}

void SphereLinkRows::row(int j, int k, int tid) const {
  if (!active) return;
  row_fn(c, j, k, work + std::size_t(tid) * (kAcc * ns + 8));
}

void SphereLinkRows::finish(std::vector<double>& F, std::vector<double>& T, BflMassBalance* bfl,
                            double* bc_seconds) const {
  F.assign(3 * ns, 0.0);
  T.assign(3 * ns, 0.0);
  if (bfl) {
    bfl->excess.assign(ns, 0.0);
    bfl->links.assign(ns, 0.0);
  }
  double tsum = 0.0;
  for (int t = 0; t < nt; ++t) {
    const double* acc = work + std::size_t(t) * (kAcc * ns + 8);
    for (std::size_t s = 0; s < ns; ++s) {
      for (int a = 0; a < 3; ++a) {
        F[3 * s + a] += acc[kAcc * s + a];
        T[3 * s + a] += acc[kAcc * s + 3 + a];
      }
      if (bfl) {
        bfl->excess[s] += acc[kAcc * s + 6];
        bfl->links[s] += acc[kAcc * s + 7];
      }
    }
    tsum += acc[kAcc * ns];
  }
  if (bc_seconds) *bc_seconds = tsum / nt;
}

void apply_sphere_links(Lattice& L, const SphereSet& spheres, const std::vector<std::uint32_t>& mask,
                        bool interpolated, BflMassBalance& bfl, std::vector<double>& F, std::vector<double>& T,
                        std::vector<double>& work) {
  const Geometry& g = L.g;
  SphereLinkRows R;
  const int nt = omp_get_max_threads();
  if (interpolated) {
    bfl.resize(spheres.size());
    bfl.before_links();
  }
  R.setup(L, spheres, mask, interpolated, interpolated ? bfl.shift.data() : nullptr, work, nt);
  if (R.active) {
#pragma omp parallel for schedule(static, 2) num_threads(nt) if (g.interior() >= 32768)
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j) R.row(j, k, omp_get_thread_num());
  }
  R.finish(F, T, interpolated && R.active ? &bfl : nullptr, nullptr);
  if (interpolated && R.active) bfl.after_links();
}

}  // namespace lbm
