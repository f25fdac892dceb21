#pragma once
// The distributed structured curvilinear grid: node coordinates x(i,j,k) on a
// PETSc DMDA with two ghost layers (the fourth-difference dissipation reaches
// two nodes) and a box stencil (the cross-derivative viscous terms).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "grid/field.hpp"
#include "grid/index.hpp"
#include "grid/petsc.hpp"

namespace hibmpm {

/// x(i,j,k) for every node; called for owned nodes only.
using CoordinateMap = std::function<Vec3(int i, int j, int k)>;

struct GridLayout {
  Int3 n{2, 2, 2};                          // nodes per direction
  std::array<bool, 3> periodic{false, false, false};
  // Coordinate jump across a periodic seam: the ghost beyond the high end is
  // x(i - N) + shift. Translational periodicity: the period; rotational: zero.
  std::array<Vec3, 3> period_shift{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  Int3 ranks{0, 0, 0};                      // ranks per direction, 0 = PETSc decides
  // Nodes owned per rank along each direction (all three or none; overrides
  // `ranks`): lets a coarse multigrid level keep its nodes on the ranks that
  // own the coincident fine nodes.
  std::array<std::vector<int>, 3> ownership{};
};

class Grid {
 public:
  static constexpr int kGhost = 2;

  Grid(MPI_Comm comm, const GridLayout& layout, const CoordinateMap& map);
  Grid(const Grid&) = delete;
  Grid& operator=(const Grid&) = delete;

  MPI_Comm comm() const { return comm_; }
  DM dm() const { return dm_.get(); }
  const GridLayout& layout() const { return layout_; }
  const Int3& n() const { return layout_.n; }
  bool periodic(int d) const { return layout_.periodic[d]; }
  /// Starts (Begin) and completes (End) copying the owners' values into the ghost nodes of a
  /// ghosted local array of this grid: ghosts of neighbour ranks and across periodic seams.
  /// Several arrays may be in flight at once; ghosts beyond a non-periodic face are untouched.
  void begin_ghost_exchange(double* local) const;
  void end_ghost_exchange(double* local) const;
  long long node_count() const { return 1LL * layout_.n[0] * layout_.n[1] * layout_.n[2]; }

  const Box& owned() const { return owned_; }
  const Box& ghosted() const { return ghosted_; }
  /// Offset of node (i,j,k) in a ghosted local array; i is contiguous.
  std::ptrdiff_t offset(int i, int j, int k) const {
    return (static_cast<std::ptrdiff_t>(k - ghosted_.lo[2]) * ghosted_.extent(1) + (j - ghosted_.lo[1])) *
               ghosted_.extent(0) +
           (i - ghosted_.lo[0]);
  }
  std::ptrdiff_t stride(int d) const {
    return d == 0 ? 1 : d == 1 ? ghosted_.extent(0) : std::ptrdiff_t(ghosted_.extent(0)) * ghosted_.extent(1);
  }
  std::size_t local_size() const { return static_cast<std::size_t>(ghosted_.count()); }

  /// Node coordinates, valid on the ghost layers too (periodic ghosts shifted by
  /// the period, ghosts beyond a non-periodic face point-reflected).
  const Field& coord(int c) const { return *coords_[c]; }
  Vec3 x(int i, int j, int k) const {
    const auto o = offset(i, j, k);
    return {coords_[0]->data()[o], coords_[1]->data()[o], coords_[2]->data()[o]};
  }

  /// Ranks per direction actually used by the decomposition.
  Int3 rank_grid() const;
  /// Nodes owned per rank along each direction (the DMDA's ownership ranges).
  std::array<std::vector<int>, 3> ownership() const;

 private:
  void build_ghost_exchange();
  void fill_ghost_coordinates();

  MPI_Comm comm_;
  GridLayout layout_;
  DMHandle dm_;
  Box owned_, ghosted_;
  PetscSFHandle ghost_exchange_;
  std::array<std::unique_ptr<Field>, 3> coords_;
};

/// Nodes whose equations are solved on this rank: owned nodes without the
/// first and last node of every non-periodic direction.
Box interior_box(const Grid& grid);

}  // namespace hibmpm

namespace hibmpm {
inline double& Field::operator()(int i, int j, int k) { return data_[grid_->offset(i, j, k)]; }
inline double Field::operator()(int i, int j, int k) const { return data_[grid_->offset(i, j, k)]; }
}  // namespace hibmpm
