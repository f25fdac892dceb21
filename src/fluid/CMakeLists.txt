target_sources(hibmpm PRIVATE state.cpp flags.cpp dissipation.cpp residual.cpp pseudo_time.cpp level.cpp multigrid.cpp boundary.cpp solver.cpp verification.cpp)
