#pragma once
// A scalar nodal field on the ghosted local patch of a Grid, stored as one
// contiguous array (structure of arrays: one Field per quantity).
#include <initializer_list>
#include <string>
#include <vector>

#include "grid/index.hpp"
#include "grid/petsc.hpp"

namespace hibmpm {

class Grid;

class Field {
 public:
  Field(const Grid& grid, std::string name, double value = 0.0);
  Field(Field&&) noexcept = default;
  Field& operator=(Field&&) noexcept = default;
  Field(const Field&) = delete;
  Field& operator=(const Field&) = delete;

  const std::string& name() const { return name_; }
  const Grid& grid() const { return *grid_; }
  double* data() { return data_; }
  const double* data() const { return data_; }
  std::size_t size() const { return size_; }
  double& operator()(int i, int j, int k);
  double operator()(int i, int j, int k) const;

  void fill(double v);
  void copy_from(const Field& other);
  /// Replaces the ghost values of interior and periodic neighbours by their owners' values.
  void exchange();
  /// Exchanges several fields, all in flight at once.
  static void exchange(std::initializer_list<Field*> fields);

  /// Owned values in natural order (i fastest) on rank 0; empty elsewhere.
  std::vector<double> gather() const;
  /// Sets the owned values from a natural-order array given on rank 0 (ignored elsewhere).
  void scatter(const std::vector<double>& natural);

 private:
  const Grid* grid_;
  std::string name_;
  VecHandle local_;
  double* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace hibmpm
