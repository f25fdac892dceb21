#include "bench_probes.hpp"

#include <mpi.h>

#include "grid/generators.hpp"
#include "grid/metrics.hpp"

namespace hibmpm {

namespace {
std::vector<BenchProbe>& registry() {
  static std::vector<BenchProbe> r;
  return r;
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
