// A LIGGGHTS instance on MPI_COMM_WORLD with movbed's styles (plus test styles), writing its
// screen output to screen.test and its log to log.test in the working directory, for tests that
// drive LIGGGHTS command by command. NOTE: LIGGGHTS 3.8 keeps its granular model registry in
// globals; a process that creates more than two instances using `pair_style gran` crashes. Share
// one instance per test suite there.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "movbed/coupler/style_registry.h"

namespace LAMMPS_NS {
class LAMMPS;
class Compute;
}  // namespace LAMMPS_NS

namespace movbed::testing {

class LiggghtsInstance {
 public:
  // Registers movbed's style table and then `extra_styles`.
  explicit LiggghtsInstance(const std::vector<coupler::StyleEntry>& extra_styles = {},
                            bool quiet = true);
  ~LiggghtsInstance();

  void command(const std::string& line);                 // one input line
  void commands(const std::vector<std::string>& lines);  // several, in order
  LAMMPS_NS::LAMMPS& lmp() { return *lmp_; }
  LAMMPS_NS::Compute& compute(const std::string& id);  // fails the test if missing

 private:
  std::unique_ptr<LAMMPS_NS::LAMMPS> lmp_;
};

// The test-only styles: `fix test/step_counter`.
std::vector<coupler::StyleEntry> test_styles();

// A scene for tests that drive clumps command by command: a 1 m box (`boundary f f f`, newton
// off, ghost velocities, ranks side by side along x), skin 5 mm, the materials of type 1 that
// pair gran and fix multisphere/pgs read, time step 1e-4 s and gravity 9.81 m/s^2 along -z;
// `forces` are the lines that come next (pair style, walls); then 12 three-sphere clumps
// inserted with one common velocity (0.1, -0.2, -1) m/s and spin, which never touch over a few
// hundred steps, and `integrator` (the clump fix line).
std::vector<std::string> flying_clumps(const std::vector<std::string>& forces,
                                       const std::string& integrator);

// Writes `text` to `path` on rank 0 and waits for all ranks.
void write_file_on_root(const std::string& path, const std::string& text);

}  // namespace movbed::testing
