/* fix lbm/fluid — see fix_lbm_fluid.h and doc/fix_lbm_fluid.txt.

   Coupling cycle (the same as LBMFluidEngine in YADE; LIGGGHTS' post_force of DEM step k
   plays the part of the engine at YADE iteration k, the setup of the first run that of
   iteration 0):
     - every `substeps` DEM steps (k % substeps == 0) one fluid step: the spheres of the
       group (tag order) are given to lbm::Fluid with their positions now and their
       velocities averaged over the DEM steps since the last fluid step (average_velocity),
       the fluid steps, and the hydrodynamic force and torque of each sphere are stored
       in the per-atom properties <ID>_force and <ID>_torque;
     - at every DEM step the stored force and torque, plus the Archimedes force
       -rho V g (buoyancy, g from fix gravity), are added to every mobile atom of the group
       (atoms of the `fixed` group are immobile walls for the fluid and get nothing). */
#include "fix_lbm_fluid.h"

#include <mpi.h>
#include <stdlib.h>
#include <string.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

#include <lbm/dem_coupling.hpp>
#include <lbm/errors.hpp>
#include <lbm/fluid.hpp>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_gravity.h"
#include "fix_property_atom.h"
#include "group.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }
const int NVEC = 16;   // length of the global vector
const int NGLOBAL = 11;  // doubles in the restart record
}  // namespace

void FixLbmFluid::fail(const std::string &msg) { error->fix_error(FLERR, this, msg.c_str()); }

double FixLbmFluid::numeric_arg(const char *key, const char *value)
{
  char *end = nullptr;
  const double v = strtod(value, &end);
  if (end == value || *end != '\0' || !std::isfinite(v))
    fail(std::string("keyword '") + key + "' needs a number, got '" + value + "'");
  return v;
}

bool FixLbmFluid::yes_no(const char *key, const char *value)
{
  if (strcmp(value, "yes") == 0) return true;
  if (strcmp(value, "no") == 0) return false;
  fail(std::string("keyword '") + key + "' must be 'yes' or 'no', got '" + value + "'");
  return false;
}

void FixLbmFluid::check_range(const char *key, double v, double lo, bool lo_incl, const char *range)
{
  if (lo_incl ? !(v >= lo) : !(v > lo)) {
    char buf[64];
    snprintf(buf, sizeof buf, "%g", v);
    fail(std::string("keyword '") + key + "' = " + buf + " must be in " + range);
  }
}

FixLbmFluid::FixLbmFluid(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  vector_flag = 1;
  size_vector = NVEC;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;

  if (comm->nprocs > 1) {
    char buf[160];
    snprintf(buf, sizeof buf, "runs on 1 MPI rank only (this run has %d); the fluid is not domain-decomposed. "
             "Use OpenMP threads (OMP_NUM_THREADS) for the fluid instead", comm->nprocs);
    fail(buf);
  }

  static const char *ALLOWED = "dx, rho, eta, z_bottom, z_top, substeps, lattice_velocity, top, bottom, fluid_accel, "
                               "collision, magic, interpolated, links_per_node, radius_shift, average_forces, buoyancy, average_velocity, "
                               "mach_warn, mach_abort, fixed, profiles, checkpoint, resume";
  // the spellings of the first version (those of the YADE engine's attributes), still accepted
  static const char *const DEPRECATED[][2] = {
      {"zBottom", "z_bottom"}, {"zTop", "z_top"}, {"latticeVelocity", "lattice_velocity"},
      {"fluidAccel", "fluid_accel"}, {"averageVelocity", "average_velocity"}, {"averageForces", "average_forces"},
      {"machWarn", "mach_warn"}, {"machAbort", "mach_abort"}};
  int iarg = 3;
  auto need = [&](int n) {
    if (iarg + n >= narg) {
      char buf[128];
      snprintf(buf, sizeof buf, "keyword '%s' needs %d value%s", arg[iarg], n, n > 1 ? "s" : "");
      fail(buf);
    }
  };
  while (iarg < narg) {
    const char *k = arg[iarg];
    for (const auto &d : DEPRECATED)
      if (strcmp(k, d[0]) == 0) {
        if (comm->me == 0) {
          char buf[160];
          snprintf(buf, sizeof buf, "fix lbm/fluid: keyword '%s' is deprecated, use '%s'", d[0], d[1]);
          error->warning(FLERR, buf);
        }
        k = d[1];
      }
    if (strcmp(k, "dx") == 0) {
      need(1); dx_ = numeric_arg(k, arg[iarg + 1]); check_range(k, dx_, 0, false, "(0, inf) [m]"); iarg += 2;
    } else if (strcmp(k, "rho") == 0) {
      need(1); rho_ = numeric_arg(k, arg[iarg + 1]); check_range(k, rho_, 0, false, "(0, inf) [kg/m^3]"); iarg += 2;
    } else if (strcmp(k, "eta") == 0) {
      need(1); eta_ = numeric_arg(k, arg[iarg + 1]); check_range(k, eta_, 0, false, "(0, inf) [Pa s]"); iarg += 2;
    } else if (strcmp(k, "z_bottom") == 0) {
      need(1); zBottom_ = numeric_arg(k, arg[iarg + 1]); have_zBottom_ = true; iarg += 2;
    } else if (strcmp(k, "z_top") == 0) {
      need(1); zTop_ = numeric_arg(k, arg[iarg + 1]); have_zTop_ = true; iarg += 2;
    } else if (strcmp(k, "substeps") == 0) {
      need(1);
      const double s = numeric_arg(k, arg[iarg + 1]);
      if (!(s >= 0) || s != std::floor(s) || s > 1e9) fail("keyword 'substeps' must be a whole number >= 0 (0 = derived)");
      substeps_ = int(s); iarg += 2;
    } else if (strcmp(k, "lattice_velocity") == 0) {
      need(1); latticeVelocity_ = numeric_arg(k, arg[iarg + 1]);
      check_range(k, latticeVelocity_, 0, false, "(0, inf) [m/s]"); iarg += 2;
    } else if (strcmp(k, "top") == 0) {
      need(1); top_ = arg[iarg + 1];
      if (top_ != "pressure" && top_ != "noslip" && top_ != "periodic")
        fail("keyword 'top' must be 'pressure', 'noslip' or 'periodic', got '" + top_ + "'");
      iarg += 2;
    } else if (strcmp(k, "bottom") == 0) {
      need(1); bottom_ = arg[iarg + 1];
      if (bottom_ != "noslip" && bottom_ != "periodic")
        fail("keyword 'bottom' must be 'noslip' or 'periodic', got '" + bottom_ + "'");
      iarg += 2;
    } else if (strcmp(k, "fluid_accel") == 0) {
      need(3);
      for (int a = 0; a < 3; a++) fluidAccel_[a] = numeric_arg(k, arg[iarg + 1 + a]);
      iarg += 4;
    } else if (strcmp(k, "collision") == 0) {
      need(1); collision_ = arg[iarg + 1];
      if (collision_ != "TRT" && collision_ != "BGK") fail("keyword 'collision' must be 'TRT' or 'BGK', got '" + collision_ + "'");
      iarg += 2;
    } else if (strcmp(k, "magic") == 0) {
      need(1); magic_ = numeric_arg(k, arg[iarg + 1]); check_range(k, magic_, 0, false, "(0, inf)"); iarg += 2;
    } else if (strcmp(k, "interpolated") == 0) {
      need(1); interpolated_ = yes_no(k, arg[iarg + 1]); iarg += 2;
    } else if (strcmp(k, "links_per_node") == 0) {
      need(1); linksPerNode_ = yes_no(k, arg[iarg + 1]); iarg += 2;
    } else if (strcmp(k, "radius_shift") == 0) {
      need(1); radiusShift_ = numeric_arg(k, arg[iarg + 1]);
      if (!(std::fabs(radiusShift_) <= 0.5)) fail("keyword 'radius_shift' must be in -0.5 .. 0.5 (lattice spacings)");
      iarg += 2;
    } else if (strcmp(k, "average_forces") == 0) {
      need(1); averageForces_ = yes_no(k, arg[iarg + 1]); iarg += 2;
    } else if (strcmp(k, "buoyancy") == 0) {
      need(1); buoyancy_ = yes_no(k, arg[iarg + 1]); iarg += 2;
    } else if (strcmp(k, "average_velocity") == 0) {
      need(1); averageVelocity_ = yes_no(k, arg[iarg + 1]); iarg += 2;
    } else if (strcmp(k, "mach_warn") == 0) {
      need(1); machWarn_ = numeric_arg(k, arg[iarg + 1]); check_range(k, machWarn_, 0, false, "(0, inf)"); iarg += 2;
    } else if (strcmp(k, "mach_abort") == 0) {
      need(1); machAbort_ = numeric_arg(k, arg[iarg + 1]); check_range(k, machAbort_, 0, false, "(0, inf)"); iarg += 2;
    } else if (strcmp(k, "fixed") == 0) {
      need(1);
      const int ig = group->find(arg[iarg + 1]);
      if (ig < 0) fail(std::string("keyword 'fixed': no group '") + arg[iarg + 1] + "'");
      fixed_groupbit_ = group->bitmask[ig];
      iarg += 2;
    } else if (strcmp(k, "profiles") == 0) {
      need(2);
      const double n = numeric_arg(k, arg[iarg + 1]);
      if (!(n >= 1) || n != std::floor(n) || n > 2e9) fail("keyword 'profiles' needs a whole number of DEM steps >= 1, then a file name");
      profile_every_ = int(n);
      profile_file_ = arg[iarg + 2];
      iarg += 3;
    } else if (strcmp(k, "checkpoint") == 0) {
      need(1); checkpoint_file_ = arg[iarg + 1]; iarg += 2;
    } else if (strcmp(k, "resume") == 0) {
      need(1); resume_file_ = arg[iarg + 1]; iarg += 2;
    } else {
      fail(std::string("unknown keyword '") + k + "' (allowed: " + ALLOWED + ")");
    }
  }
  if (!(dx_ > 0)) fail("keyword 'dx' (lattice spacing [m], > 0) is required");
  if (!have_zTop_) fail("keyword 'z_top' (height of the top face of the fluid [m]) is required");
  if (!(zTop_ > zBottom_)) fail("keyword 'z_top' must be > z_bottom [m]");
  try {
    lbm::dem_coupling::z_faces(bottom_, top_);   // names and pairing checked here, used in build_fluid
  } catch (const std::invalid_argument &e) {
    fail(std::string("keywords 'top', 'bottom': ") + e.what());
  }
  if (profile_every_ > 0) nevery = profile_every_;

  id_force_ = std::string(id) + "_force";
  id_torque_ = std::string(id) + "_torque";
  id_vsum_ = std::string(id) + "_vsum";
}

FixLbmFluid::~FixLbmFluid() {}

int FixLbmFluid::setmask()
{
  int mask = POST_FORCE;
  if (profile_every_ > 0) mask |= END_OF_STEP;
  return mask;
}

void FixLbmFluid::post_create()
{
  // per-atom: held force (3), torque (3), and velocity sums (vx vy vz wx wy wz, count)
  // since the last fluid step; restart yes, so a resumed run continues exactly
  auto make = [&](const std::string &fid, int n) {
    std::vector<std::string> a = {fid, "all", "property/atom", fid, "vector", "yes", "no", "no"};
    for (int k = 0; k < n; k++) a.push_back("0.");
    std::vector<char *> argv;
    for (auto &s : a) argv.push_back(const_cast<char *>(s.c_str()));
    return modify->add_fix_property_atom(int(argv.size()), argv.data(), style);
  };
  if (!modify->find_fix_id(id_force_.c_str())) fix_force_ = make(id_force_, 3);
  if (!modify->find_fix_id(id_torque_.c_str())) fix_torque_ = make(id_torque_, 3);
  if (!modify->find_fix_id(id_vsum_.c_str())) fix_vsum_ = make(id_vsum_, 7);
}

void FixLbmFluid::init()
{
  auto find = [&](const std::string &fid) {
    Fix *f = modify->find_fix_id(fid.c_str());
    if (!f || strcmp(f->style, "property/atom") != 0) fail("internal: per-atom storage fix '" + fid + "' is missing");
    return static_cast<FixPropertyAtom *>(f);
  };
  fix_force_ = find(id_force_);
  fix_torque_ = find(id_torque_);
  fix_vsum_ = find(id_vsum_);
  if (!atom->radius_flag || !atom->omega_flag) fail("needs atom radius and omega (atom_style granular / sphere)");
  gravity_[0] = gravity_[1] = gravity_[2] = 0.0;
  if (buoyancy_) {
    int ngrav = 0;
    for (int i = 0; i < modify->nfix; i++)
      if (strcmp(modify->fix[i]->style, "gravity") == 0) {
        double g[3];
        static_cast<FixGravity *>(modify->fix[i])->get_gravity(g);
        for (int a = 0; a < 3; a++) gravity_[a] += g[a];
        ngrav++;
      }
    if (ngrav == 0 && comm->me == 0)
      error->warning(FLERR, "fix lbm/fluid: buoyancy yes but no fix gravity: the Archimedes force is zero");
  }
}

void FixLbmFluid::build_fluid()
{
  if (domain->triclinic) fail("the box must be orthogonal (not triclinic)");
  if (!domain->xperiodic || !domain->yperiodic)
    fail("the box must be periodic in x and y (boundary p p ...): the box gives the lattice in x and y");
  if (!(update->dt > 0)) fail("the timestep must be > 0");
  if (substeps_ == 0) substeps_ = lbm::dem_coupling::derived_substeps(dx_, latticeVelocity_, update->dt);
  lbm::FluidParams p;
  p.Lx = domain->xprd;
  p.Ly = domain->yprd;
  p.Lz = zTop_ - zBottom_;
  p.dx = dx_;
  p.dt = substeps_ * update->dt;
  p.rho = rho_;
  p.eta = eta_;
  p.magic = magic_;
  p.interpolated_bb = interpolated_;
  p.radius_shift = radiusShift_;
  p.links_per_node = linksPerNode_;
  p.mach_warn = machWarn_;
  p.mach_abort = machAbort_;
  p.average_forces = averageForces_;
  p.collision = lbm::dem_coupling::collision(collision_);   // names checked by the constructor
  lbm::dem_coupling::set_z_faces(p, bottom_, top_);
  p.body_accel = {fluidAccel_[0], fluidAccel_[1], fluidAccel_[2]};
  try {
    fluid_ = std::make_shared<lbm::Fluid>(p);
  } catch (const std::exception &e) {
    fail(e.what());
  }
  dtLBM_ = p.dt;
  if (comm->me == 0) {
    const std::string log = fluid_->startup_log();
    if (screen) fprintf(screen, "fix lbm/fluid: substeps %d, dt_LBM %g s\n%s\n", substeps_, dtLBM_, log.c_str());
    if (logfile) fprintf(logfile, "fix lbm/fluid: substeps %d, dt_LBM %g s\n%s\n", substeps_, dtLBM_, log.c_str());
  }
  if (!resume_file_.empty()) {
    try {
      fluid_->load(resume_file_);
    } catch (const std::exception &e) {
      fail(std::string("keyword 'resume': ") + e.what());
    }
    if (!restored_) fluidSteps_ = fluid_->time_step_count();
    if (fluid_->time_step_count() != fluidSteps_) {
      char buf[200];
      snprintf(buf, sizeof buf, "keyword 'resume': the fluid checkpoint is at fluid step %ld but the restart file at %ld",
               fluid_->time_step_count(), fluidSteps_);
      fail(buf);
    }
  } else if (restored_ && fluidSteps_ > 0 && comm->me == 0) {
    error->warning(FLERR, "fix lbm/fluid: restart without keyword 'resume': the fluid starts again from rest");
  }
}

void FixLbmFluid::setup(int)
{
  if (!fluid_) build_fluid();
  if (profile_every_ > 0 && update->ntimestep % profile_every_ == 0 && !have_forces_)
    write_profiles();
  // first run: DEM step 0 (a fluid step, then its velocities count in the average);
  // later runs and restarts: the forces are recomputed from scratch, so re-add the held
  // ones, but the velocities of this step were already summed at its post_force
  const bool first = !have_forces_;
  if (first) fluid_step();
  accumulate_and_apply(first);
}

void FixLbmFluid::post_force(int)
{
  demstep_++;
  if (demstep_ % substeps_ == 0) fluid_step();
  accumulate_and_apply(true);
}

void FixLbmFluid::fluid_step()
{
  const auto t0 = Clock::now();
  const int nlocal = atom->nlocal;
  int *mask = atom->mask;
  int *tag = atom->tag;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double *radius = atom->radius;
  double **vs = fix_vsum_->array_atom;

  idx_.clear();
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) idx_.push_back(i);
  std::sort(idx_.begin(), idx_.end(), [&](int a, int b) { return tag[a] < tag[b]; });  // stable sphere order
  const std::size_t n = idx_.size();
  for (auto *w : {&x_, &y_, &z_, &r_, &vx_, &vy_, &vz_, &wx_, &wy_, &wz_}) w->resize(n);
  fixedFlag_.resize(n);
  for (std::size_t s = 0; s < n; s++) {
    const int i = idx_[s];
    x_[s] = x[i][0] - domain->boxlo[0];
    y_[s] = x[i][1] - domain->boxlo[1];
    z_[s] = x[i][2] - zBottom_;
    r_[s] = radius[i];
    double vm[3] = {v[i][0], v[i][1], v[i][2]}, wm[3] = {omega[i][0], omega[i][1], omega[i][2]};
    if (averageVelocity_) lbm::dem_coupling::mean_motion(vs[i], vs[i] + 3, vs[i][6], vm, wm);   // else: now
    vx_[s] = vm[0]; vy_[s] = vm[1]; vz_[s] = vm[2];
    wx_[s] = wm[0]; wy_[s] = wm[1]; wz_[s] = wm[2];
    fixedFlag_[s] = (mask[i] & fixed_groupbit_) ? 1 : 0;
  }
  for (int i = 0; i < nlocal; i++)
    for (int c = 0; c < 7; c++) vs[i][c] = 0.0;
  const auto t1 = Clock::now();
  timeCoupling_ += seconds(t0, t1);
  try {
    fluid_->set_spheres(n, x_.data(), y_.data(), z_.data(), r_.data(), vx_.data(), vy_.data(), vz_.data(), wx_.data(),
                        wy_.data(), wz_.data(), fixedFlag_.data());
    fluid_->step();
  } catch (const std::exception &e) {
    char buf[64];
    snprintf(buf, sizeof buf, " (DEM step " BIGINT_FORMAT ")", update->ntimestep);
    const std::string msg = std::string("fix lbm/fluid: ") + e.what() + buf;
    // error->one writes to the screen, whose buffer MPI_Abort discards when stdout is a
    // file: the reason goes to stderr first (unbuffered), as an ERROR line
    fprintf(stderr, "ERROR: %s\n", msg.c_str());
    fflush(stderr);
    error->one(FLERR, msg.c_str());
  }
  const auto t2 = Clock::now();
  timeFluid_ += seconds(t1, t2);
  fluidSteps_++;
  maxMach_ = fluid_->max_mach_seen();
  const std::vector<double> &F = fluid_->forces(), &T = fluid_->torques();
  double **hf = fix_force_->array_atom, **ht = fix_torque_->array_atom;
  for (int i = 0; i < nlocal; i++)
    for (int a = 0; a < 3; a++) hf[i][a] = ht[i][a] = 0.0;
  for (int c = 0; c < 6; c++) total_[c] = 0.0;
  for (std::size_t s = 0; s < n; s++) {
    const int i = idx_[s];
    for (int a = 0; a < 3; a++) {
      hf[i][a] = F[3 * s + a];
      ht[i][a] = T[3 * s + a];
      total_[a] += F[3 * s + a];
      total_[3 + a] += T[3 * s + a];
    }
  }
  have_forces_ = true;
  timeCoupling_ += seconds(t2, Clock::now());
}

void FixLbmFluid::accumulate_and_apply(bool accumulate)
{
  const auto t0 = Clock::now();
  const int nlocal = atom->nlocal;
  int *mask = atom->mask;
  double **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
  double *radius = atom->radius;
  double **vs = fix_vsum_->array_atom, **hf = fix_force_->array_atom, **ht = fix_torque_->array_atom;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (averageVelocity_ && accumulate) {
      lbm::dem_coupling::add_motion(vs[i], vs[i] + 3, v[i], omega[i]);
      vs[i][6] += 1.0;
    }
    if (mask[i] & fixed_groupbit_) continue;
    const std::array<double, 3> fb =
        buoyancy_ ? lbm::dem_coupling::buoyancy(rho_, radius[i], gravity_) : std::array<double, 3>{{0.0, 0.0, 0.0}};
    for (int a = 0; a < 3; a++) {
      f[i][a] += hf[i][a] + fb[a];
      torque[i][a] += ht[i][a];
    }
  }
  timeCoupling_ += seconds(t0, Clock::now());
}

void FixLbmFluid::end_of_step()
{
  if (update->ntimestep % profile_every_ == 0) write_profiles();
}

void FixLbmFluid::write_profiles()
{
  if (comm->me != 0 || !fluid_) return;
  FILE *fp = fopen(profile_file_.c_str(), "a");
  if (!fp) fail("keyword 'profiles': cannot open '" + profile_file_ + "' for appending");
  const lbm::LayerProfiles lp = fluid_->layer_profiles();
  const double t = double(update->ntimestep) * update->dt;   // LIGGGHTS does not restore its clock (atime) from restart files
  for (std::size_t k = 0; k < lp.z.size(); k++)
    fprintf(fp, "%.10g %.10g %.10g %.10g %.10g %.10g %.10g\n", t, lp.z[k] + zBottom_, lp.pressure[k], lp.ux[k], lp.uy[k],
            lp.uz[k], lp.solid_fraction[k]);
  fclose(fp);
}

double FixLbmFluid::compute_vector(int n)
{
  switch (n) {
    case 0: case 1: case 2: case 3: case 4: case 5: return total_[n];
    case 6: return double(fluidSteps_);
    case 7: return maxMach_;
    case 8: return fluid_ ? fluid_->tau() : 0.0;
    case 9: return dtLBM_;
    case 10: return double(substeps_);
    case 11: return fluid_ ? fluid_->nx() : 0.0;
    case 12: return fluid_ ? fluid_->ny() : 0.0;
    case 13: return fluid_ ? fluid_->nz() : 0.0;
    case 14: return timeFluid_;
    case 15: return timeCoupling_;
  }
  return 0.0;
}

void FixLbmFluid::write_restart(FILE *fp)
{
  if (fluid_ && !checkpoint_file_.empty()) {
    std::string path = checkpoint_file_;
    const std::size_t star = path.find('*');
    if (star != std::string::npos) path.replace(star, 1, std::to_string((long long)update->ntimestep));
    try {
      fluid_->save(path);
    } catch (const std::exception &e) {
      fail(std::string("keyword 'checkpoint': ") + e.what());
    }
  }
  double list[NGLOBAL] = {double(demstep_), double(fluidSteps_), double(substeps_), have_forces_ ? 1.0 : 0.0, maxMach_,
                          total_[0], total_[1], total_[2], total_[3], total_[4], total_[5]};
  if (comm->me == 0) {
    int size = NGLOBAL * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), NGLOBAL, fp);
  }
}

void FixLbmFluid::restart(char *buf)
{
  const double *list = reinterpret_cast<const double *>(buf);
  demstep_ = long(list[0]);
  fluidSteps_ = long(list[1]);
  const int sub = int(list[2]);
  if (substeps_ != 0 && substeps_ != sub) {
    char msg[160];
    snprintf(msg, sizeof msg, "keyword 'substeps' = %d differs from the restart file's %d", substeps_, sub);
    fail(msg);
  }
  substeps_ = sub;
  have_forces_ = list[3] != 0.0;
  maxMach_ = list[4];
  for (int c = 0; c < 6; c++) total_[c] = list[5 + c];
  restored_ = true;
}
