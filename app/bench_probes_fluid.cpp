// Performance probe of the flow solver: one residual evaluation (halo
// exchange, boundary conditions, convective, pressure, viscous and JST
// fluxes, compatibility correction) on the 64^3 lid-driven cube, in node
// updates per second and effective bytes per second, next to the STREAM
// triad bandwidth measured in the same run. Run under mpirun for 2 ranks.
#include <fmt/format.h>
#include <mpi.h>

#include <cmath>
#include <vector>

#include "bench_probes.hpp"
#include "fluid/verification.hpp"

namespace hibmpm {
namespace {

// Compulsory memory traffic per node of one residual evaluation: read Q (4
// doubles), the face vectors and g^{rl} of three faces (18), the volume (1),
// write R (4); the flag and closure bytes (4) are counted too.
constexpr double kResidualBytesPerNode = (4 + 18 + 1 + 4) * 8.0 + 4.0;

// STREAM triad a = b + s c over arrays far larger than the caches, bytes per
// second summed over the ranks (every rank runs it at once, as the solver does).
double stream_triad_bytes_per_s(MPI_Comm comm) {
  const std::size_t n = std::size_t(1) << 23;  // 64 MiB per array
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 3.0;
  const double t = median_seconds(comm, 7, [&] {
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
  });
  if (a[n / 2] != 7.0) return 0.0;  // the loop ran
  return double(mpi_size(comm)) * 24.0 * double(n) / t;
}

const bool residual_probe = register_bench(
    {"residual", "one flow residual evaluation on the 64^3 lid-driven cube (Re = 1000, JST in all equations)",
     [](MPI_Comm comm) {
       const int n = 64;
       const FluidParams p = verification::lid_cavity_params(1000.0);
       verification::FlowCase c = verification::make_lid_cavity(comm, n, p, 1.5);
       // A non-trivial state, so that no branch or value is special.
       verification::set_initial(c, [](const Vec3& x) {
         return std::array<double, 4>{std::cos(3 * x[0]) * x[1], std::sin(2 * x[1]) * x[2], x[0] * (1 - x[0]) * x[2],
                                      std::sin(5 * x[2]) * x[0]};
       });
       FlowState r(*c.grid, "bench_R_");
       const double t = median_seconds(comm, 15, [&] { c.solver->compute_residual(r); });
       const double nodes = double(c.grid->node_count());
       const double updates = nodes / t;
       const double bytes = kResidualBytesPerNode * updates;
       const double triad = stream_triad_bytes_per_s(comm);
       return BenchNumbers{{"residual_cell_updates_per_s", updates},
                           {"residual_effective_bytes_per_s", bytes},
                           {"bytes_per_cell", kResidualBytesPerNode},
                           {"stream_triad_bytes_per_s", triad},
                           {"residual_roofline_fraction", triad > 0 ? bytes / triad : 0.0},
                           {"residual_grid_nodes", nodes}};
     }});

}  // namespace
}  // namespace hibmpm
