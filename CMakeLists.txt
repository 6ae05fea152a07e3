cmake_minimum_required(VERSION 3.25)
project(EvoRoF VERSION 0.1.0 DESCRIPTION "Evolutionary robotics of modular robots" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(EVOROF_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(EVOROF_BENCHMARKS "Build the benchmarks (tools/benchmarks)" ON)
# islands, evaluations and sweeps over the ranks of an MPI job (docs/distributed.md): on when
# MPI is found; OFF builds one process as before
find_package(MPI COMPONENTS CXX QUIET)
option(EVOROF_MPI "Run over MPI ranks under mpirun/srun (Debian: openmpi-bin libopenmpi-dev)"
       ${MPI_CXX_FOUND})
if(EVOROF_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "MPI not found: install the Debian packages 'openmpi-bin libopenmpi-dev' "
                      "(or run tools/setup), or configure with -DEVOROF_MPI=OFF")
endif()
option(EVOROF_FUZZ "Build the libFuzzer targets (tests/fuzz; clang only), ASan + UBSan" OFF)
if(EVOROF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EVOROF_FUZZ needs clang: configure with CC=clang CXX=clang++ "
                        "(Debian package clang)")
  endif()
  # line tables, not full debug information: the sanitizers' reports still name file and line,
  # and the tree compiles in about a third of the time
  add_compile_options(-O1 -gline-tables-only -fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EVOROF_SANITIZE)
  add_compile_options(-O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)
include(cmake/ProjectOptions.cmake)

configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/generated/evorof_version.h @ONLY)

add_subdirectory(evorof)
add_subdirectory(robot3d)
add_subdirectory(experiments)
include(cmake/Python.cmake)
include(cmake/Install.cmake)

if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
  include(cmake/Testing.cmake)
  add_subdirectory(tests)
  if(EVOROF_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
  if(EVOROF_BENCHMARKS)
    add_subdirectory(tools/benchmarks)
  endif()
endif()
