// fix ID group check/timestep/pgs nevery fraction_r fraction_h [warn yes|no] [error yes|no]
// [vmax v]: the time-step check of stock fix check/timestep/gran (Rayleigh time, Hertz time at
// the largest particle speed, travel per step against the skin) for runs without pair gran,
// i.e. with fix multisphere/pgs and pair_style none. Same arguments, warnings and outputs
// (f_ID[1] dt / Rayleigh time, [2] dt / Hertz time, [3] travel per step / skin).
// docs/commands/fix_check_timestep_pgs.md
#pragma once

#include <vector>

#include "fix.h"

namespace movbed::styles {

class FixCheckTimestepPgs : public LAMMPS_NS::Fix {
 public:
  FixCheckTimestepPgs(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);

  int setmask() override;
  void init() override;
  void end_of_step() override;
  double compute_vector(int i) override;

 private:
  void estimate();
  double largest_mesh_speed() const;

  double limit_rayleigh_ = 0, limit_hertz_ = 0;  // fractions that warn (or stop)
  bool warn_ = true, stop_ = false;
  double vmax_user_ = 0;
  std::vector<double> youngs_, poisson_;  // per atom type (index type - 1)
  double fraction_rayleigh_ = 0, fraction_hertz_ = 0, fraction_skin_ = 0;
};

}  // namespace movbed::styles
