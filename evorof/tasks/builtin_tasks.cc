#include "evorof/tasks/builtin_tasks.h"

#include "evorof/tasks/pole_tasks.h"
#include "evorof/tasks/xor_task.h"

namespace evorof {

void RegisterBuiltinTasks(EnvironmentRegistry& registry) {
  registry.Register("xor", [](ConfigSection& c, const EnvironmentContext&) { return std::make_unique<XorTask>(c); });
  registry.Register("pole_single",
                    [](ConfigSection& c, const EnvironmentContext&) { return std::make_unique<PoleSingleTask>(c); });
  registry.Register("pole_double_markov",
                    [](ConfigSection& c, const EnvironmentContext&) { return std::make_unique<PoleDoubleTask>(c, true); });
  registry.Register("pole_double_nonmarkov",
                    [](ConfigSection& c, const EnvironmentContext&) { return std::make_unique<PoleDoubleTask>(c, false); });
}

}  // namespace evorof
