#pragma once
// Thin RAII over the PETSc objects we use, so that physics code never calls
// PetscObjectDestroy by hand and every PETSc error becomes a C++ exception.
#include <petscdmda.h>
#include <petscsf.h>

#include <utility>

namespace hibmpm {

/// Throws std::runtime_error naming the failed call when ierr != 0.
void petsc_check(PetscErrorCode ierr, const char* call);
#define HIBMPM_PETSC(call) ::hibmpm::petsc_check((call), #call)

template <class T, PetscErrorCode (*Destroy)(T*)>
class PetscHandle {
 public:
  PetscHandle() = default;
  explicit PetscHandle(T h) : h_(h) {}
  PetscHandle(const PetscHandle&) = delete;
  PetscHandle& operator=(const PetscHandle&) = delete;
  PetscHandle(PetscHandle&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  PetscHandle& operator=(PetscHandle&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  ~PetscHandle() { reset(); }
  void reset() {
    if (h_) Destroy(&h_);
    h_ = nullptr;
  }
  T get() const { return h_; }
  T* out() {
    reset();
    return &h_;
  }
  explicit operator bool() const { return h_ != nullptr; }

 private:
  T h_ = nullptr;
};

using DMHandle = PetscHandle<DM, DMDestroy>;
using VecHandle = PetscHandle<Vec, VecDestroy>;
using VecScatterHandle = PetscHandle<VecScatter, VecScatterDestroy>;
using PetscSFHandle = PetscHandle<PetscSF, PetscSFDestroy>;

/// PetscInitialize/PetscFinalize for the lifetime of main().
class PetscSession {
 public:
  PetscSession(int* argc, char*** argv);
  PetscSession(const PetscSession&) = delete;
  PetscSession& operator=(const PetscSession&) = delete;
  ~PetscSession();
};

inline int mpi_rank(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}
inline int mpi_size(MPI_Comm comm) {
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

}  // namespace hibmpm
