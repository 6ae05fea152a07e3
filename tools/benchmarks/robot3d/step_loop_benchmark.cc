// The C++ side of the Python stepping benchmark (tools/benchmark_python, docs/performance.md):
// a world of one organism, every hinge servoed to a fixed bent pose, stepped `--steps` times by
// State::Step in a C++ loop; prints the thread CPU seconds of each of `--repeat` loops as JSON.
//   robot3d_step_loop_benchmark URDF [--steps N] [--repeat R] [--dt S]

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "robot3d/sim/state.h"
#include "tools/benchmarks/robot3d/peer_loop.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: robot3d_step_loop_benchmark URDF [--steps N] [--repeat R] [--dt S]\n");
    return 2;
  }
  const std::string urdf = argv[1];
  long steps = 1000;
  int repeat = 5;
  double dt = 0.005;
  for (int k = 2; k + 1 < argc; k += 2) {
    const std::string flag = argv[k];
    if (flag == "--steps")
      steps = std::atol(argv[k + 1]);
    else if (flag == "--repeat")
      repeat = std::atoi(argv[k + 1]);
    else if (flag == "--dt")
      dt = std::atof(argv[k + 1]);
    else {
      std::fprintf(stderr, "robot3d_step_loop_benchmark: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  try {
    const robot3d::Model model = robot3d::LoadModel(urdf);
    robot3d::State state(model);
    // the pose tools/benchmark_python gives: hinge j at 0.3 (-1)^j rad
    for (int j = 0; j < static_cast<int>(model.joints.size()); ++j)
      state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{j},
                                       j % 2 == 0 ? 0.3 : -0.3);
    std::printf("{\"steps\": %ld, \"seconds\": [", steps);
    for (int r = 0; r < repeat; ++r) {
      const double begin = robot3d::bench::ThreadSeconds();
      for (long k = 0; k < steps; ++k) state.Step(dt);
      std::printf("%s%.9f", r ? ", " : "", robot3d::bench::ThreadSeconds() - begin);
    }
    std::printf("]}\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robot3d_step_loop_benchmark: %s\n", e.what());
    return 2;
  }
  return 0;
}
