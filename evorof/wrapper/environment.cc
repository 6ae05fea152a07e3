#include "evorof/wrapper/environment.h"

#include <algorithm>

#include "evorof/common/error.h"
#include "evorof/tasks/builtin_tasks.h"

namespace evorof {

ChampionReport Environment::ChampionTest(Evolvable& /*controller*/, std::uint64_t /*seed*/) {
  return ChampionReport{true, nlohmann::json::object()};
}

EnvironmentRegistry::EnvironmentRegistry() { RegisterBuiltinTasks(*this); }

EnvironmentRegistry& EnvironmentRegistry::Instance() {
  static EnvironmentRegistry registry;
  return registry;
}

void EnvironmentRegistry::Register(const std::string& type, EnvironmentMaker maker) {
  for (auto& [name, existing] : entries_) {
    if (name == type) {
      existing = std::move(maker);
      return;
    }
  }
  entries_.emplace_back(type, std::move(maker));
}

bool EnvironmentRegistry::Has(const std::string& type) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& entry) { return entry.first == type; });
}

std::vector<std::string> EnvironmentRegistry::Types() const {
  std::vector<std::string> types;
  for (const auto& entry : entries_) types.push_back(entry.first);
  std::sort(types.begin(), types.end());
  return types;
}

std::unique_ptr<Environment> EnvironmentRegistry::Make(const std::string& type,
                                                       ConfigSection& config) const {
  for (const auto& [name, maker] : entries_) {
    if (name == type) return maker(config);
  }
  std::string list = "external";
  for (const std::string& t : Types()) list += ", " + t;
  throw Error(SourceLocation{config.file(), 0, config.path() + ".type"},
              "unknown environment '" + type + "'; known: " + list);
}

}  // namespace evorof
