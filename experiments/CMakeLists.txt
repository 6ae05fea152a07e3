# experiments: the tasks that bind evorof controllers to robot3d organisms.
# Experiment files (*.toml) sit beside the C++ sources.
