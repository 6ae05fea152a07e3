#include "evorof/engine/experiment.h"

namespace evorof {

ControllerMakeFunction FactoryControllers() {
  return [](const std::string& type, ConfigSection& config, const ControllerShape& shape) {
    return ControllerFactory::Instance().Make(type, config, shape);
  };
}

}  // namespace evorof
