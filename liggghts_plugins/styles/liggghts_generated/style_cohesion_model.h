// The list of LIGGGHTS 3.8.0 cohesion contact models that its build generates (Make.sh) and
// Debian's libliggghts-dev does not install: contact_model_constants.h includes it to define
// each model's constant. Made here from the model headers that Debian installs, so that
// fix_wall_gran.h compiles (fix_multisphere_pgs_walls.cpp, liggghts_access.cpp).
#include "cohesion_model_easo_capillary_viscous.h"
#include "cohesion_model_sjkr.h"
#include "cohesion_model_sjkr2.h"
#include "cohesion_model_washino_capillary_viscous.h"
