// Performance probe of the MPM solid: material-point updates per second (one update = one point
// through the steps (1)-(12) of one solid step) for a volumetric neo-Hookean block of about
// 1e4, 1e5 and 1e6 points. The solid is replicated on every rank, so each rank runs the same work.
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "bench_probes.hpp"
#include "solid/mpm_solver.hpp"

namespace hibmpm {
namespace {

// Block of n x n x n points (spacing h/2) set moving with a shear velocity so that every step
// does real work; returns point updates per second over `steps` steps after one warm-up step.
double point_updates_per_second(int n, int steps) {
  const double h = 0.1, d = h / 2;
  MaterialPoints pts = fill_volume(box_surface(Vec3::Zero(), Vec3::Constant(n * d)), d, 1.0);
  for (std::size_t s = 0; s < pts.size(); ++s) pts.v[s] = Vec3(0.01 * pts.x[s].z(), 0, 0);
  MpmParams prm;
  prm.h = h;
  MpmSolver solver(std::move(pts), neo_hookean_from_young(1.0, 0.3), 1.0, prm);
  const double dt = solver.stable_dt();
  solver.step(dt);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) solver.step(dt);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return double(solver.points().size()) * steps / secs;
}

const bool solid_probe = register_bench(
    {"mpm", "MPM material-point updates per second (volumetric neo-Hookean block, FLIP/PIC, trilinear)",
     [](MPI_Comm) {
       BenchNumbers out;
       for (auto [n, steps] : {std::pair{22, 100}, std::pair{46, 10}, std::pair{100, 2}}) {  // ~1e4, 1e5, 1e6 points
         out.emplace_back(fmt::format("mpm_points_per_s_{}", n * n * n), point_updates_per_second(n, steps));
       }
       return out;
     }});

}  // namespace
}  // namespace hibmpm
