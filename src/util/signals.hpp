#pragma once
// SIGINT/SIGTERM request a clean stop: the run loop checks the flag once per
// step, writes a checkpoint and exits 130.
#include <mpi.h>

namespace hibmpm {

void install_stop_handlers();
/// True on every rank once any rank received a stop signal (collective).
bool stop_requested(MPI_Comm comm);

}  // namespace hibmpm
