hibmpm_add_test(test_solid_materials SOURCES test_materials.cpp LABELS solid)
hibmpm_add_test(test_solid_membrane SOURCES test_membrane.cpp LABELS solid)
hibmpm_add_test(test_solid_mpm SOURCES test_mpm.cpp LABELS solid)
hibmpm_add_test(test_solid_rigid_body SOURCES test_rigid_body.cpp LABELS solid)
# bar_vibration, free_body and rigid_vs_stiff: ~15 s CPU, up to a minute on a loaded machine.
hibmpm_add_test(test_solid_mpm_dynamics SOURCES test_mpm_dynamics.cpp LABELS solid slow)
# MPM membrane inflation vs the analytic Mooney-Rivlin balloon: ~10 s CPU.
hibmpm_add_test(test_solid_membrane_inflation SOURCES test_membrane_inflation.cpp LABELS solid slow)
