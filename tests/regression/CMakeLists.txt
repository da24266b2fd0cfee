# Regression scripts: short runs of the examples against stored references (kB-sized).
add_test(NAME regression_impact_short
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_impact.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/impact_short)
set_tests_properties(regression_impact_short PROPERTIES LABELS "regression" TIMEOUT 600
                     ENVIRONMENT "OMP_NUM_THREADS=1")
