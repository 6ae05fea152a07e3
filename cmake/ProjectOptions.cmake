# warnings for project code; dependencies come in as system headers
add_library(project_warnings INTERFACE)
target_compile_options(project_warnings INTERFACE -Wall -Wextra -Werror)

include(GNUInstallDirs)

# includes from the repository root ("robot3d/sim/state.h") and the generated headers
add_library(project_includes INTERFACE)
# (installed: the prefix's include/, cmake/Install.cmake)
target_include_directories(project_includes INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
