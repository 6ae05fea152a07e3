# the Python modules' tests (pytest, Debian's python3-pytest), run by Debian's /usr/bin/python3
# from the repository root with the modules of this build tree (build/python) on its path
if(NOT EVOROF_PYTHON)
  return()
endif()
foreach(module robot3d evorof)
  add_test(NAME python_${module}
           COMMAND ${SYSTEM_PYTHON3} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${module}.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_${module} PROPERTIES LABELS integration TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${EVOROF_PYTHON_DIR};EVOROF_BIN=${PROJECT_BINARY_DIR}/bin;PYTHONDONTWRITEBYTECODE=1")
endforeach()
