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
)
target_link_libraries(lbm_core_tests PRIVATE lbm_core GTest::gtest_main lbfs_warnings)
gtest_discover_tests(lbm_core_tests DISCOVERY_TIMEOUT 60)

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
