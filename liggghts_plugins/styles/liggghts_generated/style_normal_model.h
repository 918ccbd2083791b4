// The list of LIGGGHTS 3.8.0 normal contact models that its build generates (Make.sh) and
// Debian's libliggghts-dev does not install: contact_model_constants.h includes it to define
// each model's constant. Made here from the model headers that Debian installs, so that
// fix_wall_gran.h compiles (fix_multisphere_pgs_walls.cpp, liggghts_access.cpp).
#include "normal_model_edinburgh.h"
#include "normal_model_edinburgh_stiffness.h"
#include "normal_model_hertz.h"
#include "normal_model_hertz_stiffness.h"
#include "normal_model_hooke.h"
#include "normal_model_hooke_hysteresis.h"
#include "normal_model_hooke_stiffness.h"
#include "normal_model_luding.h"
#include "normal_model_thornton_ning.h"
