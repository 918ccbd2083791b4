// Parallel HDF5 output of the fluid (fluid/src/io/hdf5_io.cpp is the only code that includes
// HDF5): field files with an XDMF sidecar that ParaView opens, and restart files that continue a
// run to the same result at any rank count.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "movbed/fluid/solver.h"

namespace movbed::fluid::io {

// Cell-centred fields u, v, w (face means), p, f, alpha_s, nu_t as datasets of shape
// (nz, ny, nx), with attributes time and step. Collective.
void write_fields(const std::string& path, Solver& solver);

// XDMF time series listing (h5 file name relative to the xdmf file, time); rank 0 writes.
void write_xdmf(const std::string& xdmf_path, const Grid& grid,
                const std::vector<std::pair<std::string, double>>& entries);

// Restart: raw staggered velocity, p, f, alpha_s, nu_t, time, step and the previous time step.
// read_restart throws std::runtime_error naming the file if it is missing or its grid differs.
void write_restart(const std::string& path, Solver& solver);
void read_restart(const std::string& path, Solver& solver);

}  // namespace movbed::fluid::io
