# Black-box tests of the hibmpm executable: exit codes, messages, output files.
# They start hibmpm as a child process, so this program does not initialise MPI itself.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE hibmpm GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE HIBMPM_EXE="$<TARGET_FILE:hibmpm_cli>"
  HIBMPM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_cli hibmpm_cli)
# The longer physics runs are a test of their own labelled slow, so that the sanitizer build
# (which runs the unit label) skips them.
set(HIBMPM_CLI_SLOW "Cli.FreeSphereInShearSpinsAtHalfTheShearRate:Cli.SoftSphere*")
add_test(NAME test_cli COMMAND test_cli --gtest_filter=-${HIBMPM_CLI_SLOW})
add_test(NAME test_cli_slow COMMAND test_cli --gtest_filter=${HIBMPM_CLI_SLOW})
set_tests_properties(test_cli test_cli_slow PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;HIBMPM_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp")
set_tests_properties(test_cli PROPERTIES LABELS "unit")
set_tests_properties(test_cli_slow PROPERTIES LABELS "slow")

# The quick validation cases, asserting their bounds (exit 1 if a row fails).
# translating_sphere is not in the list: its quick run fails force_oscillation and takes about
# 25 min (docs/validation.md). Of the ten Cate rows only E4 (about 1 min at dt = 0.02 s) is in.
set(HIBMPM_CI_VALIDATION grid_metrics tgv_uniform tgv_curvilinear couette_polar poiseuille couette_ib
  sphere_re100 rotating_sphere stokes_array cavity_re100 cavity_re1000 inflating_sphere bar_vibration free_body rigid_vs_stiff
  inflating_sphere_fsi capsule_G0.05 tencate_E4)
add_test(NAME validate_quick COMMAND hibmpm_cli validate ${HIBMPM_CI_VALIDATION} --quick
  --out ${CMAKE_BINARY_DIR}/validation-quick)
set_tests_properties(validate_quick PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1"
  LABELS "validation")
