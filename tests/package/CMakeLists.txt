# the installed package: cmake --install, find_package(EvoRoF) from a consumer project, pkg-config
add_test(NAME package_consumer COMMAND ${PROJECT_SOURCE_DIR}/tests/package/package_test.sh
                                       ${PROJECT_BINARY_DIR})
set_tests_properties(package_consumer PROPERTIES LABELS integration TIMEOUT 300
                                                 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
