#pragma once
// The `ann` controller: a CGE genome evaluated as a rate network
// (second-generation neurons), from a perceptron to a fully recurrent net.

#include <memory>
#include <string>

#include "evorof/control/cge_controller.h"
#include "evorof/genome/text_format.h"
#include "evorof/network/rate_network.h"

namespace evorof {

class AnnController : public CgeController {
 public:
  /// Reads the ann keys of [controller] (docs/controllers.md).
  AnnController(ConfigSection& config, const ControllerShape& shape);
  /// A controller with the given settings and a minimal zero-weight genome.
  AnnController(const CgeOptions& options, const ControllerShape& shape, Activation hidden,
                Activation output);
  /// Restores a controller from its genome text (mutation settings take their defaults).
  static std::unique_ptr<AnnController> Load(const std::string& text, const std::string& source);

  std::string type() const override { return "ann"; }
  std::unique_ptr<Evolvable> Clone() const override;
  /// A brain running a copy of the compiled rate network.
  std::unique_ptr<Brain> MakeBrain() const override;
  std::string Serialize() const override;

  const RateNetwork& network() const { return network_; }
  Activation hidden_activation() const { return hidden_; }
  Activation output_activation() const { return output_; }

 protected:
  void Rebuild(bool structure) override;

 private:
  Activation hidden_;
  Activation output_;
  RateNetwork network_;
};

}  // namespace evorof
