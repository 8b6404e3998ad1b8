/* fix lbm/fluid: the project's LBM fluid (plugins/lbm, lbm::Fluid) coupled to the
   granular atoms of LIGGGHTS 3.8. Same model and parameter names as the YADE engine
   LBMFluidEngine (plugins/yade); documentation: plugins/liggghts/doc/fix_lbm_fluid.txt. */
#ifdef FIX_CLASS

FixStyle(lbm/fluid,FixLbmFluid)

#else

#ifndef LMP_FIX_LBM_FLUID_H
#define LMP_FIX_LBM_FLUID_H

#include <memory>
#include <string>
#include <vector>

#include "fix.h"

namespace lbm {
class Fluid;
}

namespace LAMMPS_NS {

class FixLbmFluid : public Fix {
 public:
  FixLbmFluid(class LAMMPS *, int, char **);
  ~FixLbmFluid();
  int setmask();
  void post_create();
  void init();
  void setup(int);
  void post_force(int);
  void end_of_step();
  double compute_vector(int);
  void write_restart(FILE *);
  void restart(char *);

 private:
  // parameters (SI), names as in LBMFluidEngine
  double dx_ = 0, latticeVelocity_ = 3.0, rho_ = 1000.0, eta_ = 0.025;
  double zBottom_ = 0, zTop_ = 0;
  bool have_zBottom_ = false, have_zTop_ = false;
  int substeps_ = 0;                 // 0 = derived at setup from lattice_velocity
  std::string top_ = "pressure", bottom_ = "noslip", collision_ = "TRT";
  double fluidAccel_[3] = {0, 0, 0};
  double magic_ = 3.0 / 16.0;
  double radiusShift_ = 0.0;  // hydrodynamic radius r + radiusShift_ dx
  bool linksPerNode_ = false;  // half-way links per node in the kernel's sweep (lbm::FluidParams::links_per_node)
  bool interpolated_ = false, buoyancy_ = true, averageVelocity_ = true, averageForces_ = true;
  double machWarn_ = 0.1, machAbort_ = 0.3;
  int fixed_groupbit_ = 0;           // atoms of this group are immobile walls
  int profile_every_ = 0;            // write layer profiles every N DEM steps (0: never)
  std::string profile_file_, checkpoint_file_, resume_file_;

  // state
  std::shared_ptr<lbm::Fluid> fluid_;
  double dtLBM_ = 0;
  long demstep_ = 0;                 // DEM steps since the fix was created (setup = step 0)
  long fluidSteps_ = 0;
  bool have_forces_ = false;         // a fluid step has given the held forces
  bool restored_ = false;            // global state read from a restart file
  double maxMach_ = 0;
  double total_[6] = {0, 0, 0, 0, 0, 0};  // sum of hydrodynamic force [N] / torque [N m], last fluid step
  double timeFluid_ = 0, timeCoupling_ = 0;
  double gravity_[3] = {0, 0, 0};

  // per-atom storage (fix property/atom, so it migrates, dumps and restarts with the atoms)
  class FixPropertyAtom *fix_force_ = nullptr, *fix_torque_ = nullptr, *fix_vsum_ = nullptr;
  std::string id_force_, id_torque_, id_vsum_;

  // scratch of a fluid step (spheres in tag order)
  std::vector<int> idx_;
  std::vector<double> x_, y_, z_, r_, vx_, vy_, vz_, wx_, wy_, wz_;
  std::vector<unsigned char> fixedFlag_;

  void build_fluid();
  void fluid_step();
  void accumulate_and_apply(bool accumulate);
  void write_profiles();
  double numeric_arg(const char *key, const char *value);
  bool yes_no(const char *key, const char *value);
  void check_range(const char *key, double v, double lo, bool lo_incl, const char *range);
  void fail(const std::string &msg);
};

}  // namespace LAMMPS_NS

#endif
#endif
