# micro-benchmarks (Google Benchmark) and simulator peer benchmarks; built, not run by ctest
foreach(folder evorof robot3d render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
