// Performance probe of the immersed-boundary update, as done every step for a moving or deforming
// body: one search + classification (spatial index rebuilt, near-node search of Eq. 24,
// normal-sign/ray-parity side tests, flood fill of far nodes, IB-node closest points, flag
// exchange), the reconstruction stencils of the IB nodes (probe points along the normal, host
// cells, fallbacks) and one application of them to a flow state, against the triangle count (about 1000, 4000, 16000:
// icospheres of 980, 3920, 15680 triangles) and the grid size (64^3, 96^3). Sphere of diameter 0.6 in the unit cube, on
// a Cartesian grid with interior nodes moved by up to 20% of the spacing.
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <memory>

#include "bench_probes.hpp"
#include "fluid/flags.hpp"
#include "fluid/state.hpp"
#include "ib/classification.hpp"
#include "ib/reconstruction.hpp"

namespace hibmpm {
namespace {

double jitter(int i, int j, int k, int c) {
  std::uint32_t h = std::uint32_t(i) * 73856093u ^ std::uint32_t(j) * 19349663u ^ std::uint32_t(k) * 83492791u ^
                    std::uint32_t(c) * 2654435761u;
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  return 2.0 * (h & 0xffffff) / double(0xffffff) - 1.0;
}

const bool ib_probe = register_bench(
    {"ib_classification",
     "IB update of a sphere (980, 3920, 15680 triangles) on perturbed 64^3 and 96^3 grids: search + "
     "fluid/IB/solid classification, reconstruction stencils, one application",
     [](MPI_Comm comm) {
       BenchNumbers out;
       for (int n : {64, 96}) {
         GridLayout layout;
         layout.n = {n, n, n};
         const double h = 1.0 / (n - 1);
         const Grid grid(comm, layout, [&](int i, int j, int k) {
           Vec3 x(i * h, j * h, k * h);
           if (i > 0 && j > 0 && k > 0 && i < n - 1 && j < n - 1 && k < n - 1)
             for (int c = 0; c < 3; ++c) x[c] += 0.2 * h * jitter(i, j, k, c);
           return x;
         });
         NodeFlags flags(grid);
         IbClassifier cls(grid);
         // The part that scales with the grid, not the surface: resetting the per-node arrays,
         // writing every owned flag and the flag exchange (a 20-triangle sphere, radius h).
         {
           const std::vector<SurfaceMesh> dot = {icosphere(1, h, Vec3(0.503, 0.497, 0.511))};
           out.emplace_back(fmt::format("ib_classify_s_grid_only_grid{}", n),
                            median_seconds(comm, 5, [&] { cls.classify(dot, flags); }));
         }
         for (int f : {7, 14, 28}) {
           const std::vector<SurfaceMesh> body = {icosphere(f, 0.3, Vec3(0.503, 0.497, 0.511))};
           IbClassifier::Result r;
           const double t = median_seconds(comm, 5, [&] { r = cls.classify(body, flags); });
           const int m = int(body[0].triangles.size());
           out.emplace_back(fmt::format("ib_classify_s_tri{}_grid{}", m, n), t);
           out.emplace_back(fmt::format("ib_nodes_tri{}_grid{}", m, n), double(r.stats.ib_nodes));
           out.emplace_back(fmt::format("ib_near_nodes_tri{}_grid{}", m, n), double(r.stats.near_nodes));
           std::unique_ptr<IbReconstruction> rec;
           out.emplace_back(fmt::format("ib_reconstruct_s_tri{}_grid{}", m, n), median_seconds(comm, 5, [&] {
                              rec = std::make_unique<IbReconstruction>(grid, flags, body, r.ib_nodes);
                            }));
           rec->set_kinematics(rigid_fields({RigidMotion{}}));
           FlowState q(grid, "bench_q_");
           out.emplace_back(fmt::format("ib_apply_s_tri{}_grid{}", m, n),
                            median_seconds(comm, 5, [&] { rec->apply(q); }));
         }
       }
       return out;
     }});

}  // namespace
}  // namespace hibmpm
