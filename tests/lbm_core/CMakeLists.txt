# GoogleTest suite of lbm_core. Default set: label lbm_core; slow validation: lbm_core + long.
find_package(GTest REQUIRED)
include(GoogleTest)
# Every test of this folder carries `lbm_core` (a list inside gtest_discover_tests' PROPERTIES
# would be split into separate properties).
set_property(DIRECTORY APPEND PROPERTY LABELS lbm_core)

add_executable(lbm_core_tests
  test_single_phase.cpp
  test_free_surface.cpp
  test_halo_vtk.cpp
  test_simd_levels.cpp
  test_initial_state.cpp
  test_row_field.cpp
  test_float_pdfs.cpp
)
target_link_libraries(lbm_core_tests PRIVATE lbm_core GTest::gtest_main lbfs_warnings)
gtest_discover_tests(lbm_core_tests DISCOVERY_TIMEOUT 60)
# LBFS_SIMD=base selects the baseline kernels at run time (portable builds only)
if(LBFS_SIMD_MULTI)
  add_test(NAME simd_env_base COMMAND lbm_core_tests
           --gtest_filter=SimdLevels.EnvironmentVariableCapsTheLevel)
  set_tests_properties(simd_env_base PROPERTIES ENVIRONMENT "LBFS_SIMD=base"
                       FAIL_REGULAR_EXPRESSION "SKIPPED|FAILED")
endif()

add_executable(lbm_core_long_tests test_long.cpp)
target_link_libraries(lbm_core_long_tests PRIVATE lbm_core GTest::gtest_main lbfs_warnings)
gtest_discover_tests(lbm_core_long_tests PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)
# MpiHaloExchange against one block and LocalHaloExchange, under mpirun with 2 and 4 ranks (label mpi).
add_executable(lbm_core_mpi_tests test_mpi.cpp test_mpi_halo.cpp)
target_link_libraries(lbm_core_mpi_tests PRIVATE lbm_core lbfs_gtest_mpi_main lbfs_warnings)
find_program(LBFS_LBM_MPIEXEC NAMES mpiexec mpirun)
if(LBFS_LBM_MPIEXEC)
  foreach(np 2 4)
    add_test(NAME lbm_core_mpi_np${np}
             COMMAND ${LBFS_LBM_MPIEXEC} --oversubscribe -np ${np} $<TARGET_FILE:lbm_core_mpi_tests>)
    set_tests_properties(lbm_core_mpi_np${np} PROPERTIES LABELS "mpi" TIMEOUT 300
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
  endforeach()
endif()

# Particle-coupling tests (another engineer's folder) join when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/particles/CMakeLists.txt)
  add_subdirectory(particles)
endif()

# Portable builds: no AVX instruction outside the SIMD copies, in the library and the plugin
# as linked (the linker keeps one copy of each inline function: it must be baseline code).
find_program(LBFS_OBJDUMP objdump)
find_program(LBFS_CHECK_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LBFS_SIMD_MULTI AND LBFS_OBJDUMP AND LBFS_CHECK_PYTHON)
  add_test(NAME simd_code_portable
           COMMAND ${LBFS_CHECK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_simd_code.py
                   ${LBFS_OBJDUMP} $<TARGET_FILE:lbm_core> $<TARGET_FILE:lbfsplugin>)
endif()
