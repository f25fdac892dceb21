# hibmpm_add_test(NAME SOURCES src... [RANKS n...] [LABELS l...] [SLOW pattern]); LABELS slow
# keeps a test out of the sanitizer pass; SLOW registers the tests matching the GoogleTest
# pattern apart, as NAME_slow labelled slow, and NAME runs the rest.
# Builds one GoogleTest program and registers it once per rank count, named
# NAME for serial and NAME.mpirun=N for parallel runs.
set(HIBMPM_MPIEXEC ${MPIEXEC_EXECUTABLE})
set(HIBMPM_MPIEXEC_FLAGS --oversubscribe)
function(hibmpm_register_test name exe filter labels ranks)
  # Everything not marked slow is a unit test, also run by the sanitizer build.
  if(NOT "slow" IN_LIST labels)
    list(APPEND labels unit)
  endif()
  foreach(n ${ranks})
    if(n EQUAL 1)
      add_test(NAME ${name} COMMAND ${exe} ${filter})
      set(tname ${name})
    else()
      set(tname ${name}.mpirun=${n})
      add_test(NAME ${tname} COMMAND ${HIBMPM_MPIEXEC} ${HIBMPM_MPIEXEC_FLAGS} -np ${n} $<TARGET_FILE:${exe}> ${filter})
    endif()
    # PROCESSORS: ctest -j counts the ranks, so parallel tests do not oversubscribe the cores.
    set_tests_properties(${tname} PROPERTIES
      PROCESSORS ${n}
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;HIBMPM_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp"
      LABELS "${labels}")
  endforeach()
endfunction()

function(hibmpm_add_test name)
  cmake_parse_arguments(T "" "SLOW" "SOURCES;RANKS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${PROJECT_SOURCE_DIR}/tests/test_main.cpp)
  target_link_libraries(${name} PRIVATE hibmpm GTest::gtest)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE HIBMPM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
                                              HIBMPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT T_RANKS)
    set(T_RANKS 1)
  endif()
  if(T_SLOW)
    hibmpm_register_test(${name} ${name} "--gtest_filter=-${T_SLOW}" "${T_LABELS}" "${T_RANKS}")
    hibmpm_register_test(${name}_slow ${name} "--gtest_filter=${T_SLOW}" "${T_LABELS};slow" "${T_RANKS}")
  else()
    hibmpm_register_test(${name} ${name} "" "${T_LABELS}" "${T_RANKS}")
  endif()
endfunction()

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
foreach(dir util grid io fluid ib solid coupling app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
