#pragma once
// Registers the built-in in-process tasks: xor, pole_single,
// pole_double_markov, pole_double_nonmarkov.

#include "evorof/wrapper/environment.h"

namespace evorof {

void RegisterBuiltinTasks(EnvironmentRegistry& registry);

}  // namespace evorof
