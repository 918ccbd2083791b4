// movbed: LIGGGHTS with movbed's styles. Usage as `liggghts`: mpirun -np N movbed -in in.case
#include <mpi.h>

#include <cstdio>
#include <string>

#include "movbed/coupler/launcher.h"
#include "style_table.h"

int main(int argc, char** argv) {
  const std::string node_copy = movbed::coupler::choose_node_copy();  // read by MPI_Init
  MPI_Init(&argc, &argv);
  // NOTE: line-buffered output, so that a LIGGGHTS error->one() message reaches a pipe or file
  // before MPI_Abort ends the process (block-buffered stdout loses it).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const int code = movbed::coupler::run_liggghts_with_styles(
      argc, argv, movbed::app::movbed_styles(), node_copy);
  MPI_Finalize();
  return code;
}
