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
  void Reset() override { ++resets; }
  void Step(std::span<const double>, std::span<double> outputs) override {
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
  int resets = 0;

 private:
  std::vector<double> genes_;
  double sigma_;
};

/// Fitness -sum (x_i - 0.5)^2 of the controller's outputs: 0 at the optimum.
class SphereEnvironment : public Environment {
 public:
  explicit SphereEnvironment(int n) : n_(n) {}
  std::string type() const override { return "sphere"; }
  ControllerShape shape() const override { return {0, n_}; }
  EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) override {
    controller.Reset();
    std::vector<double> out(static_cast<std::size_t>(n_), 0.0);
    controller.Step({}, out);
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

}  // namespace evorof::testing
