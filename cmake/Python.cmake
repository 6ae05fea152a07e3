# The Python modules `robot3d` (robot3d/python/) and `evorof` (experiments/python/), with pybind11
# (Debian's pybind11-dev) for Debian's /usr/bin/python3 (python3-dev, python3-numpy): on where
# pybind11 is found, off by default in a sanitizer tree (EVOROF_SANITIZE, EVOROF_FUZZ: an
# instrumented module does not load into the uninstrumented interpreter, docs/reliability.md);
# -DEVOROF_PYTHON=OFF builds without them.
# Each is a package directory in build/python/ (its __init__.py beside the compiled _NAME
# module): PYTHONPATH=build/python imports both from the build tree. `cmake --install` puts them
# in P/lib/python3.X/dist-packages (on Debian's sys.path for P = /usr/local; docs/python.md).
set(Python_EXECUTABLE ${SYSTEM_PYTHON3})
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
set(python_default OFF)
if(pybind11_FOUND AND NOT EVOROF_SANITIZE AND NOT EVOROF_FUZZ)
  set(python_default ON)
endif()
option(EVOROF_PYTHON "The Python modules robot3d and evorof (Debian: pybind11-dev python3-dev)"
       ${python_default})
if(NOT EVOROF_PYTHON)
  return()
endif()
require_found(pybind11_FOUND "pybind11-dev python3-dev" "pybind11 (EVOROF_PYTHON=ON)")
# the libraries a module links are compiled position-independent (a module is a shared object)
set_target_properties(evorof_common evorof evorof_distributed evorof_commands robot3d
                      robot3d_render robot3d_commands experiments
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)
set(EVOROF_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(EVOROF_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)

# python_module(NAME SOURCES ... LIBS ...): the package build/python/NAME: NAME/__init__.py (the
# source folder's, copied) and the compiled NAME/_NAME module; installed with the libraries
function(python_module name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  # NO_EXTRAS: no link-time optimisation (it would compile the bindings twice) nor stripping
  pybind11_add_module(${name}_python MODULE NO_EXTRAS ${arg_SOURCES})
  set_target_properties(${name}_python PROPERTIES OUTPUT_NAME _${name}
                        LIBRARY_OUTPUT_DIRECTORY ${EVOROF_PYTHON_DIR}/${name})
  target_link_libraries(${name}_python PRIVATE ${arg_LIBS} project_warnings project_includes)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/__init__.py ${EVOROF_PYTHON_DIR}/${name}/__init__.py
                 COPYONLY)
  install(TARGETS ${name}_python LIBRARY DESTINATION ${EVOROF_PYTHON_INSTALL_DIR}/${name})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/__init__.py DESTINATION ${EVOROF_PYTHON_INSTALL_DIR}/${name})
endfunction()

add_subdirectory(robot3d/python)
add_subdirectory(experiments/python)
