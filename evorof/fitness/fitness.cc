#include "evorof/fitness/fitness.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "evorof/common/error.h"

namespace evorof {
namespace {

const std::map<std::string, FitnessFunction>& Registry() {
  static const std::map<std::string, FitnessFunction> registry = {
      {"xor_neat", XorNeatFitness},
      // 4 minus the sum of squared errors: 4 for a perfect answer
      {"sum_squared_error",
       [](const EpisodeRecord& r) {
         double sum = 0.0;
         for (double e : r.errors) sum += e * e;
         return static_cast<double>(r.errors.size()) - sum;
       }},
      {"balance_steps", [](const EpisodeRecord& r) { return static_cast<double>(r.steps); }},
      {"balance_fraction",
       [](const EpisodeRecord& r) {
         return r.max_steps > 0 ? static_cast<double>(r.steps) / static_cast<double>(r.max_steps)
                                : 0.0;
       }},
      {"gruau_damping", GruauDampingFitness},
      {"reported", [](const EpisodeRecord& r) { return r.reported; }},
  };
  return registry;
}

}  // namespace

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

FitnessFunction FitnessByName(const std::string& name) {
  const auto& registry = Registry();
  auto it = registry.find(name);
  if (it == registry.end()) {
    std::string list;
    for (const auto& [n, f] : registry) list += (list.empty() ? "" : ", ") + n;
    throw Error(SourceLocation{"", 0, "fitness function '" + name + "'"},
                "unknown; known: " + list);
  }
  return it->second;
}

std::vector<std::string> FitnessNames() {
  std::vector<std::string> names;
  for (const auto& [n, f] : Registry()) names.push_back(n);
  return names;
}

}  // namespace evorof
