// GoogleTest main with PETSc/MPI initialised once; only rank 0 prints.
#include <gtest/gtest.h>

#include "grid/petsc.hpp"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  hibmpm::PetscSession petsc(&argc, &argv);
  if (hibmpm::mpi_rank(PETSC_COMM_WORLD) != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
