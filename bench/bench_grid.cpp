// Grid kernels in nodes per second: the halo exchange of four fields (the
// flow state p, u, v, w of every pseudo-time stage) and the construction of
// the metrics, on 32^3 and 64^3 grids. Also runs under mpirun, where rank 0
// reports and every rank runs the same fixed number of iterations, because
// the exchange is collective and per-rank iteration tuning would deadlock.
#include <benchmark/benchmark.h>

#include <string>

#include "bench_main.hpp"

#include "grid/generators.hpp"
#include "grid/metrics.hpp"

namespace hibmpm {
namespace {

// Periodic in z, so the exchange also wraps across a seam.
Grid make_grid(int n) {
  const GridRecipe r = cartesian_grid({n, n, n}, Vec3::Zero(), Vec3::Ones(), {false, false, true});
  return Grid(PETSC_COMM_WORLD, r.layout, r.map);
}

void halo_exchange_4_fields(benchmark::State& state) {
  const Grid g = make_grid(int(state.range(0)));
  Field p(g, "p", 1.0), u(g, "u", 2.0), v(g, "v", 3.0), w(g, "w", 4.0);
  for (auto _ : state) Field::exchange({&p, &u, &v, &w});
  state.SetItemsProcessed(state.iterations() * g.node_count());
}

void metrics_construction(benchmark::State& state) {
  const Grid g = make_grid(int(state.range(0)));
  for (auto _ : state) {
    const Metrics m(g);
    benchmark::DoNotOptimize(m.volume.data());
  }
  state.SetItemsProcessed(state.iterations() * g.node_count());
}

}  // namespace
}  // namespace hibmpm

int main(int argc, char** argv) {
  const hibmpm::MpiBenchmark cases[] = {{"halo_exchange_4_fields", hibmpm::halo_exchange_4_fields, 32, 5000},
                                        {"halo_exchange_4_fields", hibmpm::halo_exchange_4_fields, 64, 500},
                                        {"metrics_construction", hibmpm::metrics_construction, 32, 20},
                                        {"metrics_construction", hibmpm::metrics_construction, 64, 3}};
  return hibmpm::run_mpi_benchmarks(argc, argv, cases);
}
