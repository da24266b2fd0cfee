# Analysis: persistent homology of the contact network (pure algorithm, against GUDHI,
# compute contact/persistence through LAMMPS and MPI), plotting tools. Label: analysis.
set(here "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(test_persistence_h0 test_persistence_h0.cpp)
target_link_libraries(test_persistence_h0 PRIVATE lbfs_analysis GTest::gtest_main lbfs_warnings)
gtest_discover_tests(test_persistence_h0 PROPERTIES LABELS "analysis")

add_executable(persistence_h0_tool persistence_h0_tool.cpp)
target_link_libraries(persistence_h0_tool PRIVATE lbfs_analysis lbfs_warnings)

find_program(LBFS_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(LBFS_MPIRUN mpirun)
if(LBFS_DEBIAN_PYTHON)
  # >= 200 random graphs of up to 500 links against GUDHI (python3-gudhi, tools/bootstrap.sh)
  add_test(NAME analysis_persistence_vs_gudhi
           COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/check_persistence_gudhi.py
                   $<TARGET_FILE:persistence_h0_tool> 240)
  set_tests_properties(analysis_persistence_vs_gudhi PROPERTIES LABELS "analysis")
endif()
