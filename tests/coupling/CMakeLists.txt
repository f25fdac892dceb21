# The time history of ramped loads (linear, smooth onset).
hibmpm_add_test(test_coupling_load_ramp SOURCES test_load_ramp.cpp LABELS coupling)
# IQN-ILS on linear and nonlinear fixed points with many unstable modes (milliseconds).
hibmpm_add_test(test_coupling_quasi_newton SOURCES test_interface_quasi_newton.cpp LABELS coupling)
# FSI coupling: Aitken relaxation, released spheres accelerating with their added mass (explicit
# and strongly coupled schemes, heavy and light bodies), stiff MPM spheres falling as the rigid
# ones, 1 and 2 ranks; a few minutes each, so
# not in the sanitizer pass (the coupling runs there inside test_cli's settling sphere).
hibmpm_add_test(test_coupling_fsi SOURCES test_fsi.cpp RANKS 1 2 LABELS coupling slow)
# Membranes in the flow: a stretched Mooney-Rivlin sphere in fluid at rest keeps its volume and
# carries the Laplace pressure of its tension (explicit and strong schemes), and one inflated
# through the fluid carries the Laplace jump of its stretch, 1 and 2 ranks. The light membrane
# of the strong scheme with IQN-ILS (over a minute) runs apart, out of the sanitizer pass.
hibmpm_add_test(test_coupling_membrane SOURCES test_membrane_coupling.cpp RANKS 1 2 LABELS coupling
  SLOW "*QuasiNewton*")
# The wall-gap stop of free solids: the box swept in the next step against the margin.
hibmpm_add_test(test_coupling_wall_gap SOURCES test_wall_gap.cpp LABELS coupling)
