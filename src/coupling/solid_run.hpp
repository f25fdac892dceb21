#pragma once
// The driver of a solid-only case (bodies, no [grid] and no [fluid]): each
// membrane body is an MPM shell under its internal pressure load, ramped
// over load.ramp_time (coupling/load_ramp.hpp), sub-cycled at its stable step within each
// time.dt. Writes series.csv, surface.pvd (.vtp), points.pvd (.vtu) and
// summary.json; the solid is replicated on every rank and rank 0 writes.
#include <mpi.h>

#include "io/case_config.hpp"
#include "io/case_file.hpp"

namespace hibmpm {

/// Runs the case; returns the process exit code (throws InputError,
/// NumericalError or Interrupted like run_case).
int run_solid_case(const CaseFile& file, CaseConfig cfg, MPI_Comm comm, bool quiet);

}  // namespace hibmpm
