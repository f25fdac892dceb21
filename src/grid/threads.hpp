#pragma once
// OpenMP threads inside a rank: loops over the k-planes of a box, one contiguous slab of
// planes per thread, so that each thread streams through its own part of every field.
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <vector>

#include "grid/index.hpp"

namespace hibmpm {

/// Threads per rank: OMP_NUM_THREADS when it is set, else the cores this rank may run on shared
/// among the ranks of its node (mpirun binds a rank to its core, so under mpirun on a full node
/// that is one thread per rank; a plain run gets every core). Collective.
void configure_threads(MPI_Comm comm);

/// Sets the thread count of the parallel regions for its lifetime (benchmarks, tests).
class ScopedThreadCount {
 public:
  explicit ScopedThreadCount(int threads) : saved_(omp_get_max_threads()) { omp_set_num_threads(threads); }
  ScopedThreadCount(const ScopedThreadCount&) = delete;
  ScopedThreadCount& operator=(const ScopedThreadCount&) = delete;
  ~ScopedThreadCount() { omp_set_num_threads(saved_); }

 private:
  int saved_;
};

// Below this many nodes a parallel region's fork and join cost more than the threads save
// (the coarse multigrid levels, small test grids).
inline constexpr long long kMinThreadedNodes = 4096;

/// Calls f(k0, k1) once per thread with its share [k0, k1) of the box's planes (none if empty).
template <class F>
void for_plane_slabs(const Box& b, F&& f) {
  const int lo = b.lo[2], n = b.extent(2);
  if (n <= 0 || b.extent(0) <= 0 || b.extent(1) <= 0) return;
#pragma omp parallel if (b.count() >= kMinThreadedNodes)
  {
    const long long t = omp_get_thread_num(), nt = omp_get_num_threads();
    const int k0 = lo + int(n * t / nt), k1 = lo + int(n * (t + 1) / nt);
    if (k1 > k0) f(k0, k1);
  }
}

/// Calls f(begin, end) once per thread with its share of [0, n) (one flat array, ghosts and all).
template <class F>
void for_index_chunks(std::size_t n, F&& f) {
#pragma omp parallel if (n >= std::size_t(kMinThreadedNodes))
  {
    const std::size_t t = std::size_t(omp_get_thread_num()), nt = std::size_t(omp_get_num_threads());
    const std::size_t b = n * t / nt, e = n * (t + 1) / nt;
    if (e > b) f(b, e);
  }
}

/// Calls f(j, k) for every row of the box, the planes split over the threads.
template <class F>
void for_each_row(const Box& b, F&& f) {
  for_plane_slabs(b, [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j) f(j, k);
  });
}

/// for_each (i fastest) with the planes split over the threads: f may write only what
/// belongs to its own node.
template <class F>
void parallel_for_each(const Box& b, F&& f) {
  for_each_row(b, [&](int j, int k) {
    for (int i = b.lo[0]; i < b.hi[0]; ++i) f(i, j, k);
  });
}

/// f(k) for every plane of the box, in plane order, the planes split over the threads: fold
/// the result in order and the answer does not depend on the number of threads.
template <class T, class F>
std::vector<T> per_plane(const Box& b, F&& f) {
  std::vector<T> out(std::size_t(std::max(b.extent(2), 0)));
  for_plane_slabs(b, [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k) out[std::size_t(k - b.lo[2])] = f(k);
  });
  return out;
}

/// Sum over the rows of the box of row_sum(j, k), the same in every bit whatever the number of
/// threads: each plane's partial sum is formed in row order, and the planes are added in order.
template <class F>
double sum_over_rows(const Box& b, F&& row_sum) {
  const std::vector<double> plane = per_plane<double>(b, [&](int k) {
    double s = 0.0;
    for (int j = b.lo[1]; j < b.hi[1]; ++j) s += row_sum(j, k);
    return s;
  });
  double s = 0.0;
  for (double p : plane) s += p;
  return s;
}

}  // namespace hibmpm
