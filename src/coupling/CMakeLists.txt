target_sources(hibmpm PRIVATE setup.cpp simulation.cpp run_output.cpp solid_run.cpp flow_bodies.cpp fsi.cpp membrane_coupling.cpp)
