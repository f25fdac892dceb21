// Performance probes of the flow solver. `residual`: one residual evaluation
// (halo exchange, boundary conditions, convective, pressure, viscous and JST
// fluxes, compatibility correction) on the 64^3 lid-driven cube, in node
// updates per second, and its place under the roofline of this machine: the
// STREAM triad bandwidth and the peak flop rate measured in the same run.
// `scaling`: multigrid cycles of the 129^3 cube on one rank and on all, and
// the memory per node, one thread per rank. Run under mpirun for 2 ranks. `threads`: the
// same cycle on one rank with one thread and with the rank's threads.
#include <fmt/format.h>
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "bench_probes.hpp"
#include "fluid/verification.hpp"
#include "grid/metrics.hpp"
#include "grid/threads.hpp"

namespace hibmpm {
namespace {

// Per node of one residual evaluation, counted from src/fluid/residual.cpp (a square root
// and a compare count as one flop, selects as none). Memory: read Q (4 doubles), the face
// metrics of three faces (rectilinear: S^l_l and g^{ll}, 6; general: S^l and g^{rl}, 18;
// uniform: none), the volume (1; uniform: none), write R (4), plus the closure and flag bytes (4).
struct KernelCost {
  double flops, bytes;
};
constexpr KernelCost kRectilinearCost{3 * 85.0 + 26.0, (4 + 6 + 1 + 4) * 8.0 + 4.0};
constexpr KernelCost kGeneralCost{3 * 133.0 + 26.0, (4 + 18 + 1 + 4) * 8.0 + 4.0};
constexpr KernelCost kUniformCost{kRectilinearCost.flops, (4 + 4) * 8.0 + 4.0};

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

// 96 independent multiply-add chains held in registers, enough to cover the latency of
// every vector pipe at the widest vectors the build uses; returns their sum, so that the
// loop is kept. The array is local to this function, so nothing forces it to memory.
[[gnu::noinline]] double multiply_add_chains(long reps) {
  constexpr int chains = 96;
  double x[chains];
  for (int i = 0; i < chains; ++i) x[i] = 1.0 + 1e-3 * i;
  const double a = 0.999999, b = 1e-7;
  for (long r = 0; r < reps; ++r)
#pragma GCC unroll 96
    for (int i = 0; i < chains; ++i) x[i] = x[i] * a + b;
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum;
}

// Peak flop rate of this core, summed over the ranks.
double peak_flops_per_s(MPI_Comm comm) {
  constexpr long reps = 1L << 20;
  double sum = 0.0;
  const double t = median_seconds(comm, 5, [&] { sum += multiply_add_chains(reps); });
  if (!std::isfinite(sum)) return 0.0;
  return double(mpi_size(comm)) * 2.0 * 96.0 * double(reps) / t;
}

// Fraction of the roofline bound min(peak flops, flops/byte x triad bandwidth) reached.
double roofline_fraction(double updates_per_s, const KernelCost& k, double peak, double triad) {
  const double bound = std::min(peak, k.flops / k.bytes * triad);
  return bound > 0 ? updates_per_s * k.flops / bound : 0.0;
}

const bool residual_probe = register_bench(
    {"residual",
     "one flow residual evaluation on the 64^3 lid-driven cube (Re = 1000, JST in all equations), with the "
     "rectilinear kernel the grid selects and with the general curvilinear one; and on the uniform 64^3 cube with "
     "the uniform kernel",
     [](MPI_Comm comm) {
       const int n = 64;
       const FluidParams p = verification::lid_cavity_params(1000.0);
       verification::FlowCase c = verification::make_lid_cavity(comm, n, p, 1.5);
       // A non-trivial state, so that no branch or value is special.
       const auto initial = [](const Vec3& x) {
         return std::array<double, 4>{std::cos(3 * x[0]) * x[1], std::sin(2 * x[1]) * x[2], x[0] * (1 - x[0]) * x[2],
                                      std::sin(5 * x[2]) * x[0]};
       };
       verification::set_initial(c, initial);
       FlowState r(*c.grid, "bench_R_");
       // One thread: the triad and the flop probes measure one core.
       const ScopedThreadCount one_core(1);
       const double nodes = double(c.grid->node_count());
       const double rect = nodes / median_seconds(comm, 15, [&] { c.solver->compute_residual(r); });
       // The general kernel on the same grid: its work does not depend on the metric values.
       c.metrics->rectilinear = false;
       const double general = nodes / median_seconds(comm, 15, [&] { c.solver->compute_residual(r); });
       c.metrics->rectilinear = true;
       verification::FlowCase cu = verification::make_lid_cavity(comm, n, p);
       verification::set_initial(cu, initial);
       FlowState ru(*cu.grid, "bench_R_uniform_");
       const double uniform = nodes / median_seconds(comm, 15, [&] { cu.solver->compute_residual(ru); });
       const double triad = stream_triad_bytes_per_s(comm);
       const double peak = peak_flops_per_s(comm);
       return BenchNumbers{
           {"residual_cell_updates_per_s", rect},
           {"residual_flops_per_s", rect * kRectilinearCost.flops},
           {"residual_effective_bytes_per_s", rect * kRectilinearCost.bytes},
           {"bytes_per_cell", kRectilinearCost.bytes},
           {"flops_per_cell", kRectilinearCost.flops},
           {"residual_roofline_fraction", roofline_fraction(rect, kRectilinearCost, peak, triad)},
           {"residual_general_cell_updates_per_s", general},
           {"residual_general_roofline_fraction", roofline_fraction(general, kGeneralCost, peak, triad)},
           {"residual_uniform_cell_updates_per_s", uniform},
           {"residual_uniform_roofline_fraction", roofline_fraction(uniform, kUniformCost, peak, triad)},
           {"stream_triad_bytes_per_s", triad},
           {"peak_flops_per_s", peak},
           {"residual_grid_nodes", nodes}};
     }});

// Resident memory of this process in bytes (Linux /proc), 0 where unavailable.
double resident_bytes() {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmRSS:", 0) == 0) return 1024.0 * std::stod(line.substr(6));  // in kB
  return 0.0;
}

// Seconds per FAS V-cycle of the steady 129^3 cube on `comm` (median of 5 timings of two
// cycles each, continuing from the state the previous ones left), and the memory the case
// and its first cycles added to the process, per node. Exact only for the first case the
// process builds (`hibmpm bench scaling` alone): a later one reuses memory the allocator kept.
struct CycleCost {
  double seconds = 0.0, bytes_per_node = 0.0;
};
CycleCost multigrid_cycle_cost(MPI_Comm comm, int n, int threads) {
  const ScopedThreadCount count(threads);
  const double rss0 = resident_bytes();
  verification::FlowCase c = verification::make_lid_cavity(comm, n, verification::lid_cavity_params(1000.0), 1.5);
  c.solver->solve_steady(2, 0.0);  // warm-up: every buffer allocated
  CycleCost out;
  out.bytes_per_node = (resident_bytes() - rss0) / double(c.grid->node_count());
  out.seconds = median_seconds(comm, 5, [&] { c.solver->solve_steady(2, 0.0); }) / 2.0;
  return out;
}

// The cycle cost of the 129^3 cube on rank 0 alone (the other ranks wait), known to all ranks.
CycleCost multigrid_cycle_cost_on_rank_zero(MPI_Comm comm, int n, int threads) {
  MPI_Comm alone = MPI_COMM_NULL;
  MPI_Comm_split(comm, mpi_rank(comm) == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  CycleCost cost;
  if (alone != MPI_COMM_NULL) {
    cost = multigrid_cycle_cost(alone, n, threads);
    MPI_Comm_free(&alone);
  }
  MPI_Bcast(&cost.seconds, 1, MPI_DOUBLE, 0, comm);
  MPI_Bcast(&cost.bytes_per_node, 1, MPI_DOUBLE, 0, comm);
  return cost;
}

const bool scaling_probe = register_bench(
    {"scaling",
     "strong scaling of the steady 129^3 lid-driven cube (Re = 1000, FAS multigrid V-cycles): the cycle on rank 0 "
     "alone and on all ranks, and the memory per node",
     [](MPI_Comm comm) {
       const int n = 129;
       // One rank alone first (the others wait), then all of them, in the same run.
       const CycleCost one = multigrid_cycle_cost_on_rank_zero(comm, n, 1);
       BenchNumbers out{{"multigrid_cycle_s_1_rank", one.seconds},
                        {"memory_bytes_per_node", one.bytes_per_node},
                        {"scaling_grid_nodes", double(n) * n * n}};
       const int ranks = mpi_size(comm);
       if (ranks > 1) {
         const CycleCost all = multigrid_cycle_cost(comm, n, 1);
         out.push_back({fmt::format("multigrid_cycle_s_{}_ranks", ranks), all.seconds});
         out.push_back({fmt::format("speedup_{}_ranks", ranks), one.seconds / all.seconds});
       }
       return out;
     }});

const bool threads_probe = register_bench(
    {"threads",
     "OpenMP threads inside a rank: the FAS V-cycle of the steady 129^3 cube on rank 0 with one thread and with "
     "the rank's threads (OMP_NUM_THREADS, else its cores; one under mpirun on a full node)",
     [](MPI_Comm comm) {
       const int n = 129, threads = omp_get_max_threads();
       BenchNumbers out;  // the thread count itself is in every bench report (threads_per_rank)
       if (threads > 1) {
         const double one = multigrid_cycle_cost_on_rank_zero(comm, n, 1).seconds;
         const double all = multigrid_cycle_cost_on_rank_zero(comm, n, threads).seconds;
         out.push_back({fmt::format("multigrid_cycle_s_{}_threads", threads), all});
         out.push_back({fmt::format("speedup_{}_threads", threads), one / all});
       }
       return out;
     }});

}  // namespace
}  // namespace hibmpm
