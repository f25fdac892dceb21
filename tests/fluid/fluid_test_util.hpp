#pragma once
// Shared set-up for the flow-solver tests: a grid, its metrics and a solver,
// analytic initial states and error norms over owned nodes (all ranks).
#include <mpi.h>

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <vector>

#include "fluid/solver.hpp"
#include "grid/generators.hpp"
#include "grid/grid.hpp"
#include "grid/metrics.hpp"

namespace hibmpm::test {

inline constexpr double kPi = std::numbers::pi;

struct FluidCase {
  std::unique_ptr<Grid> grid;
  std::unique_ptr<Metrics> metrics;
  std::unique_ptr<FluidSolver> solver;
};

inline FluidCase make_case(MPI_Comm comm, const GridRecipe& recipe, const FluidParams& params,
                           const BoundaryConditions& bcs) {
  FluidCase c;
  c.grid = std::make_unique<Grid>(comm, recipe.layout, recipe.map);
  c.metrics = std::make_unique<Metrics>(*c.grid);
  c.solver = std::make_unique<FluidSolver>(*c.grid, *c.metrics, params, bcs);
  return c;
}

/// q(x) = f(x) = (p, u, v, w) on the owned nodes, then solver.initialize().
template <class F>
void set_initial(FluidCase& c, F f) {
  FlowState& q = c.solver->state();
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    const std::array<double, 4> v = f(c.grid->x(i, j, k));
    for (int comp = 0; comp < 4; ++comp) q[comp](i, j, k) = v[comp];
  });
  c.solver->initialize();
}

/// max over owned nodes (all ranks) of |q[comp] - exact(x)[comp]| for comp in comps.
template <class F>
double max_error(const FluidCase& c, F exact, std::initializer_list<int> comps) {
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

inline double observed_order(double e_coarse, double e_fine, double ratio = 2.0) {
  return std::log(e_coarse / e_fine) / std::log(ratio);
}

/// Owned values of f in natural order (i fastest) on rank 0, empty elsewhere.
/// (Field::gather() throws on periodic grids with PETSc 3.18: DMLocalToGlobal
/// INSERT_VALUES is unsupported there, so the tests gather by hand.)
inline std::vector<double> gather_natural(const Field& f) {
  const Grid& g = f.grid();
  std::vector<double> mine;
  std::vector<long long> idx;
  for_each(g.owned(), [&](int i, int j, int k) {
    mine.push_back(f(i, j, k));
    idx.push_back((1LL * k * g.n()[1] + j) * g.n()[0] + i);
  });
  const int size = mpi_size(g.comm()), rank = mpi_rank(g.comm());
  int count = int(mine.size());
  std::vector<int> counts(size), displs(size);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, g.comm());
  int total = 0;
  for (int r = 0; r < size; ++r) displs[r] = total, total += counts[r];
  std::vector<double> vals(rank == 0 ? total : 0);
  std::vector<long long> where(rank == 0 ? total : 0);
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, vals.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, g.comm());
  MPI_Gatherv(idx.data(), count, MPI_LONG_LONG, where.data(), counts.data(), displs.data(), MPI_LONG_LONG, 0,
              g.comm());
  std::vector<double> out;
  if (rank == 0) {
    out.assign(std::size_t(g.node_count()), 0.0);
    for (int q = 0; q < total; ++q) out[std::size_t(where[q])] = vals[q];
  }
  return out;
}

inline bool root(MPI_Comm comm = PETSC_COMM_WORLD) { return mpi_rank(comm) == 0; }

}  // namespace hibmpm::test
