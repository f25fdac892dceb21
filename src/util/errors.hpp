#pragma once
// Error kinds that map one-to-one onto the process exit codes of the CLI.
#include <stdexcept>
#include <string>

namespace hibmpm {

enum ExitCode : int { kExitOk = 0, kExitBadInput = 2, kExitNumerical = 3, kExitInterrupted = 130 };

/// Bad input from a case file, mesh/grid file or the command line (exit 2).
/// The message already names the file, line and key where they are known.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output file that could not be written (disk full, permissions, I/O error): exit 2 like
/// bad input, with the file and the system's reason in the message.
class OutputError : public InputError {
 public:
  using InputError::InputError;
};

/// A numerical failure detected at run time: NaN/Inf, residual blow-up (exit 3).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The run was stopped by SIGINT/SIGTERM after writing a checkpoint (exit 130).
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A physical step abandoned on a stop request, part way through its pseudo iterations: the
/// fluid is back at level n, so the run can write the checkpoint of the last completed step.
class StepInterrupted : public std::runtime_error {
 public:
  explicit StepInterrupted(int pseudo_iterations)
      : std::runtime_error("physical step abandoned on a stop request"), pseudo_iterations(pseudo_iterations) {}
  int pseudo_iterations;  // of the abandoned fluid solve
};

}  // namespace hibmpm
