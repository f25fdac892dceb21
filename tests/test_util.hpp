#pragma once
// Helpers shared by the test programs.
#include <fmt/format.h>
#include <mpi.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace hibmpm::testing {

/// An empty directory per test name and rank count under $HIBMPM_TEST_TMP, so
/// that the serial and mpirun variants of a test may run at once. Collective.
inline std::filesystem::path scratch_dir(const std::string& name, MPI_Comm comm = MPI_COMM_WORLD) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const char* tmp = std::getenv("HIBMPM_TEST_TMP");
  const std::filesystem::path dir =
      std::filesystem::path(tmp ? tmp : std::filesystem::temp_directory_path()) / fmt::format("{}_np{}", name, size);
  if (rank == 0) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  MPI_Barrier(comm);
  return dir;
}

}  // namespace hibmpm::testing
