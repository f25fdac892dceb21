hibmpm_add_test(test_metrics SOURCES test_metrics.cpp LABELS grid)
hibmpm_add_test(test_generators SOURCES test_generators.cpp LABELS grid)
# The acceptance test that a grid operation gives the same numbers on 1, 2 and 4 ranks
# (4: two or more directions split, so the owner of a corner ghost is a diagonal neighbour).
hibmpm_add_test(test_grid_parallel SOURCES test_parallel.cpp RANKS 1 2 4 LABELS grid)
hibmpm_add_test(test_plot3d SOURCES test_plot3d.cpp LABELS grid)
target_compile_definitions(test_plot3d PRIVATE HIBMPM_GRID_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
hibmpm_add_test(grid_threads SOURCES test_threads.cpp LABELS grid)
