# Benchmarks (not tests). Each sub-folder with its own CMakeLists.txt joins.
foreach(sub lbm pair)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt")
    add_subdirectory(${sub})
  endif()
endforeach()
