# A project using an installed EvoRoF (tests/package/package_test.sh): main.cc is the first C++
# snippet of docs/robot3d.md, its includes on top and the rest in int main() { ... }.
cmake_minimum_required(VERSION 3.25)
project(evorof_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(EvoRoF 0.1 REQUIRED)
foreach(target evorof::common evorof::evorof robot3d::robot3d robot3d::render)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "find_package(EvoRoF) gives no ${target}")
  endif()
endforeach()
add_executable(consumer ${SNIPPET_MAIN})
target_link_libraries(consumer PRIVATE robot3d::robot3d)
