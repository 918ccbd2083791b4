// Every LIGGGHTS style movbed adds, in one checked-in table. A new style gets a row here, a page
// in docs/commands/, and a test. Names must not collide with stock LIGGGHTS styles: the launcher
// refuses to start if one does.
#include "style_table.h"

#include "styles/compute_clump_local.h"
#include "styles/fix_check_timestep_pgs.h"
#include "styles/fix_movbed_fluid.h"
#include "styles/fix_multisphere_pgs.h"

namespace movbed::app {

const std::vector<coupler::StyleEntry>& movbed_styles() {
  using coupler::compute_style;
  using coupler::fix_style;
  static const std::vector<coupler::StyleEntry> table = {
      fix_style<styles::FixMultispherePgs>(
          "multisphere/pgs",
          "clumps of spheres with PGS/FSC Hertz-Mindlin contacts (use pair_style none)"),
      fix_style<styles::FixCheckTimestepPgs>(
          "check/timestep/pgs",
          "time step against Rayleigh/Hertz times without pair gran (as check/timestep/gran)"),
      fix_style<styles::FixMovbedFluid>(
          "movbed/fluid",
          "LES/VOF fluid on a uniform grid over the box (water from a region; couple: particles)"),
      compute_style<styles::ComputeClumpLocal>(
          "clump/local", "per-clump id, type, mass, xcm, vcm, omega, quat ... (local array)"),
  };
  return table;
}

}  // namespace movbed::app
