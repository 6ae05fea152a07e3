#pragma once
// Activation functions of rate (second-generation) neurons.

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace evorof {

/// The transfer function of a rate neuron, applied to steepness * net input.
enum class ActivationKind : std::uint8_t {
  kSigmoid,  ///< 1 / (1 + exp(-s x)), in (0, 1)
  kTanh,     ///< tanh(s x), in (-1, 1)
  kLinear,   ///< s x
  kStep,     ///< 1 when x > 0, else 0
};

/// An activation function and its steepness s.
struct Activation {
  ActivationKind kind = ActivationKind::kSigmoid;
  double steepness = 4.924273;  ///< NEAT's steepened sigmoid

  double operator()(double x) const {
    switch (kind) {
      case ActivationKind::kSigmoid:
        return 1.0 / (1.0 + std::exp(-steepness * x));
      case ActivationKind::kTanh:
        return std::tanh(steepness * x);
      case ActivationKind::kLinear:
        return steepness * x;
      case ActivationKind::kStep:
        return x > 0.0 ? 1.0 : 0.0;
    }
    return 0.0;
  }
};

/// "sigmoid", "tanh", "linear", "step".
const char* ActivationName(ActivationKind kind);
/// The kind named `name`; false when the name is unknown.
bool ParseActivation(std::string_view name, ActivationKind& kind);

}  // namespace evorof
