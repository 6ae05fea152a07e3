// A test-only command line for the organism entry points (experiments/organism_commands.h),
// the same subcommands build/bin/evorof offers for organism experiments:
//
//   organism_cli run EXPERIMENT.toml [--seed N] [--out DIR] [--set key=value]... [--quiet]
//   organism_cli replay-organism RUN_DIR [--duration S] [--csv FILE] [--video OUT.mp4]
//       [--fps N] [--size WxH]

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "evorof/common/error.h"
#include "experiments/organism_commands.h"

int main(int argc, char** argv) {
  CLI::App app{"organism_cli: organism locomotion experiments"};
  app.require_subcommand(1, 1);
  evorof::OrganismRunOptions run;
  CLI::App* run_command = app.add_subcommand("run", "evolve an organism experiment (TOML)");
  run_command->add_option("experiment", run.experiment, "experiment file")->required();
  run_command->add_option("--seed", run.seed, "run seed");
  run_command->add_option("--out", run.out, "run directory");
  run_command->add_option("--set", run.overrides, "override a key")->allow_extra_args(false);
  run_command->add_flag("--quiet", run.quiet, "no progress line");
  evorof::ReplayOrganismOptions replay;
  CLI::App* replay_command = app.add_subcommand("replay-organism", "re-simulate the best organism");
  replay_command->add_option("run_dir", replay.run_dir, "run directory")->required();
  replay_command->add_option("--duration", replay.duration_s, "simulated time, s");
  replay_command->add_option("--csv", replay.csv, "hinges and centre of mass per tick");
  replay_command->add_option("--video", replay.video, "MP4 of the replay");
  replay_command->add_option("--fps", replay.fps, "video frames per second");
  replay_command->add_option("--size", replay.size, "video size WxH");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? evorof::kExitOk : evorof::kExitBadInput;
  }
  try {
    if (run_command->parsed()) return evorof::RunOrganismExperiment(run);
    return evorof::ReplayOrganismCommand(replay);
  } catch (const evorof::Error& e) {
    std::fprintf(stderr, "evorof: %s\n", e.what());
    return evorof::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evorof: internal error: %s\n", e.what());
    return evorof::kExitInternal;
  }
}
