#include "util/collective.hpp"

#include <exception>
#include <stdexcept>
#include <string>

#include "util/errors.hpp"

namespace hibmpm {

void run_collectively(MPI_Comm comm, const std::function<void()>& action) {
  enum Kind : int { kNone, kInput, kNumerical, kOther };
  std::exception_ptr error;
  int kind = kNone;
  std::string message;
  try {
    action();
  } catch (const InputError& e) {
    error = std::current_exception(), kind = kInput, message = e.what();
  } catch (const NumericalError& e) {
    error = std::current_exception(), kind = kNumerical, message = e.what();
  } catch (const std::exception& e) {
    error = std::current_exception(), kind = kOther, message = e.what();
  } catch (...) {
    error = std::current_exception(), kind = kOther, message = "unknown exception";
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  int first = kind != kNone ? rank : size;
  MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size) return;
  // Every rank takes part in the broadcasts, the failing ones included, before anyone throws.
  int length = int(message.size());
  MPI_Bcast(&kind, 1, MPI_INT, first, comm);
  MPI_Bcast(&length, 1, MPI_INT, first, comm);
  std::string first_message = rank == first ? message : std::string(std::size_t(length), '\0');
  MPI_Bcast(first_message.data(), length, MPI_CHAR, first, comm);
  if (error) std::rethrow_exception(error);
  message = first_message;
  if (kind == kInput) throw InputError(message);
  if (kind == kNumerical) throw NumericalError(message);
  throw std::runtime_error(message);
}

}  // namespace hibmpm
