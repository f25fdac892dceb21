// One flow residual evaluation (halo exchange, boundary conditions, all
// fluxes) on the lid-driven cube at 32^3, 64^3, 101^3 (the ten Cate grid's
// row length) and 128^3, in nodes per second, and
// one FAS multigrid V-cycle at 33^3 and 65^3. Runs under mpirun as well.
#include <benchmark/benchmark.h>

#include <cmath>

#include "bench_main.hpp"
#include "fluid/verification.hpp"

namespace hibmpm {
namespace {

verification::FlowCase make_case(int n, int levels) {
  FluidParams p = verification::lid_cavity_params(1000.0);
  p.multigrid_levels = levels;
  verification::FlowCase c = verification::make_lid_cavity(PETSC_COMM_WORLD, n, p, 1.5);
  verification::set_initial(c, [](const Vec3& x) {
    return std::array<double, 4>{std::cos(3 * x[0]) * x[1], std::sin(2 * x[1]) * x[2], x[0] * (1 - x[0]) * x[2],
                                 std::sin(5 * x[2]) * x[0]};
  });
  return c;
}

void residual_evaluation(benchmark::State& state) {
  verification::FlowCase c = make_case(int(state.range(0)), 1);
  FlowState r(*c.grid, "bench_R_");
  for (auto _ : state) c.solver->compute_residual(r);
  state.SetItemsProcessed(state.iterations() * c.grid->node_count());
}

// One steady multigrid cycle (the RK smoother on every level and the transfers).
void multigrid_cycle(benchmark::State& state) {
  verification::FlowCase c = make_case(int(state.range(0)), 6);
  for (auto _ : state) c.solver->solve_steady(1, 0.0);
  state.SetItemsProcessed(state.iterations() * c.grid->node_count());
}

}  // namespace
}  // namespace hibmpm

int main(int argc, char** argv) {
  const hibmpm::MpiBenchmark cases[] = {{"residual_evaluation", hibmpm::residual_evaluation, 32, 200},
                                        {"residual_evaluation", hibmpm::residual_evaluation, 64, 20},
                                        {"residual_evaluation", hibmpm::residual_evaluation, 101, 5},
                                        {"residual_evaluation", hibmpm::residual_evaluation, 128, 3},
                                        {"multigrid_cycle", hibmpm::multigrid_cycle, 33, 20},
                                        {"multigrid_cycle", hibmpm::multigrid_cycle, 65, 3}};
  return hibmpm::run_mpi_benchmarks(argc, argv, cases);
}
