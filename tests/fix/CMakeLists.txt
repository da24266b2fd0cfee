# fix lb/freesurface: LAMMPS-driven tests through the library API, serial vs MPI equivalence,
# restart equivalence, error messages.
# Labels: fix (all), mpi, long.
set(here "${CMAKE_CURRENT_SOURCE_DIR}")
set(run_check "${CMAKE_SOURCE_DIR}/tests/cmake/run_and_check.cmake")

# plugin/lbfs_mpi_check.h: the message of a failing MPI call (no LAMMPS run needed).
add_executable(test_lbfs_mpi_check test_lbfs_mpi_check.cpp)
target_include_directories(test_lbfs_mpi_check PRIVATE "${CMAKE_SOURCE_DIR}/plugin")
target_link_libraries(test_lbfs_mpi_check PRIVATE lbfs_lammps_headers lbfs_gtest_mpi_main
                                                  lbfs_warnings)
gtest_discover_tests(test_lbfs_mpi_check PROPERTIES LABELS "fix")

# <name>.cpp: GoogleTest cases that drive LAMMPS through the plugin (one thread, run in this
# build folder), labels as given.
function(lbfs_fix_lammps_gtest name labels)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE "${CMAKE_SOURCE_DIR}/plugin"
                                             "${CMAKE_SOURCE_DIR}/tests/common")
  target_link_libraries(${name} PRIVATE lbfs_plugin_command GTest::gtest_main lbfs_warnings)
  target_compile_definitions(${name} PRIVATE LBFS_PLUGIN_PATH="$<TARGET_FILE:lbfsplugin>")
  add_dependencies(${name} lbfsplugin)
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" ENVIRONMENT "OMP_NUM_THREADS=1"
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
lbfs_fix_lammps_gtest(test_fix_lb_lammps "fix")

# Serial vs mpirun -np 2 / -np 4 on several processor grids (fluid alone: bitwise; with a
# falling impactor and suspended particles across sub-domain borders: round-off).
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
  # Batched reductions: MPI_Allreduce per MD step, counted with a PMPI wrapper (LD_PRELOAD,
  # which a sanitizer runtime must precede: not in sanitizer builds). Measured 4.02 and 6.99
  # (5.99 + 1: the implicit Ladd term of the bounce-back impactor reduces its loads before the
  # stream, docs/fix_lb_freesurface.md).
  if(NOT LBFS_SANITIZE)
    add_library(lbfs_pmpi_count MODULE pmpi_count_allreduce.c)
    target_link_libraries(lbfs_pmpi_count PRIVATE MPI::MPI_C)
    add_test(NAME fix_lb_allreduce_per_step_fluid
             COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/run_count_allreduce.py $<TARGET_FILE:lmp_lbfs>
                     $<TARGET_FILE:lbfsplugin> $<TARGET_FILE:lbfs_pmpi_count> ${here}/in.mpi_fluid 4.1
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    add_test(NAME fix_lb_allreduce_per_step_coupled
             COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/run_count_allreduce.py $<TARGET_FILE:lmp_lbfs>
                     $<TARGET_FILE:lbfsplugin> $<TARGET_FILE:lbfs_pmpi_count> ${here}/in.mpi 7.1
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(fix_lb_allreduce_per_step_fluid fix_lb_allreduce_per_step_coupled
                         PROPERTIES LABELS "fix;mpi" TIMEOUT 300)
  endif()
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

# Illegal input stops the run with a message naming the keyword and what is allowed. WARN: the
# input is legal but doubtful; the run must finish and print the message (test fix_lb_warning_*).
set(good "dx 0.2 tau 0.8 density 1.0 gravity 0 0 -20 fill_height 2.5")
function(lbfs_fix_error name regex args)
  cmake_parse_arguments(E "WARN" "PZ;NP;EXTRA;DT2;NOT_REGEX" "" ${ARGN})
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
  set(kind error)
  set(expect fail)
  set(not_regex "LBFS-TEST: run finished")
  if(E_WARN)    # CMake's . matches newlines: the message, then the end of the run
    set(kind warning)
    set(expect ok)
    set(regex "${regex}.*LBFS-TEST: run finished")
    set(not_regex "${E_NOT_REGEX}")
  endif()
  add_test(NAME fix_lb_${kind}_${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" -DEXPECT=${expect} "-DREGEX=${regex}"
                   "-DNOT_REGEX=${not_regex}"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${kind}_${name} -P ${run_check})
  set_tests_properties(fix_lb_${kind}_${name} PROPERTIES LABELS "${labels}")
endfunction()
lbfs_fix_error(unknown_keyword
  "Illegal fix lb/freesurface command: unknown keyword colour \\(allowed: dx nu tau" "${good} colour red")
lbfs_fix_error(collision
  "Illegal fix lb/freesurface command: collision mrt \\(allowed: bgk, trt\\)" "${good} collision mrt")
lbfs_fix_error(precision
  "Illegal fix lb/freesurface command: precision half \\(allowed: double, float\\)" "${good} precision half")
lbfs_fix_error(bounceback_release_below_one
  "Illegal fix lb/freesurface command: bounceback_release must be a finite number of LB steps >= 1 \\(1: the load at once\\), got 0.5"
  "${good} bounceback_release 0.5")
lbfs_fix_error(bounceback_release_not_a_number
  "Illegal fix lb/freesurface command: bounceback_release expects a number, got 'slow'"
  "${good} bounceback_release slow")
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
lbfs_fix_error(two_fluids
  "Fix lb/freesurface: fix other is already a lb/freesurface fluid; only one fix lb/freesurface may be defined"
  "${good}" EXTRA "fix other all lb/freesurface ${good}")
lbfs_fix_error(fill_height_above_box
  "Illegal fix lb/freesurface command: fill_height 4.5 lies outside the box in z \\(0 to 4.4\\)"
  "${good} fill_height 4.5")
lbfs_fix_error(fill_height_below_box
  "Illegal fix lb/freesurface command: fill_height -0.1 lies outside the box in z \\(0 to 4.4\\)"
  "${good} fill_height -0.1")
# Grain radius 0.025 = 0.125 dx (error), 0.3 = 1.5 dx (warning), 0.4 = 2 dx (neither).
lbfs_fix_error(grain_below_lattice
  "coupled_group grain radius 0.025 = 0.125 dx is too small for direct forcing: at radius <= 0.866 dx"
  "${good} coupled_group p" EXTRA "set atom 1 diameter 0.05")
lbfs_fix_error(grain_coarse
  "WARNING: Fix lb/freesurface: coupled_group grain radius 0.3 = 1.5 dx is below 2 dx"
  "${good} coupled_group p" WARN EXTRA "set atom 1 diameter 0.6")
lbfs_fix_error(grain_resolved "lattice 20 x 20 x 22 cells" "${good} coupled_group p" WARN
  NOT_REGEX "grain radius")
if(LBFS_MPIRUN)
  lbfs_fix_error(subdomains_off_lattice_planes
    "the LAMMPS sub-domains do not lie on lattice planes \\(20 x 20 x 22 cells on a 1 x 1 x 2 processor grid\\)"
    "${good}" NP 2 EXTRA "balance 1.0 z 0.43")
  # Every rank sees the smallest radius (one reduction): error->all, a clean stop on 2 ranks.
  lbfs_fix_error(grain_below_lattice_np2 "coupled_group grain radius 0.025 = 0.125 dx is too small"
    "${good} coupled_group p" NP 2 EXTRA "set atom 1 diameter 0.05")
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

# Momentum balance of direct-forced grains (buoyancy, interior fluid, added mass): label coupling.
lbfs_fix_lammps_gtest(test_fix_lb_coupling "fix;coupling")
# bounceback_release: quiet force, same terminal speed (label coupling).
lbfs_fix_lammps_gtest(test_fix_lb_bbody_release "fix;coupling")
# md_substeps / substeps: the bounce-back load seen between and over LB steps (label coupling).
lbfs_fix_lammps_gtest(test_fix_lb_md_substeps "fix;coupling")
if(LBFS_MPIRUN)
  set(cmd ${LBFS_MPIRUN} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:lmp_lbfs> -log none
          -nocite -var lbfs_plugin $<TARGET_FILE:lbfsplugin> -in ${here}/in.neutral_mpi)
  string(REPLACE ";" "\\;" cmd_escaped "${cmd}")
  add_test(NAME fix_lb_neutral_grain_on_rank_border
           COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" -DEXPECT=ok
                   "-DREGEX=LBFS-TEST: neutral grain at rest" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${run_check})
  set_tests_properties(fix_lb_neutral_grain_on_rank_border PROPERTIES
                       LABELS "fix;mpi;coupling" ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)
endif()
# Compressibility of the liquid column (issue 14, item 2): 3 g_lb H_lb with g_lb = g dt^2/dx
# and H_lb the liquid depth in cells. fill_height 2.5 = 12.5 cells: rows 0-11 liquid, row 12
# interface, so H_lb = 13 cells; g = 50, 60, 500, 520 give g_lb = 2.5e-4, 3e-4, 2.5e-3, 2.6e-3
# and 3 g_lb H_lb = 0.975 %, 1.17 %, 9.75 %, 10.14 %: none, warning, warning, error. A box full
# of liquid: H_lb = the box height, 22 cells (g = 50: 1.65 %).
set(remedies "finer dx, or a smaller time step at fixed nu \\(through tau.*no gravity on the liquid and fix gravity on the bodies with their excess weight")
set(fluid "dx 0.2 tau 0.8 density 1.0")
lbfs_fix_error(density_range_below_1pc "hydrostatic density range 3 g_lb H_lb = 0.00975 \\(H_lb = 13 cells"
  "${fluid} gravity 0 0 -50 fill_height 2.5" WARN NOT_REGEX "WARNING: Fix lb/freesurface: the hydrostatic")
lbfs_fix_error(density_range_above_1pc
  "WARNING: Fix lb/freesurface: the hydrostatic density range of the liquid, 3 g_lb H_lb = 0.0117 \\(1.17 %, g_lb = 0.0003, H_lb = 13 cells of liquid along gravity\\) exceeds 1 %.*${remedies}"
  "${fluid} gravity 0 0 -60 fill_height 2.5" WARN)
lbfs_fix_error(density_range_below_10pc "3 g_lb H_lb = 0.0975 \\(9.75 %.*exceeds 1 %"
  "${fluid} gravity 0 0 -500 fill_height 2.5" WARN NOT_REGEX "ERROR")
lbfs_fix_error(density_range_above_10pc
  "ERROR: Fix lb/freesurface: the hydrostatic density range of the liquid, 3 g_lb H_lb = 0.101 \\(10.1 %, g_lb = 0.0026, H_lb = 13 cells.*exceeds 10 %.*${remedies}"
  "${fluid} gravity 0 0 -520 fill_height 2.5")
lbfs_fix_error(density_range_full_box "3 g_lb H_lb = 0.0165 \\(1.65 %, g_lb = 0.00025, H_lb = 22 cells.*exceeds 1 %"
  "${fluid} gravity 0 0 -50" WARN)
# Speed a body reaches from rest (issue 14, item 4): the lesser of free fall over the liquid
# depth sqrt(2 a H), a = F/(m + rho_f V/2), and Stokes F/(6 pi mu R). The body: radius 0.4,
# mass pi/6 (create_atoms' diameter 1 at density 1; set diameter keeps it), V = 0.26808;
# no gravity on the liquid, fix gravity g on the body: F = m g; mu = nu = 0.1 dx^2/dt = 4;
# H = 13 cells = 2.6. g = 20: Stokes 10.472/30.159 = 0.34722 (free fall 9.10): lattice speed
# 0.34722 dt/dx = 0.001736, Mach 0.003007. g = 20000: free fall sqrt(2 * 15923.4 * 2.6) =
# 287.75 (Stokes 347.2): lattice speed 1.439, Mach 2.492.
lbfs_fix_error(speed_estimate_stokes
  "estimated body speed from rest: lattice speed 0.001736, Mach 0.003007 \\(Stokes settling speed"
  "${fluid} fill_height 2.5 bounceback_group p" WARN EXTRA "fix g p gravity 20 vector 0 0 -1")
lbfs_fix_error(speed_estimate_free_fall
  "estimated body speed from rest: lattice speed 1.439, Mach 2.492 \\(free fall over the liquid depth"
  "${fluid} fill_height 2.5 bounceback_group p" WARN EXTRA "fix g p gravity 20000 vector 0 0 -1")
set_tests_properties(fix_lb_warning_density_range_below_1pc fix_lb_warning_density_range_above_1pc
  fix_lb_warning_density_range_below_10pc fix_lb_error_density_range_above_10pc
  fix_lb_warning_density_range_full_box fix_lb_warning_speed_estimate_stokes
  fix_lb_warning_speed_estimate_free_fall PROPERTIES LABELS "fix;coupling")
# A bounce-back body reaching into a wall (issue 14, item 3): named, once per run (two runs:
# exactly two warnings; the body in the middle is never named).
set(cmd $<TARGET_FILE:lmp_lbfs> -log none -nocite -var lbfs_plugin $<TARGET_FILE:lbfsplugin>
        -in ${here}/in.wall_contact)
add_test(NAME fix_lb_warning_body_in_wall
         COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" -DEXPECT=ok
                 "-DREGEX=WARNING: Fix lb/freesurface: bounceback_group body \\(atom ID 2\\) reaches 0.5 cells into the zhi wall \\(noslip\\) at step 0.*into the zhi wall \\(noslip\\) at step 1:.*LBFS-TEST: run finished"
                 "-DNOT_REGEX=atom ID 1\\)|into the zhi wall.*into the zhi wall.*into the zhi wall"
                 -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/warning_body_in_wall -P ${run_check})
set_tests_properties(fix_lb_warning_body_in_wall PROPERTIES LABELS "fix;coupling")
# Implicit Ladd term through LAMMPS (issue 14, item 1): rho_s/rho_f = 1.16 at tau = 0.55 settles
# steadily in a closed box, excess weight on the body (the input states the expectations).
# The same lattice with md_substeps 3: the implicit term holds there too (measured v after 4000
# LB steps 0.25255 vs 0.25257 with md_substeps 1; the explicit coupling blew up at LB step 45).
foreach(md 1 3)
  if(md EQUAL 1)
    set(name fix_lb_bbody_light_settles)
    set(dir bbody_light)
  else()
    set(name fix_lb_bbody_light_settles_md_substeps)
    set(dir bbody_light_md)
  endif()
  set(cmd $<TARGET_FILE:lmp_lbfs> -log none -nocite -var lbfs_plugin $<TARGET_FILE:lbfsplugin>
          -var md ${md} -in ${here}/in.bbody_light)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" -DEXPECT=ok "-DREGEX=LBFS-TEST: settling steady"
                   "-DNOT_REGEX=ERROR|WARNING: Fix lb/freesurface"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${dir} -P ${run_check})
  set_tests_properties(${name} PROPERTIES LABELS "fix;coupling" ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
lbfs_fix_error(substeps_and_md_substeps
  "Illegal fix lb/freesurface command: substeps 2 and md_substeps 3: give at most one of them > 1"
  "${good} substeps 2 md_substeps 3")
lbfs_fix_error(convention "Illegal fix lb/freesurface command: convention ideal \\(allowed: physical, authors\\)"
  "${good} convention ideal")
# Lubrication at full strength (issue 11): a sphere driven by a constant force toward the
# bottom no-slip wall closes the gap as Brenner's law, h(t) = h0 exp(-F t/(6 pi mu a^2)) and the
# exact resistance (Brenner 1961), within 10 % from h = 0.1 a to 0.05 a, with the consistent
# model (its wall cutoff calibrated to the lattice, docs/lubrication_calibration.md) and MD
# sub-steps; the authors' model (prefactor 1/300) must miss it (below 0.8 x Brenner).
if(LBFS_DEBIAN_PYTHON)
  foreach(model consistent authors)
    if(model STREQUAL consistent)
      set(check --check 0.10)
    else()
      set(check --miss 0.8)
    endif()
    add_test(NAME fix_lb_brenner_approach_${model}
             COMMAND ${LBFS_DEBIAN_PYTHON} ${here}/lub_wall_resistance.py brenner_${model}.dat
                     --lmp $<TARGET_FILE:lmp_lbfs> --plugin $<TARGET_FILE:lbfsplugin>
                     --input ${here}/in.lub_wall --var potdir ${CMAKE_SOURCE_DIR}/potentials
                     --var model ${model} --var steps 6000 ${check}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(fix_lb_brenner_approach_${model} PROPERTIES LABELS "fix;coupling"
                         ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 600)
  endforeach()
endif()
