#pragma once
// Test-side helpers for the flow-solver tests. The case set-ups, runs and
// error norms live in fluid/verification.hpp, shared with the validation
// cases (app/validation); this header only adds what the tests alone need.
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "fluid/flags.hpp"
#include "fluid/verification.hpp"
#include "grid/grid.hpp"

namespace hibmpm::test {

using verification::FlowCase;
using verification::gather_natural;
using verification::make_flow_case;
using verification::observed_order;
using verification::set_initial;

/// Three fluid regions across x on a unit-cube grid: 1 below x = 0.4, 2 above x = 0.7, 0 between
/// (the per-region mass correction of two-sided bodies). Exchanges the flags.
inline void mark_three_fluid_regions(NodeFlags& flags) {
  const Grid& g = flags.grid();
  for_each(g.owned(), [&](int i, int j, int k) {
    if (flags(i, j, k) == NodeKind::boundary) return;
    const double x = g.x(i, j, k)[0];
    if (x < 0.4) flags.set(i, j, k, NodeKind::fluid, 1);
    if (x > 0.7) flags.set(i, j, k, NodeKind::fluid, 2);
  });
  flags.exchange();
}

/// max over owned nodes (all ranks) of |q[comp] - exact(x)[comp]| for comp in comps (pressure included).
template <class F>
double max_error(const FlowCase& c, F exact, std::initializer_list<int> comps) {
  const FlowState& q = c.solver->state();
  double e = 0.0;
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    const std::array<double, 4> v = exact(c.grid->x(i, j, k));
    for (int comp : comps) e = std::max(e, std::fabs(q[comp](i, j, k) - v[comp]));
  });
  double all = 0.0;
  MPI_Allreduce(&e, &all, 1, MPI_DOUBLE, MPI_MAX, c.grid->comm());
  return all;
}

inline bool root(MPI_Comm comm = PETSC_COMM_WORLD) { return mpi_rank(comm) == 0; }

/// max |a - b| and max |b| over two gathered fields of the same size.
struct FieldDifference {
  double diff = 0.0, scale = 0.0;
};
inline FieldDifference max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  FieldDifference d;
  for (std::size_t i = 0; i < b.size(); ++i) {
    d.diff = std::max(d.diff, std::fabs(a[i] - b[i]));
    d.scale = std::max(d.scale, std::fabs(b[i]));
  }
  return d;
}

/// max of a rank-local value over PETSC_COMM_WORLD.
inline double global_max(double local) {
  double all = 0.0;
  MPI_Allreduce(&local, &all, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  return all;
}

}  // namespace hibmpm::test
