# lbm_core benchmark: MLUPS of the liquid box and of a sloshing tank against STREAM triad.
add_executable(lbm_bench lbm_bench.cpp)
target_link_libraries(lbm_bench PRIVATE lbm_core lbfs_warnings)
target_compile_options(lbm_bench PRIVATE $<$<CONFIG:Release>:-O3>)
if(LBFS_NATIVE)
  target_compile_options(lbm_bench PRIVATE -march=native)
endif()

# Benchmark (c) of issue 3: free-surface tank with direct-forced spheres and a bounce-back impactor.
add_executable(particles_bench particles_bench.cpp)
target_link_libraries(particles_bench PRIVATE lbm_core lbfs_warnings)
target_compile_options(particles_bench PRIVATE $<$<CONFIG:Release>:-O3>)
if(LBFS_NATIVE)
  target_compile_options(particles_bench PRIVATE -march=native)
endif()
