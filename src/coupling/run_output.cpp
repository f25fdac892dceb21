#include "coupling/run_output.hpp"

#include <fmt/format.h>

#include <string>

#include "grid/petsc.hpp"
#include "util/atomic_file.hpp"
#include "util/errors.hpp"

namespace hibmpm {

namespace fs = std::filesystem;

void prepare_output_dir(const fs::path& dir, MPI_Comm comm) {
  std::string problem;
  if (mpi_rank(comm) == 0) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
      problem = fmt::format("cannot create output folder '{}': {}", dir.string(), ec.message());
    } else {
      try {
        write_file_atomic(dir / ".write-test", "ok\n");
        fs::remove(dir / ".write-test", ec);
      } catch (const std::exception&) {
        problem = fmt::format("output folder '{}' is not writable", dir.string());
      }
    }
  }
  int len = int(problem.size());
  MPI_Bcast(&len, 1, MPI_INT, 0, comm);
  problem.resize(std::size_t(len));
  MPI_Bcast(problem.data(), len, MPI_CHAR, 0, comm);
  if (!problem.empty()) throw InputError(problem);
}

}  // namespace hibmpm
