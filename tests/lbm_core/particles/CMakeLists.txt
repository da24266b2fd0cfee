# Particle coupling of lbm_core (moving bounce-back spheres, direct forcing).
# Default set: labels lbm_core;particles. Slow validation: lbm_core;particles;long.
# (A ';' list does not survive gtest_discover_tests' PROPERTIES, so the common labels are set on
# the directory and only `long` per executable.)
set_property(DIRECTORY APPEND PROPERTY LABELS lbm_core particles)
# lbfs_particle_gtest(<exe> <label or ""> <sources...>): one particle test executable on lbm_core,
# one OpenMP thread, its tests discovered with the extra label.
function(lbfs_particle_gtest exe label)
  add_executable(${exe} ${ARGN})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${exe} PRIVATE lbm_core GTest::gtest_main lbfs_warnings)
  if(label)
    gtest_discover_tests(${exe} PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=1
                         DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
add_executable(lbm_core_particles_tests test_particles_unit.cpp test_particles_flow.cpp
                                       test_particles_threads.cpp test_particles_storage.cpp)
target_include_directories(lbm_core_particles_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lbm_core_particles_tests PRIVATE lbm_core GTest::gtest_main lbfs_warnings)
# One OpenMP thread: on the shared 2-core CI/dev machine spinning OpenMP barriers made these
# small boxes ~8x slower with 2 threads; the tests check physics, not threading.
# ParticlesThreads sets its own thread counts (omp_set_num_threads: 1, then 2).
gtest_discover_tests(lbm_core_particles_tests PROPERTIES
                     ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)

lbfs_particle_gtest(lbm_core_particles_long_tests long test_particles_long.cpp)

# Fluid-body coupling (issues 11 and 14): lbm_core;particles;coupling.
lbfs_particle_gtest(lbm_core_particles_coupling_tests coupling test_particles_momentum.cpp)

# Settling bounce-back spheres (issue 14, item 1): default part lbm_core;particles;coupling, the
# 20 000-step matrix lbm_core;particles;coupling;long.
lbfs_particle_gtest(lbm_core_particles_settling_tests coupling test_particles_settling.cpp)
lbfs_particle_gtest(lbm_core_particles_settling_long_tests "" test_particles_settling_long.cpp)
# Added by hand: gtest_discover_tests cannot pass a label list.
foreach(t MatrixTau055 MatrixTau060)
  add_test(NAME ParticlesSettlingLong.${t}
           COMMAND lbm_core_particles_settling_long_tests --gtest_filter=ParticlesSettlingLong.${t})
  set_tests_properties(ParticlesSettlingLong.${t} PROPERTIES LABELS "lbm_core;particles;coupling;long"
                       ENVIRONMENT OMP_NUM_THREADS=1 TIMEOUT 3600)
endforeach()

# Drag at Re 10-30 against Schiller-Naumann (issue 14): lbm_core;particles;coupling;long.
lbfs_particle_gtest(lbm_core_particles_drag_re_tests "" test_particles_drag_re.cpp)
foreach(t SchillerNaumannRe10 SchillerNaumannRe30 FreeSphereHoversAtFixedSphereDrag)
  add_test(NAME ParticlesDragRe.${t}
           COMMAND lbm_core_particles_drag_re_tests --gtest_filter=ParticlesDragRe.${t})
  set_tests_properties(ParticlesDragRe.${t} PROPERTIES LABELS "lbm_core;particles;coupling;long"
                       ENVIRONMENT OMP_NUM_THREADS=1 TIMEOUT 3600)
endforeach()
