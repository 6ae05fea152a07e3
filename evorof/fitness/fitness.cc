#include "evorof/fitness/fitness.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "evorof/common/error.h"

namespace evorof {
double XorNeatFitness(const EpisodeRecord& record) {
  double sum = 0.0;
  for (double e : record.errors) sum += std::abs(e);
  const double margin = static_cast<double>(record.errors.size()) - sum;
  return margin * margin;
}

double GruauDampingFitness(const EpisodeRecord& record) {
  const double t = static_cast<double>(record.steps);
  const double f1 = 0.1 * t / 1000.0;
  if (record.steps <= 100) return f1;
  // a perfectly still system would divide by zero: cap the damping term
  const double damping = std::max(record.damping_sum, 1e-9);
  return f1 + 0.9 * 0.75 / damping;
}

FitnessRegistry::FitnessRegistry() {
  Register("xor_neat", XorNeatFitness);
  // 4 minus the sum of squared errors: 4 for a perfect answer
  Register("sum_squared_error", [](const EpisodeRecord& r) {
    double sum = 0.0;
    for (double e : r.errors) sum += e * e;
    return static_cast<double>(r.errors.size()) - sum;
  });
  Register("balance_steps", [](const EpisodeRecord& r) { return static_cast<double>(r.steps); });
  Register("balance_fraction", [](const EpisodeRecord& r) {
    return r.max_steps > 0 ? static_cast<double>(r.steps) / static_cast<double>(r.max_steps)
                           : 0.0;
  });
  Register("gruau_damping", GruauDampingFitness);
  Register("reported", [](const EpisodeRecord& r) { return r.reported; });
}

FitnessRegistry& FitnessRegistry::Instance() {
  static FitnessRegistry registry;
  return registry;
}

void FitnessRegistry::Register(const std::string& name, FitnessFunction function) {
  for (auto& [n, f] : entries_) {
    if (n == name) {
      f = std::move(function);
      return;
    }
  }
  entries_.emplace_back(name, std::move(function));
}

bool FitnessRegistry::Has(const std::string& name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& entry) { return entry.first == name; });
}

std::vector<std::string> FitnessRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& entry : entries_) names.push_back(entry.first);
  std::sort(names.begin(), names.end());
  return names;
}

FitnessFunction FitnessRegistry::Get(const std::string& name) const {
  for (const auto& [n, f] : entries_)
    if (n == name) return f;
  const std::string prefix = "metric:";
  if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size()) {
    const std::string metric = name.substr(prefix.size());
    return [metric](const EpisodeRecord& r) {
      const double v = r.metric(metric);
      return std::isnan(v) ? -std::numeric_limits<double>::infinity() : v;
    };
  }
  std::string list;
  for (const std::string& n : Names()) list += (list.empty() ? "" : ", ") + n;
  throw Error(SourceLocation{"", 0, "fitness function '" + name + "'"},
              "unknown; known: " + list + ", metric:NAME");
}

FitnessFunction FitnessByName(const std::string& name) {
  return FitnessRegistry::Instance().Get(name);
}

std::vector<std::string> FitnessNames() { return FitnessRegistry::Instance().Names(); }

}  // namespace evorof
