# fix lb/freesurface: the LAMMPS-grid halo exchange (no LAMMPS), LAMMPS-driven tests through
# the library API, serial vs MPI equivalence, restart equivalence, error messages.
# Labels: fix (all), mpi, long.
set(here "${CMAKE_CURRENT_SOURCE_DIR}")
set(run_check "${CMAKE_SOURCE_DIR}/tests/cmake/run_and_check.cmake")

if(TARGET lbm_core)
  add_executable(test_lbfs_halo_exchange test_lbfs_halo_exchange.cpp
                                         "${CMAKE_SOURCE_DIR}/plugin/lbfs_halo_exchange.cpp")
  target_include_directories(test_lbfs_halo_exchange PRIVATE "${CMAKE_SOURCE_DIR}/plugin")
  target_link_libraries(test_lbfs_halo_exchange PRIVATE lbm_core MPI::MPI_C GTest::gtest
                                                        lbfs_warnings)
  target_compile_definitions(test_lbfs_halo_exchange PRIVATE OMPI_SKIP_MPICXX)
  gtest_discover_tests(test_lbfs_halo_exchange PROPERTIES LABELS "fix")
endif()

add_executable(test_fix_lb_lammps test_fix_lb_lammps.cpp)
target_include_directories(test_fix_lb_lammps PRIVATE "${CMAKE_SOURCE_DIR}/plugin")
target_link_libraries(test_fix_lb_lammps PRIVATE lbfs_plugin_command GTest::gtest_main
                                                 lbfs_warnings)
target_compile_definitions(test_fix_lb_lammps PRIVATE LBFS_PLUGIN_PATH="$<TARGET_FILE:lbfsplugin>")
add_dependencies(test_fix_lb_lammps lbfsplugin)
gtest_discover_tests(test_fix_lb_lammps PROPERTIES LABELS "fix" ENVIRONMENT "OMP_NUM_THREADS=1"
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
