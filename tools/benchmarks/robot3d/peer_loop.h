#pragma once
// What the simulator benchmarks share: their settings and command line, the thread CPU clock,
// and robot3d's own stepping loop (the travelling sine on every actuated joint, as `robot3d
// bench` runs it), so that each peer is timed against the same loop.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "robot3d/actuation/servo.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"

namespace robot3d::bench {

struct Settings {
  double duration = 20.0;
  double dt = 0.005;
  int repeat = 5;
  int iterations = 10;
  double min_ratio = 0.0;
  double amplitude = 0.6, frequency = 0.5, phase_lag = std::numbers::pi / 2;
};

struct Result {
  double steps_per_second = 0;
  double displacement_x = 0;
};

/// CPU time of this thread (s): what one core spends, whatever else runs on the machine.
inline double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// --duration S --dt S --repeat N --iterations N --min-ratio R, the rest URDF files
/// (`defaults` when none). Exit 2 on a flag without its value.
inline std::vector<std::string> ParseArguments(int argc, char** argv, Settings& s,
                                               std::vector<std::string> defaults) {
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> double {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::atof(argv[++i]);
    };
    if (a == "--duration")
      s.duration = value();
    else if (a == "--dt")
      s.dt = value();
    else if (a == "--repeat")
      s.repeat = static_cast<int>(value());
    else if (a == "--iterations")
      s.iterations = static_cast<int>(value());
    else if (a == "--min-ratio")
      s.min_ratio = value();
    else
      files.push_back(a);
  }
  if (!(s.duration > 0 && s.dt > 0 && s.repeat >= 1 && s.iterations >= 1)) {
    std::fprintf(stderr, "--duration, --dt must be > 0, --repeat, --iterations >= 1\n");
    std::exit(2);
  }
  return files.empty() ? defaults : files;
}

inline long StepCount(const Settings& s) { return std::lround(s.duration / s.dt); }

/// robot3d's loop: State and Step with the travelling sine, as `robot3d bench` runs it.
inline Result RunRobot3d(const Model& model, const Settings& s) {
  SimOptions options;
  options.physics.ode.iterations = s.iterations;
  State state(model, options);
  std::vector<int> actuated;
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    if (model.joints[j].actuated()) actuated.push_back(static_cast<int>(j));
  }
  const long steps = StepCount(s);
  const double x0 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x();
  const double start = ThreadSeconds();
  for (long k = 0; k < steps; ++k) {
    const double t = state.time();
    for (std::size_t a = 0; a < actuated.size(); ++a) {
      state.actuators().SetJointTarget(
          robot3d::RobotId{0}, robot3d::JointId{actuated[a]},
          TravellingSine(static_cast<int>(a), t, s.amplitude, s.frequency, s.phase_lag));
    }
    state.Step(s.dt);
  }
  const double seconds = ThreadSeconds() - start;
  if (state.diverged()) std::fprintf(stderr, "robot3d diverged: %s\n", state.divergence().c_str());
  return {static_cast<double>(steps) / seconds,
          state.kinematics().CenterOfMass(robot3d::RobotId{0}).x() - x0};
}

/// The fastest of `s.repeat` alternating runs of robot3d's loop and a peer's on `model`.
template <class Peer>
std::pair<Result, Result> BestOfAlternating(const Model& model, const Settings& s, Peer&& peer) {
  Result best_r3d, best_peer;
  for (int r = 0; r < s.repeat; ++r) {
    const Result a = RunRobot3d(model, s);
    const Result b = peer();
    if (a.steps_per_second > best_r3d.steps_per_second) best_r3d = a;
    if (b.steps_per_second > best_peer.steps_per_second) best_peer = b;
  }
  return {best_r3d, best_peer};
}

}  // namespace robot3d::bench
