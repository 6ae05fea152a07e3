#pragma once
// The experiments' in-process environments (docs/configuration.md, [environment] type):
// `organism`, `target_zone`, `collision_avoidance` and `coordinated_pair`, registered
// together by build/bin/evorof and by whatever else reads experiment files as it does.

#include "evorof/wrapper/environment.h"

namespace evorof {

/// Registers every environment of experiments/ in EnvironmentRegistry::Instance(), once:
/// a later call does nothing (a name registered twice would throw).
void RegisterExperimentEnvironments();

}  // namespace evorof
