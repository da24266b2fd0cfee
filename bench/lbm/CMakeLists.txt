# lbm_core benchmark: MLUPS of the liquid box and of a sloshing tank against STREAM triad.
add_executable(lbm_bench lbm_bench.cpp)
target_link_libraries(lbm_bench PRIVATE lbm_core lbfs_warnings)
target_compile_options(lbm_bench PRIVATE $<$<CONFIG:Release>:-O3>)
if(LBFS_NATIVE)
  target_compile_options(lbm_bench PRIVATE -march=native)
endif()
