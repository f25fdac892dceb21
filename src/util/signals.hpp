#pragma once
// SIGINT/SIGTERM request a clean stop: the fluid solver checks the flag before
// every pseudo iteration of a physical step (abandoning the step back to level n),
// the run loop after every step; the run writes a checkpoint and exits 130.
#include <mpi.h>

namespace hibmpm {

void install_stop_handlers();
/// True on every rank once any rank received a stop signal (collective).
bool stop_requested(MPI_Comm comm);

}  // namespace hibmpm
