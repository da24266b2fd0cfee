# Foundation tests: host check, loading through the library API, lmp_lbfs, refusal paths,
# Debian's /usr/bin/lmp route, and (opt-in) a PLUGIN-enabled stock LAMMPS.
set(run_check "${CMAKE_SOURCE_DIR}/tests/cmake/run_and_check.cmake")
set(here "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(test_host_check test_host_check.cpp)
target_include_directories(test_host_check PRIVATE "${CMAKE_SOURCE_DIR}/plugin")
target_link_libraries(test_host_check PRIVATE GTest::gtest_main lbfs_warnings)
gtest_discover_tests(test_host_check PROPERTIES LABELS "plugin")

add_executable(test_plugin_api test_plugin_api.cpp)
target_link_libraries(test_plugin_api PRIVATE lbfs_plugin_command GTest::gtest_main lbfs_warnings)
target_compile_definitions(test_plugin_api PRIVATE LBFS_PLUGIN_PATH="$<TARGET_FILE:lbfsplugin>")
add_dependencies(test_plugin_api lbfsplugin)
gtest_discover_tests(test_plugin_api PROPERTIES LABELS "plugin")

# Plugins that must be refused: built for another version, with LAMMPS_EXCEPTIONS, with
# other integer sizes; plus one that cannot be dlopen'ed and one that is no plugin at all.
function(lbfs_refused_plugin name)
  add_library(${name} MODULE "${CMAKE_SOURCE_DIR}/plugin/lbfs_plugin.cpp"
                             "${CMAKE_SOURCE_DIR}/plugin/lbfs_registry.cpp")
  set_target_properties(${name} PROPERTIES PREFIX "")
  target_include_directories(${name} PRIVATE "${CMAKE_SOURCE_DIR}/plugin")
  target_compile_definitions(${name} PRIVATE LBFS_NO_STYLES ${ARGN})
  target_link_libraries(${name} PRIVATE lbfs_lammps_headers ${LAMMPS_LIBRARY})
endfunction()
lbfs_refused_plugin(refuse_version_plugin LAMMPS_SMALLBIG
                    LBFS_TEST_FAKE_LAMMPS_VERSION="1 Jan 2000")
lbfs_refused_plugin(refuse_exceptions_plugin LAMMPS_SMALLBIG LAMMPS_EXCEPTIONS)
lbfs_refused_plugin(refuse_bigbig_plugin LAMMPS_BIGBIG)
add_library(broken_plugin MODULE broken_plugin.cpp)
set_target_properties(broken_plugin PROPERTIES PREFIX "")
add_library(not_a_plugin MODULE not_a_plugin.cpp)
set_target_properties(not_a_plugin PROPERTIES PREFIX "")

function(lbfs_script_test name expect regex)
  cmake_parse_arguments(T "" "NOT_REGEX" "COMMAND;LABELS" ${ARGN})
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${T_COMMAND}" -DEXPECT=${expect} "-DREGEX=${regex}"
                   "-DNOT_REGEX=${T_NOT_REGEX}" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
                   -P ${run_check})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
endfunction()

set(lmp_lbfs_run $<TARGET_FILE:lmp_lbfs> -log none -nocite)
lbfs_script_test(lmp_lbfs_lists_styles ok
                 "registered command style lbfs/info.*Currently loaded plugin styles:.*command style lbfs/info.*LBFS styles:"
                 COMMAND ${lmp_lbfs_run} -var lbfs_plugin $<TARGET_FILE:lbfsplugin>
                         -in ${here}/in.plugin_list
                 LABELS plugin)
# LBFS_SIMD=base selects the baseline kernels in the plugin too (portable builds)
if(LBFS_SIMD_MULTI)
  lbfs_script_test(lmp_lbfs_simd_env_base ok "LBFS SIMD kernels: base"
                   COMMAND ${lmp_lbfs_run} -var lbfs_plugin $<TARGET_FILE:lbfsplugin>
                           -in ${here}/in.plugin_list
                   LABELS plugin)
  set_tests_properties(lmp_lbfs_simd_env_base PROPERTIES ENVIRONMENT "LBFS_SIMD=base")
endif()
# Each file must stop the run (non-zero status, nothing after `plugin load` executed) with its
# message: name;file;expected message.
set(fatal_loads
    "lmp_lbfs_missing_file_is_fatal|/nonexistent/lbfs_missing.so|ERROR: plugin load: cannot load '/nonexistent/lbfs_missing.so': .*No such file"
    "lmp_lbfs_broken_file_is_fatal|$<TARGET_FILE:broken_plugin>|ERROR: plugin load: cannot load '.*broken_plugin.so': .*undefined symbol: lbfs_test_symbol_that_does_not_exist"
    "lmp_lbfs_not_a_plugin_is_fatal|$<TARGET_FILE:not_a_plugin>|ERROR: plugin load: '.*not_a_plugin.so' is not a LAMMPS plugin"
    "plugin_refuses_other_version|$<TARGET_FILE:refuse_version_plugin>|ERROR: LBFS plugin refused: compiled for LAMMPS version 20000101 but loaded into LAMMPS version 20210929"
    "plugin_refuses_exceptions_mismatch|$<TARGET_FILE:refuse_exceptions_plugin>|ERROR: LBFS plugin refused: compiled with -DLAMMPS_EXCEPTIONS but the host LAMMPS was built without it"
    "plugin_refuses_integer_size_mismatch|$<TARGET_FILE:refuse_bigbig_plugin>|ERROR: LBFS plugin refused: integer sizes differ \\(bigint/tagint/imageint: plugin 8/8/8, host 8/4/4")
foreach(entry IN LISTS fatal_loads)
  string(REPLACE "|" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 file)
  list(GET entry 2 regex)
  lbfs_script_test(${name} fail "${regex}"
                   COMMAND ${lmp_lbfs_run} -var lbfs_plugin ${file} -in ${here}/in.plugin_load
                   NOT_REGEX "still running" LABELS plugin)
endforeach()

# Debian's own /usr/bin/lmp through the PYTHON package (docs/plugin.md).
find_program(DEBIAN_LMP lmp PATHS /usr/bin NO_DEFAULT_PATH)
if(DEBIAN_LMP)
  lbfs_script_test(debian_lmp_python_route ok
                   "LBFS: registered [1-9][0-9]* styles from .*LBFS styles:.*  pair granular/suspension"
                   COMMAND ${DEBIAN_LMP} -log none -nocite -var lbfs_plugin $<TARGET_FILE:lbfsplugin>
                           -var lbfs_include ${CMAKE_SOURCE_DIR}/plugin/lbfs_register.lmp
                           -in ${here}/in.python_route
                   LABELS plugin)
endif()

# Opt-in: the same input under a PLUGIN-enabled stock LAMMPS (tools/build_stock_lammps.sh).
set(LBFS_STOCK_LMP "${CMAKE_SOURCE_DIR}/.cache/lammps-stock/build/lmp" CACHE FILEPATH
    "PLUGIN-enabled stock LAMMPS 29Sep2021 for the `stock` test")
add_test(NAME stock_lammps_loads_plugin
         COMMAND ${CMAKE_COMMAND} "-DCMD=${LBFS_STOCK_LMP};-log;none;-nocite;-var;lbfs_plugin;$<TARGET_FILE:lbfsplugin>;-in;${here}/in.plugin_list"
                 -DEXPECT=ok "-DREGEX=LBFS styles:.*  pair granular/suspension"
                 -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/stock -P ${run_check})
set_tests_properties(stock_lammps_loads_plugin PROPERTIES LABELS "plugin;stock;long")
