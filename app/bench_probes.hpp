#pragma once
// Performance probes for `hibmpm bench`: each returns named numbers that go
// into the JSON report; they measure, they never pass or fail.
#include <mpi.h>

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

}  // namespace hibmpm
