// The MPI engine of `alula sweep`, compiled into the binary when CMake finds MPI
// (ALULA_WITH_MPI).
#pragma once

#include "alula/kernel/sweep.hpp"

namespace alula::app {

// Whether this process was started by mpirun (or another PMI launcher).
bool under_mpirun();
// MPI_Init, the sweep with rank 0 handing out cases, MPI_Finalize; the worst status of
// the ranks.
int run_sweep_under_mpi(kernel::sweep::Options o);

}  // namespace alula::app
