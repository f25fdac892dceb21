# The VTK tests read their output back with VTK's own readers (Debian's
# python3-vtk9), so the interpreter must be the system one that has them.
set(HIBMPM_VTK_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with the vtk module, for the VTK read-back tests")

hibmpm_add_test(test_vtk SOURCES test_vtk.cpp RANKS 1 2)
target_compile_definitions(test_vtk PRIVATE HIBMPM_VTK_PYTHON="${HIBMPM_VTK_PYTHON}"
  HIBMPM_READ_VTK_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/read_vtk.py")

hibmpm_add_test(test_csv SOURCES test_csv.cpp RANKS 1 2)

hibmpm_add_test(test_case_schema SOURCES test_case_schema.cpp)
hibmpm_add_test(test_case_file SOURCES test_case_file.cpp)
hibmpm_add_test(test_checkpoint SOURCES test_checkpoint.cpp)
