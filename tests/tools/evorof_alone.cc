// A program that uses evorof alone (linked with evorof::evorof and nothing
// else): makes an ann controller through the ControllerFactory, steps it,
// round-trips its genome through the text format and steps the copy.
// Prints the two outputs; exits 0 when they agree.

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "evorof/common/config_section.h"
#include "evorof/common/error.h"
#include "evorof/common/rng.h"
#include "evorof/control/evolvable.h"

int main() {
  try {
    evorof::ControllerFactory& factory = evorof::ControllerFactory::Instance();
    evorof::ConfigSection config(nullptr, "evorof_alone", "controller", nullptr);
    std::unique_ptr<evorof::Evolvable> controller = factory.Make("ann", config, {2, 1});
    config.Finish();
    evorof::Rng rng(evorof::DeriveSeed(7, "evorof_alone"));
    controller->Initialize(rng);
    controller->Mutate(rng, true);

    const std::vector<double> inputs = {0.5, -0.25};
    std::vector<double> out(1), copy_out(1);
    controller->MakeBrain()->Step(0.0, inputs, out);

    std::unique_ptr<evorof::Evolvable> copy =
        factory.Load(controller->Serialize(), "evorof_alone genome");
    copy->MakeBrain()->Step(0.0, inputs, copy_out);

    std::printf("%s genes=%zu out=%.17g copy=%.17g\n", controller->type().c_str(),
                controller->size(), out[0], copy_out[0]);
    return std::isfinite(out[0]) && out[0] == copy_out[0] ? 0 : 1;
  } catch (const evorof::Error& e) {
    std::fprintf(stderr, "evorof_alone: %s\n", e.what());
    return evorof::kExitBadInput;
  }
}
