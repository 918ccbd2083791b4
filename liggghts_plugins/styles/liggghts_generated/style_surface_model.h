// The list of LIGGGHTS 3.8.0 surface contact models that its build generates (Make.sh) and
// Debian's libliggghts-dev does not install: contact_model_constants.h includes it to define
// each model's constant. Made here from the model headers that Debian installs, so that
// fix_wall_gran.h compiles (fix_multisphere_pgs_walls.cpp, liggghts_access.cpp).
#include "surface_model_default.h"
#include "surface_model_multicontact.h"
#include "surface_model_superquadric.h"
