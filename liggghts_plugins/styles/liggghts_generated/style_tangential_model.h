// The list of LIGGGHTS 3.8.0 tangential contact models that its build generates (Make.sh) and
// Debian's libliggghts-dev does not install: contact_model_constants.h includes it to define
// each model's constant. Made here from the model headers that Debian installs, so that
// fix_wall_gran.h compiles (fix_multisphere_pgs_walls.cpp, liggghts_access.cpp).
#include "tangential_model_history.h"
#include "tangential_model_luding_tn.h"
#include "tangential_model_no_history.h"
