# The analysis tools (tools/fig*.py, tools/lbfs_sweep.py) on synthetic data with known answers,
# run with Debian's Python (numpy, matplotlib, scipy from tools/bootstrap.sh).
set(here ${CMAKE_CURRENT_SOURCE_DIR})
find_program(LBFS_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT LBFS_DEBIAN_PYTHON)
  message(STATUS "tests/tools: /usr/bin/python3 not found, analysis tool tests skipped")
  return()
endif()
foreach(t fig2_fig3 fig4_fit fig5_phase fig6b_impulse figB_collapse sweep_stub)
  add_test(NAME tools_${t} COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/test_${t}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(tools_${t} PROPERTIES LABELS "analysis" TIMEOUT 120)
endforeach()
