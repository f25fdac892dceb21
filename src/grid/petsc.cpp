#include "grid/petsc.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace hibmpm {

void petsc_check(PetscErrorCode ierr, const char* call) {
  if (ierr == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(ierr, &text, nullptr);
  throw std::runtime_error(fmt::format("PETSc call failed ({}): {}", text ? text : "unknown error", call));
}

PetscSession::PetscSession(int* argc, char*** argv) {
  // No PETSc options file and no signal handler: hibmpm installs its own for checkpoints.
  HIBMPM_PETSC(PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr));
  HIBMPM_PETSC(PetscInitialize(argc, argv, nullptr, nullptr));
  HIBMPM_PETSC(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr));
}

PetscSession::~PetscSession() { PetscFinalize(); }

}  // namespace hibmpm
