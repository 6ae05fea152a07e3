#include "evorof/fitness/fitness.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

FitnessRegistry::FitnessRegistry() : Registry("fitness function") {
  Register("xor_neat", XorNeatFitness);
  // 4 minus the sum of squared errors: 4 for a perfect answer
  Register("sum_squared_error", [](const EpisodeRecord& r) {
    double sum = 0.0;
    for (double e : r.errors) sum += e * e;
    return static_cast<double>(r.errors.size()) - sum;
  });
  Register("balance_steps", [](const EpisodeRecord& r) { return static_cast<double>(r.steps); });
  Register("balance_fraction", [](const EpisodeRecord& r) {
    return r.max_steps > 0 ? static_cast<double>(r.steps) / static_cast<double>(r.max_steps) : 0.0;
  });
  Register("gruau_damping", GruauDampingFitness);
  Register("reported", [](const EpisodeRecord& r) { return r.reported; });
}

FitnessRegistry& FitnessRegistry::Instance() {
  static FitnessRegistry registry;
  return registry;
}

FitnessFunction FitnessRegistry::Function(const std::string& name,
                                          const SourceLocation& where) const {
  if (const FitnessFunction* function = Find(name)) return *function;
  const std::string prefix = "metric:";
  if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size()) {
    const std::string metric = name.substr(prefix.size());
    return [metric](const EpisodeRecord& r) {
      const double v = r.metric(metric);
      return std::isnan(v) ? -std::numeric_limits<double>::infinity() : v;
    };
  }
  throw UnknownError(name, where, {"metric:NAME"});
}

FitnessFunction FitnessByName(const std::string& name, const SourceLocation& where) {
  return FitnessRegistry::Instance().Function(name, where);
}

}  // namespace evorof
