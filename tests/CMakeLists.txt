find_package(GTest REQUIRED)
include(GoogleTest)

# Tests are grouped by folder; each folder labels its tests. Slow validation runs carry the
# label `long` and stay out of the default run (`ctest -LE long`).
foreach(sub plugin lbm_core pair fix compute regression stability)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt")
    add_subdirectory(${sub})
  endif()
endforeach()
