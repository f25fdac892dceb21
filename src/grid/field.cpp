#include "grid/field.hpp"

#include <algorithm>
#include <vector>

#include "grid/grid.hpp"
#include "grid/threads.hpp"

namespace hibmpm {

Field::Field(const Grid& grid, std::string name, double value) : grid_(&grid), name_(std::move(name)) {
  HIBMPM_PETSC(DMCreateLocalVector(grid.dm(), local_.out()));
  PetscInt n = 0;
  HIBMPM_PETSC(VecGetLocalSize(local_.get(), &n));
  size_ = static_cast<std::size_t>(n);
  // A sequential Vec's storage does not move for its lifetime, so the pointer
  // may outlive the Get/Restore pair; kernels then index it without PETSc calls.
  PetscScalar* a = nullptr;
  HIBMPM_PETSC(VecGetArray(local_.get(), &a));
  data_ = a;
  HIBMPM_PETSC(VecRestoreArray(local_.get(), &a));
  fill(value);
}

void Field::fill(double v) {
  for_index_chunks(size_, [&](std::size_t b, std::size_t e) { std::fill(data_ + b, data_ + e, v); });
}

void Field::copy_from(const Field& other) {
  for_index_chunks(size_,
                   [&](std::size_t b, std::size_t e) { std::copy(other.data_ + b, other.data_ + e, data_ + b); });
}

void Field::exchange() { exchange({this}); }

void Field::exchange(std::initializer_list<Field*> fields) {
  // All fields in flight at once: the grid's star forest keys each broadcast by its array.
  for (Field* f : fields) f->grid_->begin_ghost_exchange(f->data_);
  for (Field* f : fields) f->grid_->end_ghost_exchange(f->data_);
}

namespace {
// Global vector in natural ordering, scattered to rank 0.
struct NaturalScatter {
  VecHandle global, natural, zero;
  VecScatterHandle scatter;
  explicit NaturalScatter(DM dm) {
    HIBMPM_PETSC(DMCreateGlobalVector(dm, global.out()));
    HIBMPM_PETSC(DMDACreateNaturalVector(dm, natural.out()));
    HIBMPM_PETSC(VecScatterCreateToZero(natural.get(), scatter.out(), zero.out()));
  }
};
}  // namespace

std::vector<double> Field::gather() const {
  DM dm = grid_->dm();
  NaturalScatter s(dm);
  // Owned values only. DMLocalToGlobal with INSERT_VALUES would also copy the
  // ghost entries that wrap onto owned nodes of a periodic axis held by one
  // rank, and ghosts need not hold valid values.
  PetscScalar* g = nullptr;
  HIBMPM_PETSC(VecGetArray(s.global.get(), &g));
  std::size_t at = 0;  // the global vector holds the owned box, i fastest
  for_each(grid_->owned(), [&](int i, int j, int k) { g[at++] = (*this)(i, j, k); });
  HIBMPM_PETSC(VecRestoreArray(s.global.get(), &g));
  HIBMPM_PETSC(DMDAGlobalToNaturalBegin(dm, s.global.get(), INSERT_VALUES, s.natural.get()));
  HIBMPM_PETSC(DMDAGlobalToNaturalEnd(dm, s.global.get(), INSERT_VALUES, s.natural.get()));
  HIBMPM_PETSC(VecScatterBegin(s.scatter.get(), s.natural.get(), s.zero.get(), INSERT_VALUES, SCATTER_FORWARD));
  HIBMPM_PETSC(VecScatterEnd(s.scatter.get(), s.natural.get(), s.zero.get(), INSERT_VALUES, SCATTER_FORWARD));
  std::vector<double> out;
  PetscInt n = 0;
  HIBMPM_PETSC(VecGetLocalSize(s.zero.get(), &n));
  if (n > 0) {
    const PetscScalar* a = nullptr;
    HIBMPM_PETSC(VecGetArrayRead(s.zero.get(), &a));
    out.assign(a, a + n);
    HIBMPM_PETSC(VecRestoreArrayRead(s.zero.get(), &a));
  }
  return out;
}

void Field::scatter(const std::vector<double>& natural) {
  DM dm = grid_->dm();
  NaturalScatter s(dm);
  PetscInt n = 0;
  HIBMPM_PETSC(VecGetLocalSize(s.zero.get(), &n));
  if (n > 0) {
    if (static_cast<std::size_t>(n) != natural.size())
      throw std::invalid_argument("Field::scatter: array size does not match the grid");
    PetscScalar* a = nullptr;
    HIBMPM_PETSC(VecGetArray(s.zero.get(), &a));
    std::copy(natural.begin(), natural.end(), a);
    HIBMPM_PETSC(VecRestoreArray(s.zero.get(), &a));
  }
  HIBMPM_PETSC(VecScatterBegin(s.scatter.get(), s.zero.get(), s.natural.get(), INSERT_VALUES, SCATTER_REVERSE));
  HIBMPM_PETSC(VecScatterEnd(s.scatter.get(), s.zero.get(), s.natural.get(), INSERT_VALUES, SCATTER_REVERSE));
  HIBMPM_PETSC(DMDANaturalToGlobalBegin(dm, s.natural.get(), INSERT_VALUES, s.global.get()));
  HIBMPM_PETSC(DMDANaturalToGlobalEnd(dm, s.natural.get(), INSERT_VALUES, s.global.get()));
  HIBMPM_PETSC(DMGlobalToLocal(dm, s.global.get(), INSERT_VALUES, local_.get()));
}

}  // namespace hibmpm
