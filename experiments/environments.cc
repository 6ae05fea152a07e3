#include "experiments/environments.h"

#include <mutex>

#include "experiments/collision_avoidance/collision_avoidance_environment.h"
#include "experiments/coordinated_pair/coordinated_pair_environment.h"
#include "experiments/locomotion/organism_environment.h"
#include "experiments/target_zone/target_zone_environment.h"

namespace evorof {

void RegisterExperimentEnvironments() {
  static std::once_flag once;
  std::call_once(once, [] {
    EnvironmentRegistry& registry = EnvironmentRegistry::Instance();
    locomotion::RegisterOrganismEnvironment(registry);
    target_zone::RegisterTargetZoneEnvironment(registry);
    collision_avoidance::RegisterCollisionAvoidanceEnvironment(registry);
    coordinated_pair::RegisterCoordinatedPairEnvironment(registry);
  });
}

}  // namespace evorof
