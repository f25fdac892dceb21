target_sources(hibmpm PRIVATE petsc.cpp grid.cpp field.cpp metrics.cpp generators.cpp plot3d.cpp threads.cpp)
