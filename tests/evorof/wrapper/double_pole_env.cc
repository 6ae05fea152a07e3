// An external environment (docs/external-protocol.md): Markovian double pole balancing with
// two actions. The physics are evorof's DoublePole (NEAT 1.2: cart 1 kg, poles 0.1 / 0.01 kg
// with half-lengths 0.5 / 0.05 m, RK4 with h = 0.01 s, two steps per decision, start
// theta1 = 0.07 rad, failure at |x| > 2.4 m or |theta_i| > 0.628329 rad). Observations
// x/4.8, x'/2, theta1/0.52, theta1'/2, theta2/0.52, theta2'/2; the force is
// 10 * (a0 - a1) N; the episode ends at failure or after --max-steps balanced steps
// (default 10,000, the success) and reports the steps balanced as its fitness.
// A non-finite action ends the episode as a failure.
//
//   double_pole_env [--max-steps N]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>

#include "evorof/tasks/pole_physics.h"

namespace {

void Observe(const evorof::DoublePole& pole) {
  const auto& s = pole.state;
  std::printf("obs %.17g %.17g %.17g %.17g %.17g %.17g\n", s[0] / 4.8, s[1] / 2.0, s[2] / 0.52,
              s[3] / 2.0, s[4] / 0.52, s[5] / 2.0);
  std::fflush(stdout);
}

void Done(long steps) {
  std::printf("done %ld\n", steps);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  long max_steps = 10000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--max-steps") == 0 && i + 1 < argc) {
      max_steps = std::strtol(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr, "double_pole_env: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  if (max_steps < 1) {
    std::fprintf(stderr, "double_pole_env: --max-steps must be at least 1\n");
    return 2;
  }

  std::printf("env 6 2\n");
  std::fflush(stdout);
  evorof::DoublePole pole;
  long steps = 0;
  bool running = false;
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    std::string word;
    if (!(in >> word)) continue;
    if (word == "quit") break;
    if (word == "reset") {
      pole.StandardStart();
      steps = 0;
      running = true;
      Observe(pole);
    } else if (word == "act" && running) {
      double a0 = 0.0, a1 = 0.0;
      if (!(in >> a0 >> a1)) {
        std::fprintf(stderr, "double_pole_env: expected two actions: '%s'\n", line.c_str());
        return 2;
      }
      const double force = 10.0 * (a0 - a1);
      if (!std::isfinite(force)) {
        running = false;
        Done(steps);
        continue;
      }
      pole.Rk4Step(force);
      pole.Rk4Step(force);
      if (pole.Failed()) {
        running = false;
        Done(steps);
        continue;
      }
      ++steps;
      if (steps >= max_steps) {
        running = false;
        Done(steps);
      } else {
        Observe(pole);
      }
    } else {
      std::fprintf(stderr, "double_pole_env: unexpected line '%s'\n", line.c_str());
      return 2;
    }
  }
  return 0;
}
