#pragma once
// Performance probes for `hibmpm bench`: each returns named numbers that go
// into the JSON report; they measure, they never pass or fail.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hibmpm {

using BenchNumbers = std::vector<std::pair<std::string, double>>;

struct BenchProbe {
  std::string name;
  std::string description;
  std::function<BenchNumbers(MPI_Comm)> run;
};

bool register_bench(BenchProbe p);
const std::vector<BenchProbe>& bench_probes();

/// Median wall time of `reps` calls, agreed over ranks (the slowest rank counts).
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

}  // namespace hibmpm
