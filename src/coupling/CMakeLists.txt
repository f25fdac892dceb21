target_sources(hibmpm PRIVATE setup.cpp simulation.cpp run_output.cpp solid_run.cpp flow_bodies.cpp fsi.cpp interface_quasi_newton.cpp load_ramp.cpp mpm_body_coupling.cpp wall_gap.cpp)
