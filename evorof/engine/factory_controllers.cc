#include "evorof/engine/experiment.h"

namespace evorof {

ControllerMakeFunction FactoryControllers() {
  return [](const std::string& type, ConfigSection& config, const ControllerShape& shape) {
    return ControllerFactory::Instance().Make(type, config, shape);
  };
}

ControllerLoadFunction FactoryLoader() {
  return [](const std::string& text, const std::string& source) {
    return ControllerFactory::Instance().Load(text, source);
  };
}

}  // namespace evorof
