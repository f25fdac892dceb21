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

  build_ghost_exchange();

  const char* names[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) coords_[c] = std::make_unique<Field>(*this, names[c]);
  for_each(owned_, [&](int i, int j, int k) {
    const Vec3 p = map(i, j, k);
    const auto o = offset(i, j, k);
    for (int c = 0; c < 3; ++c) coords_[c]->data()[o] = p[c];
  });
  fill_ghost_coordinates();
}

void Grid::build_ghost_exchange() {
  // Every rank's owned low corner and ghosted box, to find the owner of a ghost
  // node and its offset in the owner's local array.
  constexpr int kInts = 9;
  const int ranks = mpi_size(comm_);
  std::array<int, kInts> mine{};
  for (int d = 0; d < 3; ++d) {
    mine[d] = owned_.lo[d];
    mine[3 + d] = ghosted_.lo[d];
    mine[6 + d] = ghosted_.hi[d];
  }
  std::vector<int> all(kInts * std::size_t(ranks));
  MPI_Allgather(mine.data(), kInts, MPI_INT, all.data(), kInts, MPI_INT, comm_);
  auto of = [&](int rank, int what, int d) { return all[std::size_t(kInts) * rank + 3 * what + d]; };
  // The owned boxes form a tensor product of per-direction ranges: a rank is
  // found from the position of its owned box's low corner in each direction.
  std::array<std::vector<int>, 3> starts;
  for (int d = 0; d < 3; ++d) {
    for (int r = 0; r < ranks; ++r) starts[d].push_back(of(r, 0, d));
    std::sort(starts[d].begin(), starts[d].end());
    starts[d].erase(std::unique(starts[d].begin(), starts[d].end()), starts[d].end());
  }
  auto slot = [&](int d, int index) {
    return int(std::upper_bound(starts[d].begin(), starts[d].end(), index) - starts[d].begin()) - 1;
  };
  const Int3 slots{int(starts[0].size()), int(starts[1].size()), int(starts[2].size())};
  auto slot_index = [&](const int s[3]) { return (std::size_t(s[2]) * slots[1] + s[1]) * slots[0] + s[0]; };
  std::vector<int> rank_at(std::size_t{1} * slots[0] * slots[1] * slots[2], -1);
  for (int r = 0; r < ranks; ++r) {
    const int s[3] = {slot(0, of(r, 0, 0)), slot(1, of(r, 0, 1)), slot(2, of(r, 0, 2))};
    rank_at[slot_index(s)] = r;
  }

  // Leaves: this rank's ghosts that have an owner (inside the domain, or
  // wrapped across a periodic seam); roots: the owners' ghosted local arrays.
  std::vector<PetscInt> leaves;
  std::vector<PetscSFNode> roots;
  for_each(ghosted_, [&](int i, int j, int k) {
    if (owned_.contains(i, j, k)) return;
    int g[3] = {i, j, k}, s[3];
    for (int d = 0; d < 3; ++d) {
      if (g[d] < 0 || g[d] >= layout_.n[d]) {
        if (!layout_.periodic[d]) return;  // beyond a non-periodic face: the boundary conditions' node
        g[d] = (g[d] + layout_.n[d]) % layout_.n[d];
      }
      s[d] = slot(d, g[d]);
    }
    const int owner = rank_at[slot_index(s)];
    std::ptrdiff_t at = 0;  // Grid::offset on the owner
    for (int d = 2; d >= 0; --d) at = at * (of(owner, 2, d) - of(owner, 1, d)) + (g[d] - of(owner, 1, d));
    leaves.push_back(PetscInt(offset(i, j, k)));
    roots.push_back({PetscInt(owner), PetscInt(at)});
  });
  HIBMPM_PETSC(PetscSFCreate(comm_, ghost_exchange_.out()));
  HIBMPM_PETSC(PetscSFSetGraph(ghost_exchange_.get(), PetscInt(local_size()), PetscInt(leaves.size()), leaves.data(),
                               PETSC_COPY_VALUES, roots.data(), PETSC_COPY_VALUES));
  HIBMPM_PETSC(PetscSFSetUp(ghost_exchange_.get()));
}

void Grid::begin_ghost_exchange(double* local) const {
  // Roots and leaves share the array: the owned entries are only read and the ghosts only written.
  HIBMPM_PETSC(PetscSFBcastBegin(ghost_exchange_.get(), MPIU_SCALAR, local, local, MPI_REPLACE));
}

void Grid::end_ghost_exchange(double* local) const {
  HIBMPM_PETSC(PetscSFBcastEnd(ghost_exchange_.get(), MPIU_SCALAR, local, local, MPI_REPLACE));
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

Box interior_box(const Grid& g) {
  Box b = g.owned();
  for (int d = 0; d < 3; ++d) {
    if (g.periodic(d)) continue;
    b.lo[d] = std::max(b.lo[d], 1);
    b.hi[d] = std::min(b.hi[d], g.n()[d] - 1);
    if (b.hi[d] < b.lo[d]) b.hi[d] = b.lo[d];
  }
  return b;
}

}  // namespace hibmpm
