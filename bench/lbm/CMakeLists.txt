# lbm_core benchmarks: optimised like the library (-O3, -march=native with LBFS_NATIVE).
function(lbfs_add_lbm_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE lbm_core lbfs_warnings)
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O3>)
  if(LBFS_NATIVE)
    target_compile_options(${name} PRIVATE -march=native)
  endif()
endfunction()

# MLUPS of the liquid box and of a sloshing tank against STREAM triad.
lbfs_add_lbm_bench(lbm_bench)
# Benchmark (c) of issue 3: free-surface tank with direct-forced spheres and a bounce-back impactor.
lbfs_add_lbm_bench(particles_bench)
