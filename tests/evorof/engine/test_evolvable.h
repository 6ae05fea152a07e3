#pragma once
// Test-only controllers and environments for the engine tests: a real-valued
// vector (its outputs are its genes) and the sphere function on it.

#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "evorof/control/evolvable.h"
#include "evorof/wrapper/environment.h"
#include "tests/common/forwarding_brain.h"

namespace evorof::testing {

/// A vector of `n` reals in [-1, 1]: Step() writes the genes to the outputs.
/// Every Mutate() call is recorded (structural or not).
class VectorEvolvable : public Evolvable {
 public:
  explicit VectorEvolvable(int n, double sigma = 0.1)
      : genes_(static_cast<std::size_t>(n), 0.0), sigma_(sigma) {}

  /// A vector with the given genes (as restored from Serialize()).
  explicit VectorEvolvable(std::vector<double> genes, double sigma = 0.1)
      : genes_(std::move(genes)), sigma_(sigma) {}

  std::string type() const override { return "vector"; }
  void Initialize(Rng& rng) override {
    for (double& g : genes_) g = rng.Uniform(-1.0, 1.0);
  }
  void Mutate(Rng& rng, bool structural) override {
    mutations.push_back(structural);
    for (double& g : genes_) g += rng.Normal(0.0, sigma_);
  }
  std::unique_ptr<Evolvable> Crossover(const Evolvable& other, Rng& rng) const override {
    auto child = std::make_unique<VectorEvolvable>(*this);
    const auto& o = dynamic_cast<const VectorEvolvable&>(other);
    for (std::size_t i = 0; i < genes_.size(); ++i)
      if (rng.Bernoulli(0.5)) child->genes_[i] = o.genes_[i];
    child->crossed = true;
    return child;
  }
  std::unique_ptr<Evolvable> Clone() const override {
    return std::make_unique<VectorEvolvable>(*this);
  }
  std::vector<double> Parameters() const override { return genes_; }
  void SetParameters(const std::vector<double>& values) override { genes_ = values; }
  std::unique_ptr<Brain> MakeBrain() const override {
    ++made;
    return std::make_unique<ForwardingBrain<VectorEvolvable>>(*this);
  }
  void OnReset() const { ++resets; }
  void OnStep(double, std::span<const double>, std::span<double> outputs) const {
    for (std::size_t i = 0; i < outputs.size() && i < genes_.size(); ++i) outputs[i] = genes_[i];
  }
  std::string Serialize() const override {
    std::ostringstream out;
    out.precision(17);
    out << "vector";
    for (double g : genes_) out << ' ' << g;
    out << '\n';
    return out.str();
  }
  std::size_t size() const override { return genes_.size(); }
  ControllerShape shape() const override { return {0, static_cast<int>(genes_.size())}; }

  const std::vector<double>& genes() const { return genes_; }
  std::vector<bool> mutations;
  bool crossed = false;
  mutable int resets = 0;
  mutable int made = 0;  ///< brains made

 private:
  std::vector<double> genes_;
  double sigma_;
};

/// Restores a VectorEvolvable from its Serialize() text.
inline std::unique_ptr<Evolvable> LoadVector(const std::string& text, const std::string&) {
  std::istringstream in(text);
  std::string word;
  in >> word;
  std::vector<double> genes;
  std::string number;
  while (in >> number) genes.push_back(std::strtod(number.c_str(), nullptr));
  return std::make_unique<VectorEvolvable>(std::move(genes));
}

/// Fitness -sum (x_i - 0.5)^2 of the controller's outputs: 0 at the optimum.
class SphereEnvironment : public SingleAgentEnvironment {
 public:
  explicit SphereEnvironment(int n) : n_(n) {}
  std::string type() const override { return "sphere"; }
  ControllerShape shape() const override { return {0, n_}; }
  EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) override {
    std::vector<double> out(static_cast<std::size_t>(n_), 0.0);
    controller.MakeBrain()->Step(0.0, {}, out);
    EpisodeRecord record;
    for (double x : out) record.reported -= (x - 0.5) * (x - 0.5);
    record.steps = 1;
    seeds.push_back(seed);
    return record;
  }
  std::string default_fitness() const override { return "reported"; }
  std::vector<std::uint64_t> seeds;

 private:
  int n_;
};

/// Two agents with 2-vector controllers: agent a's objective is
/// -(x_a0 - 0.5)^2 - (x_a1 - x_b0)^2 (its second gene should copy the other's
/// first); metrics "own" (its first output) and "other" (the other's). With
/// `decline_after` >= 0 the second agent takes no part from that episode on.
class PairEnvironment : public Environment {
 public:
  explicit PairEnvironment(int decline_after = -1) : decline_after_(decline_after) {}
  std::string type() const override { return "pair"; }
  ControllerShape shape() const override { return {0, 2}; }
  int agents() const override { return 2; }
  std::vector<std::string> metric_names() const override { return {"own", "other"}; }
  bool carries_state() const override { return decline_after_ >= 0; }
  EpisodeRecords RunEpisode(std::span<Evolvable* const> controllers, std::uint64_t) override {
    double out[2][2] = {{0, 0}, {0, 0}};
    for (int a = 0; a < 2; ++a) {
      if (!controllers[static_cast<std::size_t>(a)]) continue;
      controllers[static_cast<std::size_t>(a)]->MakeBrain()->Step(0.0, {}, out[a]);
    }
    EpisodeRecords records(2);
    for (int a = 0; a < 2; ++a) {
      const int b = 1 - a;
      EpisodeRecord& r = records[static_cast<std::size_t>(a)];
      r.took_part = controllers[static_cast<std::size_t>(a)] != nullptr &&
                    !(a == 1 && decline_after_ >= 0 && episodes_ >= decline_after_);
      r.reported = -(out[a][0] - 0.5) * (out[a][0] - 0.5) -
                   (out[a][1] - out[b][0]) * (out[a][1] - out[b][0]);
      r.metrics = {{"own", out[a][0]}, {"other", out[b][0]}};
    }
    ++episodes_;
    return records;
  }
  std::string default_fitness() const override { return "reported"; }
  void EpisodeFinished(std::int64_t generation, const EpisodeRecords& records) override {
    finished.push_back({generation, static_cast<int>(records.size())});
  }
  nlohmann::json FinishRun(std::span<Evolvable* const> best, const std::string&) override {
    best_seen = static_cast<int>(best.size());
    return {{"pair_best_count", best_seen}};
  }
  std::vector<std::pair<std::int64_t, int>> finished;  ///< (generation, records) per episode
  int best_seen = -1;

 private:
  int decline_after_;
  int episodes_ = 0;
};

}  // namespace evorof::testing
