#pragma once
// The open-loop gait of `robot3d run --controller sine`: one sine per joint,
// target(t) = A·sin(2πf·t + φ) + θ0. By default the travelling sine (the k-th actuated
// joint in depth-first order at phase −k·lag, every one of the same A and f); a sine file
// sets any joint's four numbers (docs/robot3d.md, "Sine files").

#include <optional>
#include <string>
#include <vector>

namespace robot3d {

struct Model;

/// One joint's oscillation.
struct JointSine {
  double amplitude_rad = 0.0;
  double frequency_hz = 0.0;
  double phase_rad = 0.0;
  double offset_rad = 0.0;
  double Target(double t) const;
};

/// The sine of every joint of a model (none: the joint is not driven).
struct SineGait {
  std::vector<std::optional<JointSine>> joints;  ///< per Model::joints

  /// The travelling sine: the k-th actuated joint at A·sin(2πf·t − k·lag).
  static SineGait Travelling(const Model& model, double amplitude_rad, double frequency_hz,
                             double lag_rad);
};

/// The joints a sine file names, each with its sine, on top of `gait`: a CSV whose first line
/// is `joint,amplitude_rad,frequency_hz,phase_rad,offset_rad`, then one row per joint by
/// name ('#' starts a comment; blank lines are skipped). Throws robot3d::Error naming the
/// file, the line and the column (an unknown or repeated joint, a number that is not finite
/// or out of range, a row of another width).
void ReadSineFile(const std::string& path, const Model& model, SineGait& gait);
/// Same from text; `file` names it in messages.
void ParseSineFile(const std::string& text, const std::string& file, const Model& model,
                   SineGait& gait);

}  // namespace robot3d
