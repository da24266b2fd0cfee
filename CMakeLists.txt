cmake_minimum_required(VERSION 3.16)
project(LBFS VERSION 0.1.0 LANGUAGES C CXX)

# LBFS: a LAMMPS plugin coupling a free-surface lattice Boltzmann fluid (lbm_core) to
# LAMMPS's discrete-element particles. See README.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LBFS_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
set(LBFS_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. 'address,undefined' (empty: none)")
option(LBFS_NATIVE "Compile lbm_core and the pair style loop with -march=native" ON)
option(LBFS_BUILD_TESTS "Build the tests" ON)
option(LBFS_BUILD_BENCH "Build the benchmarks" ON)
set(LAMMPS_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/.cache/lammps-src/src" CACHE PATH
    "LAMMPS src/ folder of exactly the installed LAMMPS version (tools/bootstrap.sh fetches it)")

# Project-wide warning set; only our own targets use it.
add_library(lbfs_warnings INTERFACE)
target_compile_options(lbfs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                       $<$<BOOL:${LBFS_WERROR}>:-Werror>)
if(LBFS_SANITIZE)
  add_compile_options(-fsanitize=${LBFS_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${LBFS_SANITIZE})
endif()

find_package(OpenMP REQUIRED)
find_package(MPI REQUIRED COMPONENTS C)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

enable_testing()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lbm_core/CMakeLists.txt)
  add_subdirectory(lbm_core)
endif()
add_subdirectory(plugin)
if(LBFS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LBFS_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
