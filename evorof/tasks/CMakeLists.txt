target_sources(evorof PRIVATE builtin_tasks.cc pole_physics.cc pole_tasks.cc xor_task.cc)
