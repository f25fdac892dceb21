#include "bench_probes.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>

#include "grid/generators.hpp"
#include "grid/metrics.hpp"

namespace hibmpm {

namespace {
std::vector<BenchProbe>& registry() {
  static std::vector<BenchProbe> r;
  return r;
}

// Median wall time of `reps` calls, agreed over ranks (the slowest rank counts).
template <class F>
double median_seconds(MPI_Comm comm, int reps, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    MPI_Barrier(comm);
    const auto t0 = std::chrono::steady_clock::now();
    f();
    double local = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), worst = 0;
    MPI_Allreduce(&local, &worst, 1, MPI_DOUBLE, MPI_MAX, comm);
    t.push_back(worst);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

const bool grid_probes = register_bench(
    {"grid", "halo exchange of 4 fields and metric construction on a perturbed 64^3 grid", [](MPI_Comm comm) {
       const int n = 64;
       auto recipe = cartesian_grid({n, n, n}, Vec3::Zero(), Vec3::Ones(), {false, false, false});
       Grid grid(comm, recipe.layout, recipe.map);
       Field a(grid, "a", 1.0), b(grid, "b", 2.0), c(grid, "c", 3.0), d(grid, "d", 4.0);
       const double exchange = median_seconds(comm, 21, [&] { Field::exchange({&a, &b, &c, &d}); });
       const double metrics = median_seconds(comm, 5, [&] { Metrics m(grid); });
       const double nodes = double(grid.node_count());
       return BenchNumbers{{"halo_exchange_4_fields_s", exchange},
                           {"metrics_ns_per_node", 1e9 * metrics / nodes},
                           {"grid_nodes", nodes}};
     }});
}  // namespace

bool register_bench(BenchProbe p) {
  registry().push_back(std::move(p));
  return true;
}

const std::vector<BenchProbe>& bench_probes() { return registry(); }

}  // namespace hibmpm
