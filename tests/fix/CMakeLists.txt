# fix lb/freesurface: the LAMMPS-grid halo exchange (no LAMMPS), LAMMPS-driven tests through
# the library API, serial vs MPI equivalence, restart equivalence, error messages.
# Labels: fix (all), mpi, long.
set(here "${CMAKE_CURRENT_SOURCE_DIR}")
set(run_check "${CMAKE_SOURCE_DIR}/tests/cmake/run_and_check.cmake")

if(TARGET lbm_core)
  add_executable(test_lbfs_halo_exchange test_lbfs_halo_exchange.cpp
                                         "${CMAKE_SOURCE_DIR}/plugin/lbfs_halo_exchange.cpp")
  target_include_directories(test_lbfs_halo_exchange PRIVATE "${CMAKE_SOURCE_DIR}/plugin")
  target_link_libraries(test_lbfs_halo_exchange PRIVATE lbm_core lbfs_gtest_mpi_main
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

# Serial vs mpirun -np 2 / -np 4 on several processor grids (fluid alone: bitwise; with a
# falling impactor and suspended particles across sub-domain borders: round-off).
find_program(LBFS_MPIRUN mpirun)
find_program(LBFS_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LBFS_MPIRUN AND LBFS_DEBIAN_PYTHON)
  add_test(NAME fix_lb_serial_vs_mpi_fluid_bitwise
           COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/run_mpi_compare.py $<TARGET_FILE:lmp_lbfs>
                   $<TARGET_FILE:lbfsplugin> ${here}/in.mpi_fluid 200 0 1e-12
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME fix_lb_serial_vs_mpi_coupled
           COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/run_mpi_compare.py $<TARGET_FILE:lmp_lbfs>
                   $<TARGET_FILE:lbfsplugin> ${here}/in.mpi 200 1e-11 1e-9
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # A restart written on N ranks continues on M ranks like the serial run.
  add_test(NAME fix_lb_restart_across_rank_counts
           COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/run_restart_ranks.py $<TARGET_FILE:lmp_lbfs>
                   $<TARGET_FILE:lbfsplugin> ${here}/in.restart_ranks 1e-11
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fix_lb_serial_vs_mpi_fluid_bitwise fix_lb_serial_vs_mpi_coupled
                       fix_lb_restart_across_rank_counts PROPERTIES LABELS "fix;mpi" TIMEOUT 300)
endif()

# The lattice side file of the restart (MPI-IO, no LAMMPS): written on N ranks, read on N in
# another split and on 1; a 2.15e9-cell lattice in a sparse file.
if(TARGET lbm_core AND LBFS_MPIRUN)
  add_executable(test_lbfs_fluid_restart test_lbfs_fluid_restart.cpp
                                         "${CMAKE_SOURCE_DIR}/plugin/lbfs_fluid_restart.cpp")
  target_include_directories(test_lbfs_fluid_restart PRIVATE "${CMAKE_SOURCE_DIR}/plugin")
  target_link_libraries(test_lbfs_fluid_restart PRIVATE lbm_core lbfs_gtest_mpi_main
                                                        lbfs_warnings)
  target_compile_definitions(test_lbfs_fluid_restart PRIVATE OMPI_SKIP_MPICXX)
  foreach(np 2 3)
    add_test(NAME fix_lb_restart_lattice_file_np${np}
             COMMAND ${LBFS_MPIRUN} --allow-run-as-root --oversubscribe -np ${np}
                     $<TARGET_FILE:test_lbfs_fluid_restart>
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(fix_lb_restart_lattice_file_np${np} PROPERTIES LABELS "fix;mpi"
                         TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=1")
  endforeach()
endif()

# Illegal input stops the run with a message naming the keyword and what is allowed.
set(good "dx 0.2 tau 0.8 density 1.0 gravity 0 0 -20 fill_height 2.5")
function(lbfs_fix_error name regex args)
  cmake_parse_arguments(E "" "PZ;NP;EXTRA;DT2" "" ${ARGN})
  if(NOT E_DT2)
    set(E_DT2 1e-3)
  endif()
  if(NOT E_PZ)
    set(E_PZ 1.0)
  endif()
  if(NOT E_EXTRA)
    set(E_EXTRA "variable lbfs_extra equal 0")    # an empty -var value would swallow -in
  endif()
  set(cmd $<TARGET_FILE:lmp_lbfs> -log none -nocite -var lbfs_plugin $<TARGET_FILE:lbfsplugin>
          -var pz ${E_PZ} -var dt2 ${E_DT2} -var args "${args}" -var extra "${E_EXTRA}" -in ${here}/in.error)
  set(labels fix)
  if(E_NP)
    set(cmd ${LBFS_MPIRUN} --allow-run-as-root --oversubscribe -np ${E_NP} ${cmd})
    set(labels "fix;mpi")
  endif()
  string(REPLACE ";" "\\;" cmd_escaped "${cmd}")
  add_test(NAME fix_lb_error_${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" -DEXPECT=fail "-DREGEX=${regex}"
                   "-DNOT_REGEX=LBFS-TEST: run finished"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/error_${name} -P ${run_check})
  set_tests_properties(fix_lb_error_${name} PROPERTIES LABELS "${labels}")
endfunction()
lbfs_fix_error(unknown_keyword
  "Illegal fix lb/freesurface command: unknown keyword colour \\(allowed: dx nu tau" "${good} colour red")
lbfs_fix_error(collision
  "Illegal fix lb/freesurface command: collision mrt \\(allowed: bgk, trt\\)" "${good} collision mrt")
lbfs_fix_error(wall_on_periodic_axis
  "Illegal fix lb/freesurface command: walls x noslip: the LAMMPS box is periodic in x" "${good} walls x noslip")
lbfs_fix_error(periodic_on_wall_axis
  "Illegal fix lb/freesurface command: walls zlo periodic: the LAMMPS box is not periodic in z \\(allowed: noslip, freeslip\\)"
  "${good} walls zlo periodic")
lbfs_fix_error(wall_type
  "Illegal fix lb/freesurface command: walls zhi sticky \\(allowed types: noslip, freeslip, periodic\\)" "${good} walls zhi sticky")
lbfs_fix_error(not_a_number
  "Illegal fix lb/freesurface command: dx expects a number, got 'fine'" "dx fine tau 0.8 density 1")
lbfs_fix_error(not_an_integer
  "Illegal fix lb/freesurface command: substeps expects an integer, got '2.5'" "${good} substeps 2.5")
lbfs_fix_error(missing_value
  "Illegal fix lb/freesurface command: gravity needs three components gx gy gz" "${good} gravity 0 0")
lbfs_fix_error(missing_dx "Illegal fix lb/freesurface command: dx is required" "tau 0.8 density 1.0")
lbfs_fix_error(nu_and_tau "Illegal fix lb/freesurface command: give exactly one of nu or tau"
  "${good} nu 1.0")
lbfs_fix_error(tau_range "Illegal fix lb/freesurface command: tau must be > 0.5, got 0.5"
  "dx 0.2 tau 0.5 density 1.0")
lbfs_fix_error(substeps "Illegal fix lb/freesurface command: substeps must be >= 1, got 0"
  "${good} substeps 0")
lbfs_fix_error(unknown_group "Illegal fix lb/freesurface command: coupled_group nobody is not a group"
  "${good} coupled_group nobody")
lbfs_fix_error(box_not_multiple_of_dx "the box length in x \\(4\\) is not a multiple of dx \\(0.3\\)"
  "dx 0.3 tau 0.8 density 1.0 fill_height 2.5")
lbfs_fix_error(gravity_too_large "lattice gravity 0.02 > 0.01"
  "dx 0.2 tau 0.8 density 1.0 gravity 0 0 -4000")
lbfs_fix_error(particle_outside_liquid
  "1 coupled_group particle\\(s\\) start outside the liquid" "${good} coupled_group p" PZ 3.5)
lbfs_fix_error(timestep_changed
  "the time step changed after the lattice was built \\(LB step 0.001 -> 0.002\\)"
  "${good}" DT2 2e-3)
lbfs_fix_error(body_too_fast
  "a coupled body moves at lattice speed 0.3 \\(Mach 0.52\\) > 0.25 at step 0"
  "${good} bounceback_group p" EXTRA "velocity p set 0 0 -60")
if(LBFS_MPIRUN)
  lbfs_fix_error(subdomains_off_lattice_planes
    "the LAMMPS sub-domains do not lie on lattice planes \\(20 x 20 x 22 cells on a 1 x 1 x 2 processor grid\\)"
    "${good}" NP 2 EXTRA "balance 1.0 z 0.43")
  lbfs_fix_error(coupled_needs_ghost_velocity
    "coupled_group on several MPI ranks needs comm_modify vel yes"
    "${good} coupled_group p" NP 2 EXTRA "comm_modify cutoff 1.0")
endif()

# The example inputs (examples/hydrostatic), slow: label long.
add_test(NAME fix_lb_example_hydrostatic
         COMMAND ${CMAKE_COMMAND}
                 "-DCMD=$<TARGET_FILE:lmp_lbfs>;-log;none;-nocite;-var;lbfs_plugin;$<TARGET_FILE:lbfsplugin>;-in;${CMAKE_SOURCE_DIR}/examples/hydrostatic/in.hydrostatic"
                 -DEXPECT=ok "-DREGEX=\n +2000 2 [-0-9.e]+ -3(19\\.9[5-9]|20\\.0[0-5])[0-9]* -320 320\\.06 1600 "
                 -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/example_hydrostatic -P ${run_check})
add_test(NAME fix_lb_example_drop
         COMMAND ${CMAKE_COMMAND}
                 "-DCMD=$<TARGET_FILE:lmp_lbfs>;-log;none;-nocite;-var;lbfs_plugin;$<TARGET_FILE:lbfsplugin>;-in;${CMAKE_SOURCE_DIR}/examples/hydrostatic/in.drop"
                 -DEXPECT=ok "-DREGEX=\n +3000 3 [-0-9.e]+ [-0-9.e]+ [-0-9.e]+ [-0-9.e]+ 320\\.06 "
                 -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/example_drop -P ${run_check})
set_tests_properties(fix_lb_example_hydrostatic fix_lb_example_drop PROPERTIES
                     LABELS "fix;long" ENVIRONMENT "OMP_NUM_THREADS=1")
