#pragma once
// One run of a case: build the grid and solvers from the case file, step in
// time, write fields, series, checkpoints and summary.json. Physics kernels
// are handed plain data; this is the one place that knows the case file.
#include <mpi.h>

#include <string>
#include <vector>

namespace hibmpm {

struct RunOptions {
  std::string case_file;   // empty when resuming
  std::string out_dir;     // empty: output.dir or out/<case name>/
  std::string resume_dir;  // output folder of the run to continue
  std::vector<std::string> overrides;
  bool quiet = false;
};

/// Runs the case; returns the process exit code (throws InputError,
/// NumericalError or Interrupted, mapped to exit codes by the caller).
int run_case(const RunOptions& options, MPI_Comm comm);

}  // namespace hibmpm
