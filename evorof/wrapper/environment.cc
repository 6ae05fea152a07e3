#include "evorof/wrapper/environment.h"

#include <stdexcept>

#include <algorithm>
#include <limits>

#include "evorof/common/error.h"
#include "evorof/tasks/builtin_tasks.h"

namespace evorof {

double EpisodeRecord::metric(const std::string& name) const {
  for (const Metric& m : metrics)
    if (m.name == name) return m.value;
  return std::numeric_limits<double>::quiet_NaN();
}

ChampionReport Environment::ChampionTest(Evolvable& /*controller*/, std::uint64_t /*seed*/) {
  return ChampionReport{true, nlohmann::json::object()};
}

double Environment::Validate(Evolvable& /*controller*/, std::uint64_t /*seed*/) {
  throw std::logic_error("Environment::Validate: the environment '" + type() +
                         "' has no validation");
}

void Environment::CheckController(const Evolvable& /*prototype*/,
                                  const SourceLocation& /*where*/) const {}

void Environment::BeginRun(const std::string& /*run_directory*/) {}

void Environment::EpisodeFinished(std::int64_t /*generation*/, const EpisodeRecords& /*records*/) {}

nlohmann::json Environment::FinishRun(std::span<Evolvable* const> /*best*/,
                                      const std::string& /*run_directory*/) {
  return nlohmann::json::object();
}

void Environment::BestChanged(std::span<Evolvable* const> /*best*/,
                              const std::string& /*run_directory*/) {}

void Environment::ResumeRun(const std::string& run_directory, const nlohmann::json& /*state*/) {
  BeginRun(run_directory);
}

EpisodeRecords SingleAgentEnvironment::RunEpisode(std::span<Evolvable* const> controllers,
                                                  std::uint64_t seed) {
  if (controllers.size() != 1)
    throw Error(type() + ": an episode of one agent got " + std::to_string(controllers.size()) +
                " controllers");
  if (!controllers[0]) {
    EpisodeRecord absent;
    absent.took_part = false;
    return {absent};
  }
  return {RunEpisode(*controllers[0], seed)};
}

EnvironmentRegistry::EnvironmentRegistry() : Registry("environment") {
  RegisterBuiltinTasks(*this);
}

EnvironmentRegistry& EnvironmentRegistry::Instance() {
  static EnvironmentRegistry registry;
  return registry;
}

std::unique_ptr<Environment> EnvironmentRegistry::Make(const std::string& type,
                                                       ConfigSection& config,
                                                       const EnvironmentContext& context) const {
  return Get(type, config.Location("type"), {"external"})(config, context);
}

}  // namespace evorof
