// The `movbed` program: a drop-in for `liggghts` that adds movbed's styles before the script.
#pragma once

#include <string>
#include <vector>

#include "movbed/coupler/style_registry.h"

namespace movbed::coupler {

// Runs LIGGGHTS on MPI_COMM_WORLD with LIGGGHTS' own command-line switches (-in, -var, -log,
// -echo, -screen, -suffix, ...) after registering `styles`. With -h/-help it prints LIGGGHTS'
// help followed by `styles`. Returns the process exit code (1 if a style name is refused).
// MPI must be initialised by the caller; LIGGGHTS errors end the process as in `liggghts`.
// `note` (from choose_node_copy) goes to the screen and the log with the launcher's banner.
int run_liggghts_with_styles(int argc, char** argv, const std::vector<StyleEntry>& styles,
                             const std::string& note = "");

// Before MPI_Init: how Open MPI copies a message between two ranks on one node. Its default
// copies it from one process into the other in the kernel (CMA: a system call per message).
// Where the kernel isolates page tables (PTI: /sys/devices/system/cpu/vulnerabilities/meltdown
// says so, common in virtual machines) every system call costs more, and a copy in and out of
// shared memory is faster for the messages of a step, below about 64 KB (the NOTE in
// launcher.cpp). There, unless the environment or an Open MPI parameter file sets it already,
// this sets the parameter btl_vader_single_copy_mechanism to none (OMPI_MCA_... in the
// environment, which MPI_Init reads) and returns the line for the log; otherwise "". Built
// without Open MPI: nothing.
std::string choose_node_copy();

// choose_node_copy's rule: copy through shared memory where `meltdown` (the kernel's line in
// vulnerabilities/meltdown) names PTI, unless the user has chosen already.
bool copy_through_shared_memory(const std::string& meltdown, bool user_chose);

}  // namespace movbed::coupler
