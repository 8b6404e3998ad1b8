// Mass balance of the interpolated (BFL) sphere links.
//
// Half-way bounce-back returns to the fluid what it took, f_in = f*_q - 6 w_q c_q.u_w, and the
// moving-wall terms cancel over a sphere's surface: it conserves mass (measured: 7e-12 of a
// closed box in 400 steps with a moving sphere). BFL's interpolated f_in does not: the sphere of
// tests/lbm/test_conservation.py (a = 4.6 dx, u = 0.02 dx/dt) loses 1.7e-5 of a closed 30^3 box
// in 400 steps, moving or only given the wall velocity; under an open top such a sink draws fluid
// into a bed. Per sphere s and step t the link pass measures BFL's excess over half-way,
// D_s = sum over its links of (f_in BFL - f_in half-way), and the number of its links n_s; the
// next step subtracts shift_s = B_s / n_s(t-1) from every incoming population of that sphere,
// with B_s the excess not yet taken out: B_s <- B_s + D_s - shift_s n_s(t). The mass the links
// inject then telescopes to B_s(t) - B_s(0), one step's excess, instead of growing with time.
// A uniform shift on all links of a sphere exerts no net force on it (sum_q c_q over a wetted
// surface is zero along every lattice line). Lattice units (mass per node = rho / rho0).
#pragma once
#include <cstddef>
#include <vector>

namespace lbm {

struct BflMassBalance {
  std::vector<double> debt;        // B_s, still to take out
  std::vector<double> last_links;  // n_s of the last step (0: no shift)
  std::vector<double> shift;       // this step: subtracted from every f_in of sphere s
  std::vector<double> excess;      // this step's D_s (output of the link pass)
  std::vector<double> links;       // this step's n_s (output of the link pass)

  // a new sphere set (count changed): the balance starts afresh
  void resize(std::size_t n) {
    if (debt.size() == n) return;
    debt.assign(n, 0.0);
    last_links.assign(n, 0.0);
    shift.assign(n, 0.0);
  }
  void before_links() {
    for (std::size_t s = 0; s < debt.size(); ++s) shift[s] = last_links[s] > 0 ? debt[s] / last_links[s] : 0.0;
  }
  void after_links() {
    for (std::size_t s = 0; s < debt.size(); ++s) {
      debt[s] += excess[s] - shift[s] * links[s];
      last_links[s] = links[s];
    }
  }
};

}  // namespace lbm
