#pragma once
// Failures that stay collective: an exception on one rank (an output file that cannot be
// written, say) must not leave the other ranks waiting in the next collective call.
#include <mpi.h>

#include <functional>

namespace hibmpm {

/// Runs `action` on every rank. If it throws on any rank, every rank throws: the failing ranks
/// their own exception, the others one of the same kind (InputError, NumericalError, else
/// std::runtime_error) with the message of the lowest failing rank. Collective.
void run_collectively(MPI_Comm comm, const std::function<void()>& action);

}  // namespace hibmpm
