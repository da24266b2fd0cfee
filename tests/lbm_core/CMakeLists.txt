# GoogleTest suite of lbm_core. Default set: label lbm_core; slow validation: lbm_core + long.
find_package(GTest REQUIRED)
include(GoogleTest)
# Every test of this folder carries `lbm_core` (a list inside gtest_discover_tests' PROPERTIES
# would be split into separate properties).
set_property(DIRECTORY APPEND PROPERTY LABELS lbm_core)

add_executable(lbm_core_tests
  test_single_phase.cpp
  test_free_surface.cpp
  test_halo_vtk.cpp
)
target_link_libraries(lbm_core_tests PRIVATE lbm_core GTest::gtest_main lbfs_warnings)
gtest_discover_tests(lbm_core_tests DISCOVERY_TIMEOUT 60)

add_executable(lbm_core_long_tests test_long.cpp)
target_link_libraries(lbm_core_long_tests PRIVATE lbm_core GTest::gtest_main lbfs_warnings)
gtest_discover_tests(lbm_core_long_tests PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)
# Particle-coupling tests (another engineer's folder) join when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/particles/CMakeLists.txt)
  add_subdirectory(particles)
endif()
