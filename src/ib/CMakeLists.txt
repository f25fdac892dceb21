target_sources(hibmpm PRIVATE surface.cpp surface_io.cpp triangle_geometry.cpp spatial_index.cpp mesh_checks.cpp reconstruction.cpp verification.cpp
  classification.cpp immersed_bodies.cpp)
