# the Python module evorof (cmake/Python.cmake, docs/python.md): the framework's commands with
# the experiments' environments registered, as build/bin/evorof has them
python_module(evorof SOURCES evorof_module.cc LIBS evorof_commands experiments)
