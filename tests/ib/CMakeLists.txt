# Surfaces: generators, transforms, STL/OBJ round trips and every bad-mesh check.
hibmpm_add_test(test_ib_surface SOURCES test_surface.cpp LABELS ib)
# Fluid/IB/solid classification against analytic inside tests on a perturbed curvilinear grid,
# identical on 1 and 2 ranks.
hibmpm_add_test(test_ib_classification SOURCES test_classification.cpp RANKS 1 2 LABELS ib)
