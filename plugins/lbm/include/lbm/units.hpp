// The ONE converter between SI and lattice units.
// Lattice units: length dx, time dt, mass rho_f dx^3 (so the reference density is 1).
#pragma once
#include <cmath>

namespace lbm {

class Units {
 public:
  Units() = default;
  Units(double dx, double dt, double rho) : dx_(dx), dt_(dt), rho_(rho) {}
  double dx() const { return dx_; }
  double dt() const { return dt_; }
  double rho() const { return rho_; }

  // Relaxation time from the dynamic viscosity eta [Pa s] (the paper's Eq. A19).
  double tau_from_eta(double eta) const { return 3.0 * eta * dt_ / (rho_ * dx_ * dx_) + 0.5; }
  double nu_lattice_from_eta(double eta) const { return eta / rho_ * dt_ / (dx_ * dx_); }

  // SI -> lattice
  double length_to_lat(double L) const { return L / dx_; }
  double velocity_to_lat(double u) const { return u * dt_ / dx_; }
  double accel_to_lat(double a) const { return a * dt_ * dt_ / dx_; }
  double angvel_to_lat(double w) const { return w * dt_; }
  double pressure_to_lat(double p) const { return p * dt_ * dt_ / (rho_ * dx_ * dx_); }
  double density_to_lat(double r) const { return r / rho_; }
  double force_to_lat(double F) const { return F * dt_ * dt_ / (rho_ * dx_ * dx_ * dx_ * dx_); }

  // lattice -> SI
  double length_to_si(double L) const { return L * dx_; }
  double velocity_to_si(double u) const { return u * dx_ / dt_; }
  double accel_to_si(double a) const { return a * dx_ / (dt_ * dt_); }
  double pressure_to_si(double p) const { return p * rho_ * dx_ * dx_ / (dt_ * dt_); }
  double density_to_si(double r) const { return r * rho_; }
  double force_to_si(double F) const { return F * rho_ * dx_ * dx_ * dx_ * dx_ / (dt_ * dt_); }
  double torque_to_si(double T) const { return T * rho_ * dx_ * dx_ * dx_ * dx_ * dx_ / (dt_ * dt_); }
  double momentum_to_si(double P) const { return P * rho_ * dx_ * dx_ * dx_ * dx_ / dt_; }
  double mass_to_si(double m) const { return m * rho_ * dx_ * dx_ * dx_; }
  double time_to_si(double n) const { return n * dt_; }
  double lattice_speed() const { return dx_ / dt_; }

 private:
  double dx_ = 1.0, dt_ = 1.0, rho_ = 1.0;
};

}  // namespace lbm
