#pragma once
// The main of the Google Benchmark programs: PETSc initialised, and under
// mpirun every rank runs the same fixed number of iterations (the kernels are
// collective, so per-rank iteration tuning would deadlock); rank 0 reports.
#include <benchmark/benchmark.h>

#include <span>

#include "grid/petsc.hpp"

namespace hibmpm {

struct MpiBenchmark {
  const char* name;
  void (*fn)(benchmark::State&);
  int n;                                          // grid nodes per direction (the benchmark's argument)
  benchmark::IterationCount parallel_iterations;  // half a second to a second on one rank
};

class SilentReporter : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>&) override {}
};

inline int run_mpi_benchmarks(int argc, char** argv, std::span<const MpiBenchmark> cases) {
  benchmark::Initialize(&argc, argv);
  PetscSession petsc(&argc, &argv);
  const bool parallel = mpi_size(PETSC_COMM_WORLD) > 1;
  for (const MpiBenchmark& c : cases) {
    auto* b = benchmark::RegisterBenchmark(c.name, c.fn)->Arg(c.n)->UseRealTime()->Unit(benchmark::kMillisecond);
    if (parallel) b->Iterations(c.parallel_iterations);
  }
  SilentReporter silent;
  if (mpi_rank(PETSC_COMM_WORLD) == 0)
    benchmark::RunSpecifiedBenchmarks();
  else
    benchmark::RunSpecifiedBenchmarks(&silent);
  benchmark::Shutdown();
  return 0;
}

}  // namespace hibmpm
