#include "evorof/network/activation.h"

namespace evorof {

const char* ActivationName(ActivationKind kind) {
  switch (kind) {
    case ActivationKind::kSigmoid:
      return "sigmoid";
    case ActivationKind::kTanh:
      return "tanh";
    case ActivationKind::kLinear:
      return "linear";
    case ActivationKind::kStep:
      return "step";
  }
  return "?";
}

bool ParseActivation(std::string_view name, ActivationKind& kind) {
  for (ActivationKind k : {ActivationKind::kSigmoid, ActivationKind::kTanh, ActivationKind::kLinear,
                           ActivationKind::kStep}) {
    if (name == ActivationName(k)) {
      kind = k;
      return true;
    }
  }
  return false;
}

}  // namespace evorof
