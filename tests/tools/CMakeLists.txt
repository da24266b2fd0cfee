# The analysis tools (tools/fig*.py, tools/lbfs_sweep.py) on synthetic data with known answers,
# run with Debian's Python (numpy, matplotlib, scipy from tools/bootstrap.sh).
set(here ${CMAKE_CURRENT_SOURCE_DIR})
if(NOT LBFS_DEBIAN_PYTHON)
  message(STATUS "tests/tools: /usr/bin/python3 not found, analysis tool tests skipped")
  return()
endif()
foreach(t help fig2_fig3 fig4_fit fig5_phase fig6b_impulse figB_collapse sweep_stub voronoi fig7_maps study_figures
          scaling_model)
  add_test(NAME tools_${t} COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/test_${t}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(tools_${t} PROPERTIES LABELS "analysis" TIMEOUT 120)
endforeach()
# The sweep driver through LAMMPS: 2 x 2 tiny runs (N = 30, 300 steps), interrupted and
# resumed; ~25 s on one core.
add_test(NAME tools_sweep_real COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/test_sweep_real.py ${CMAKE_BINARY_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(tools_sweep_real PROPERTIES LABELS "analysis" TIMEOUT 300
                     ENVIRONMENT "OMP_NUM_THREADS=1")
