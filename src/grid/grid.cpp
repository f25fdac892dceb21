#include "grid/grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace hibmpm {

Grid::Grid(MPI_Comm comm, const GridLayout& layout, const CoordinateMap& map) : comm_(comm), layout_(layout) {
  for (int d = 0; d < 3; ++d)
    if (layout_.n[d] < 2) throw std::invalid_argument("a grid needs at least 2 nodes per direction");
  DMBoundaryType bt[3];
  for (int d = 0; d < 3; ++d) bt[d] = layout_.periodic[d] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED;
  auto decide = [](int r) { return r > 0 ? PetscInt(r) : PetscInt(PETSC_DECIDE); };
  const bool given = !layout_.ownership[0].empty();
  std::array<std::vector<PetscInt>, 3> lr;
  Int3 ranks = layout_.ranks;
  for (int d = 0; d < 3 && given; ++d) {
    lr[d].assign(layout_.ownership[d].begin(), layout_.ownership[d].end());
    ranks[d] = int(lr[d].size());
  }
  HIBMPM_PETSC(DMDACreate3d(comm_, bt[0], bt[1], bt[2], DMDA_STENCIL_BOX, layout_.n[0], layout_.n[1], layout_.n[2],
                            decide(ranks[0]), decide(ranks[1]), decide(ranks[2]), 1, kGhost,
                            given ? lr[0].data() : nullptr, given ? lr[1].data() : nullptr,
                            given ? lr[2].data() : nullptr, dm_.out()));
  HIBMPM_PETSC(DMSetUp(dm_.get()));
  PetscInt xs, ys, zs, xm, ym, zm, gxs, gys, gzs, gxm, gym, gzm;
  HIBMPM_PETSC(DMDAGetCorners(dm_.get(), &xs, &ys, &zs, &xm, &ym, &zm));
  HIBMPM_PETSC(DMDAGetGhostCorners(dm_.get(), &gxs, &gys, &gzs, &gxm, &gym, &gzm));
  owned_ = {{int(xs), int(ys), int(zs)}, {int(xs + xm), int(ys + ym), int(zs + zm)}};
  ghosted_ = {{int(gxs), int(gys), int(gzs)}, {int(gxs + gxm), int(gys + gym), int(gzs + gzm)}};
  for (int d = 0; d < 3; ++d)
    if (owned_.extent(d) < kGhost)
      throw std::invalid_argument(
          fmt::format("too many ranks for {} nodes in direction {}: each rank needs at least {} nodes", layout_.n[d],
                      d, kGhost));

  int ranks_total = 1;
  MPI_Comm_size(comm_, &ranks_total);
  alone_without_seams_ = ranks_total == 1 && !layout_.periodic[0] && !layout_.periodic[1] && !layout_.periodic[2];

  const char* names[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) coords_[c] = std::make_unique<Field>(*this, names[c]);
  for_each(owned_, [&](int i, int j, int k) {
    const Vec3 p = map(i, j, k);
    const auto o = offset(i, j, k);
    for (int c = 0; c < 3; ++c) coords_[c]->data()[o] = p[c];
  });
  fill_ghost_coordinates();
}

void Grid::fill_ghost_coordinates() {
  Field::exchange({coords_[0].get(), coords_[1].get(), coords_[2].get()});
  // Periodic seams: shift the wrapped copies by the period.
  for (int d = 0; d < 3; ++d) {
    if (!layout_.periodic[d]) continue;
    for_each(ghosted_, [&](int i, int j, int k) {
      const int idx[3] = {i, j, k};
      const int wraps = idx[d] < 0 ? -1 : idx[d] >= layout_.n[d] ? 1 : 0;
      if (wraps == 0) return;
      for (int c = 0; c < 3; ++c) (*coords_[c])(i, j, k) += wraps * layout_.period_shift[d][c];
    });
  }
  // Non-periodic faces: point reflection x(-m) = 2 x(0) - x(m), direction by
  // direction so that edge and corner ghosts are reflections of reflections.
  for (int d = 0; d < 3; ++d) {
    if (layout_.periodic[d]) continue;
    const int last = layout_.n[d] - 1;
    for_each(ghosted_, [&](int i, int j, int k) {
      int idx[3] = {i, j, k};
      int mirror_base;
      if (idx[d] < 0)
        mirror_base = 0;
      else if (idx[d] > last)
        mirror_base = last;
      else
        return;
      const int m = idx[d] - mirror_base;
      int base[3] = {i, j, k}, refl[3] = {i, j, k};
      base[d] = mirror_base;
      refl[d] = mirror_base - m;
      for (int c = 0; c < 3; ++c) {
        Field& f = *coords_[c];
        f(i, j, k) = 2.0 * f(base[0], base[1], base[2]) - f(refl[0], refl[1], refl[2]);
      }
    });
  }
}

Int3 Grid::rank_grid() const {
  PetscInt m, n, p;
  HIBMPM_PETSC(DMDAGetInfo(dm_.get(), nullptr, nullptr, nullptr, nullptr, &m, &n, &p, nullptr, nullptr, nullptr,
                           nullptr, nullptr, nullptr));
  return {int(m), int(n), int(p)};
}

std::array<std::vector<int>, 3> Grid::ownership() const {
  const Int3 r = rank_grid();
  const PetscInt* l[3];
  HIBMPM_PETSC(DMDAGetOwnershipRanges(dm_.get(), &l[0], &l[1], &l[2]));
  std::array<std::vector<int>, 3> out;
  for (int d = 0; d < 3; ++d) out[d].assign(l[d], l[d] + r[d]);
  return out;
}

}  // namespace hibmpm
