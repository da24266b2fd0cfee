# pair granular/suspension and fix wall/suspension: kernels (no LAMMPS), LAMMPS-driven
# reference tests, MPI equivalence, error messages. Labels: pair (all), mpi, long.
set(here "${CMAKE_CURRENT_SOURCE_DIR}")
set(run_check "${CMAKE_SOURCE_DIR}/tests/cmake/run_and_check.cmake")

add_executable(test_suspension_kernels test_suspension_kernels.cpp)
target_include_directories(test_suspension_kernels PRIVATE "${CMAKE_SOURCE_DIR}/plugin")
target_link_libraries(test_suspension_kernels PRIVATE GTest::gtest_main lbfs_warnings)
gtest_discover_tests(test_suspension_kernels PROPERTIES LABELS "pair")

add_executable(test_pair_lammps test_pair_lammps.cpp)
target_include_directories(test_pair_lammps PRIVATE "${CMAKE_SOURCE_DIR}/plugin")
target_link_libraries(test_pair_lammps PRIVATE lbfs_plugin_command GTest::gtest_main
                                               lbfs_warnings)
target_compile_definitions(test_pair_lammps PRIVATE
                           LBFS_PLUGIN_PATH="$<TARGET_FILE:lbfsplugin>"
                           LBFS_PAIR_TEST_DIR="${here}"
                           LBFS_POTENTIALS_DIR="${CMAKE_SOURCE_DIR}/potentials")
add_dependencies(test_pair_lammps lbfsplugin)
gtest_discover_tests(test_pair_lammps PROPERTIES LABELS "pair"
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
