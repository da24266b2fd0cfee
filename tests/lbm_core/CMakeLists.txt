# GoogleTest suite of lbm_core. Default set: label lbm_core; slow validation: lbm_core + long.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(lbm_core_tests
  test_single_phase.cpp
  test_free_surface.cpp
  test_halo_vtk.cpp
)
target_link_libraries(lbm_core_tests PRIVATE lbm_core GTest::gtest_main lbfs_warnings)
gtest_discover_tests(lbm_core_tests PROPERTIES LABELS lbm_core DISCOVERY_TIMEOUT 60)

add_executable(lbm_core_long_tests test_long.cpp)
target_link_libraries(lbm_core_long_tests PRIVATE lbm_core GTest::gtest_main lbfs_warnings)
gtest_discover_tests(lbm_core_long_tests PROPERTIES LABELS "lbm_core;long" DISCOVERY_TIMEOUT 60)
# Particle-coupling tests (another engineer's folder) join when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/particles/CMakeLists.txt)
  add_subdirectory(particles)
endif()
