target_sources(hibmpm PRIVATE materials.cpp membrane.cpp surface.cpp material_points.cpp mpm_solver.cpp rigid_body.cpp
  shape_measures.cpp verification.cpp)
