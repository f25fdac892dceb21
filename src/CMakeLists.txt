# One library; each physics folder adds its sources through its own list.
add_library(hibmpm)
target_include_directories(hibmpm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hibmpm PUBLIC PkgConfig::PETSC MPI::MPI_CXX Eigen3::Eigen toml11::toml11 fmt::fmt OpenMP::OpenMP_CXX)
target_compile_definitions(hibmpm PUBLIC HIBMPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(HIBMPM_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(hibmpm_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${HIBMPM_VERSION_CPP}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${HIBMPM_VERSION_CPP}
  COMMENT "Recording the git commit")
add_dependencies(hibmpm hibmpm_version)
target_sources(hibmpm PRIVATE ${HIBMPM_VERSION_CPP})
foreach(dir util grid io fluid ib solid coupling)
  add_subdirectory(${dir})
endforeach()
