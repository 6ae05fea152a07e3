#pragma once
// A controller given by a function of its inputs, for tests of environments: it
// records the first inputs it saw and counts brains, resets and steps.

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "evorof/control/evolvable.h"
#include "tests/common/forwarding_brain.h"

namespace evorof::testing {

// a controller given by a function of its inputs; it records what it saw
class FunctionController : public Evolvable {
 public:
  using Function = std::function<void(std::span<const double>, std::span<double>)>;
  FunctionController(ControllerShape shape, Function f) : shape_(shape), f_(std::move(f)) {}
  std::string type() const override { return "function"; }
  void Initialize(Rng&) override {}
  void Mutate(Rng&, bool) override {}
  std::unique_ptr<Evolvable> Crossover(const Evolvable&, Rng&) const override { return Clone(); }
  std::unique_ptr<Evolvable> Clone() const override {
    return std::make_unique<FunctionController>(shape_, f_);
  }
  std::unique_ptr<Brain> MakeBrain() const override {
    ++made;
    return std::make_unique<ForwardingBrain<FunctionController>>(*this);
  }
  void OnReset() const { ++resets; }
  void OnStep(double dt_s, std::span<const double> in, std::span<double> out) const {
    if (seen.size() < 3) seen.emplace_back(in.begin(), in.end());
    ++steps;
    last_dt_s = dt_s;
    f_(in, out);
  }
  std::string Serialize() const override { return ""; }
  std::size_t size() const override { return 1; }
  ControllerShape shape() const override { return shape_; }
  mutable std::vector<std::vector<double>> seen;
  mutable int resets = 0;
  mutable int made = 0;  ///< brains made: one fresh start each
  mutable long steps = 0;
  mutable double last_dt_s = -1.0;

 private:
  ControllerShape shape_;
  Function f_;
};

}  // namespace evorof::testing
