# lbm_core: the free-surface lattice Boltzmann library (no LAMMPS dependency).
add_library(lbm_core STATIC
  block.cpp
  halo_exchange.cpp
  kernels_dispatch.cpp
  simd.cpp
  fluid.cpp
  initial_state.cpp
  stepper_common.cpp
  coupling.cpp
  liquid_stepper.cpp
  free_surface_stepper.cpp
  vtk_writer.cpp
  halo_exchange_mpi.cpp
  particles_moving_spheres.cpp
  particles_moving_spheres_loads.cpp
  particles_direct_forcing.cpp
)
# the stream-collide kernels, once per SIMD level (lbm_core/simd.h)
foreach(unit kernels.cpp kernels_links.cpp kernels_pair.cpp)
  lbfs_simd_copies(lbm_core ${unit})
endforeach()
set_target_properties(lbm_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lbm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(lbm_core PUBLIC cxx_std_17)
# halo_exchange_mpi.h includes mpi.h: C bindings only (the C++ ones need an extra library).
target_compile_definitions(lbm_core PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
target_link_libraries(lbm_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen MPI::MPI_C PRIVATE lbfs_warnings)
# The stream-collide kernel is memory bound; -O3 lets GCC vectorise the fused row loop.
target_compile_options(lbm_core PRIVATE $<$<CONFIG:Release>:-O3>)
# -ffp-contract=off (the project's flags, top-level CMakeLists.txt) matters here: the SIMD fast
# path, its padded tail and the general per-link path must round identically, or results would
# depend on how rows are split into sub-domains, and on the SIMD level.
