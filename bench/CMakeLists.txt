# Google Benchmark programs; each has its own main that initialises PETSc.
add_executable(bench_grid bench_grid.cpp)
target_link_libraries(bench_grid PRIVATE hibmpm benchmark::benchmark)
add_executable(bench_fluid bench_fluid.cpp)
target_link_libraries(bench_fluid PRIVATE hibmpm benchmark::benchmark)
