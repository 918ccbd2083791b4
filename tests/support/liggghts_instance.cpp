// LiggghtsInstance (see the header).
#include "liggghts_instance.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <fstream>

#include "fix_test_step_counter.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "style_table.h"

namespace movbed::testing {

LiggghtsInstance::LiggghtsInstance(const std::vector<coupler::StyleEntry>& extra_styles,
                                   bool quiet) {
  // NOTE: files rather than "none": some LIGGGHTS 3.8 code (Region::reset_random, used by
  // fix insert/pack) writes to the log file without checking that there is one.
  std::vector<std::string> args = {"movbed-test", "-log", "log.test", "-echo", "none"};
  if (quiet) args.insert(args.end(), {"-screen", "screen.test"});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  lmp_ = std::make_unique<LAMMPS_NS::LAMMPS>(static_cast<int>(argv.size()), argv.data(),
                                             MPI_COMM_WORLD);
  coupler::register_styles(*lmp_, app::movbed_styles());
  coupler::register_styles(*lmp_, extra_styles);
}

LiggghtsInstance::~LiggghtsInstance() = default;

void LiggghtsInstance::command(const std::string& line) {
  std::string copy = line;  // Input::one may modify its argument
  lmp_->input->one(copy.c_str());
}

void LiggghtsInstance::commands(const std::vector<std::string>& lines) {
  for (const std::string& line : lines) command(line);
}

LAMMPS_NS::Compute& LiggghtsInstance::compute(const std::string& id) {
  const int index = lmp_->modify->find_compute(id.c_str());
  if (index < 0) throw std::runtime_error("no compute with ID " + id);
  return *lmp_->modify->compute[index];
}

std::vector<coupler::StyleEntry> test_styles() {
  return {coupler::fix_style<FixTestStepCounter>("test/step_counter",
                                                 "test only: counts end_of_step calls")};
}

std::vector<std::string> flying_clumps(const std::vector<std::string>& forces,
                                       const std::string& integrator) {
  std::vector<std::string> lines = {
      "units si",
      "atom_style sphere",
      "atom_modify map array sort 0 0",
      "boundary f f f",
      "newton off",
      "communicate single vel yes",
      "processors * 1 1",
      "region box block -0.5 0.5 -0.5 0.5 -0.5 0.5 units box",
      "create_box 1 box",
      "neighbor 0.005 bin",
      "neigh_modify delay 0",
      "fix m1 all property/global youngsModulus peratomtype 1e7",
      "fix m2 all property/global poissonsRatio peratomtype 0.3",
      "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
      "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
      "timestep 1e-4",
      "fix gravi all gravity 9.81 vector 0 0 -1",
  };
  lines.insert(lines.end(), forces.begin(), forces.end());
  lines.insert(lines.end(),
               {
                   "fix pts all particletemplate/multisphere 15485863 atom_type 1 density "
                   "constant 2500 nspheres 3 ntry 100000 spheres 0 0 0 0.02  0.025 0 0 0.015  "
                   "0 0.03 0.01 0.012 type 1",
                   "fix pdd all particledistribution/discrete 32452843 1 pts 1.0",
                   "region ins block -0.4 0.4 -0.4 0.4 -0.1 0.4 units box",
                   "fix ins all insert/pack seed 49979687 distributiontemplate pdd insert_every "
                   "once overlapcheck yes vel constant 0.1 -0.2 -1.0 omega constant 3.0 -1.0 2.0 "
                   "region ins particles_in_region 12 ntry_mc 10000",
                   integrator,
               });
  return lines;
}

void write_file_on_root(const std::string& path, const std::string& text) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) std::ofstream(path) << text;
  MPI_Barrier(MPI_COMM_WORLD);
}

}  // namespace movbed::testing
