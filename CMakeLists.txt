cmake_minimum_required(VERSION 3.25)
project(hibmpm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HIBMPM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HIBMPM_BUILD_BENCH "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(HIBMPM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
# Debian ships PETSc's pkg-config file under its versioned prefix.
set(ENV{PKG_CONFIG_PATH} "$ENV{PKG_CONFIG_PATH}:/usr/lib/petsc/lib/pkgconfig:/usr/lib/petscdir/petsc-real/lib/pkgconfig")
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

find_package(Git QUIET)
set(HIBMPM_GIT_SHA "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE HIBMPM_GIT_SHA
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT HIBMPM_GIT_SHA)
    set(HIBMPM_GIT_SHA "unknown")
  endif()
endif()

add_subdirectory(src)
add_subdirectory(app)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(HIBMPM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
