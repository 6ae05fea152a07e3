# the Python module robot3d (cmake/Python.cmake, docs/python.md)
python_module(robot3d SOURCES robot3d_module.cc LIBS robot3d_commands)
