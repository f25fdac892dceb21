# Surfaces: generators, transforms, STL/OBJ round trips and every bad-mesh check.
hibmpm_add_test(test_ib_surface SOURCES test_surface.cpp LABELS ib)
# Fluid/IB/solid classification against analytic inside tests on a perturbed curvilinear grid,
# identical on 1 and 2 ranks.
hibmpm_add_test(test_ib_classification SOURCES test_classification.cpp RANKS 1 2 LABELS ib)
# IB reconstruction: linear exactness (plane, sphere), pressure Neumann, Couette order, 1 vs 2 ranks,
# the curved profile on Stokes flow past a sphere.
hibmpm_add_test(test_ib_reconstruction SOURCES test_reconstruction.cpp RANKS 1 2 LABELS ib)
# Couette flow between immersed cylinders: L2 order >= 1.5 on 33/41/49 nodes across (~30 s).
hibmpm_add_test(test_ib_couette SOURCES test_couette_ib.cpp LABELS ib slow)
# Moving bodies: prescribed placement, uncovered nodes start as IB nodes (1 and 2 ranks).
hibmpm_add_test(test_ib_immersed_bodies SOURCES test_immersed_bodies.cpp RANKS 1 2 LABELS ib)
# Galilean invariance of the balance force: a sphere translating through fluid at rest keeps the
# drag of the same sphere in a stream (1 and 2 ranks, ~2 min each).
hibmpm_add_test(test_ib_moving_body_force SOURCES test_moving_body_force.cpp RANKS 1 2 LABELS ib slow)
# Deforming bodies: a material surface carried by simple shear leaves the flow exact and feels
# the shear stress (vertex velocities into the reconstruction and the tractions; 1 and 2 ranks).
hibmpm_add_test(test_ib_deforming_body SOURCES test_deforming_body.cpp RANKS 1 2 LABELS ib)
# Stokes flow through a periodic array of spheres: drag against Sangani & Acrivos at second order,
# and the balance force carries the driving body force (1 and 2 ranks, 10-30 s; the flow runs are
# kept out of the sanitizer pass).
hibmpm_add_test(test_ib_stokes_array SOURCES test_stokes_array.cpp RANKS 1 2 LABELS ib
  SLOW "StokesArray.DragConverges*")
