# One library; each physics folder adds its sources through its own list.
add_library(hibmpm)
target_include_directories(hibmpm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hibmpm PUBLIC PkgConfig::PETSC MPI::MPI_CXX Eigen3::Eigen toml11::toml11 fmt::fmt OpenMP::OpenMP_CXX)
target_compile_definitions(hibmpm PUBLIC HIBMPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HIBMPM_GIT_SHA="${HIBMPM_GIT_SHA}" HIBMPM_VERSION="${PROJECT_VERSION}")
foreach(dir util grid io fluid solid coupling)
  add_subdirectory(${dir})
endforeach()
