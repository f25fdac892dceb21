# Google Benchmark programs; each has its own main that initialises PETSc.
add_executable(bench_grid bench_grid.cpp)
target_link_libraries(bench_grid PRIVATE hibmpm benchmark::benchmark)
