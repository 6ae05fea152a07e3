#pragma once
// Test-only: a brain that forwards Reset and Step to the test controller that
// made it, so a test controller keeps its simple Step and counts its calls.

#include <span>

#include "evorof/control/brain.h"

namespace evorof::testing {

/// Owner provides OnReset() and OnStep(dt_s, inputs, outputs) const (its
/// counters mutable) and shape().
template <class Owner>
class ForwardingBrain : public Brain {
 public:
  explicit ForwardingBrain(const Owner& owner) : owner_(owner) {}
  void Reset() override { owner_.OnReset(); }
  void Step(double dt_s, std::span<const double> inputs, std::span<double> outputs) override {
    owner_.OnStep(dt_s, inputs, outputs);
  }
  ControllerShape shape() const override { return owner_.shape(); }

 private:
  const Owner& owner_;
};

}  // namespace evorof::testing
