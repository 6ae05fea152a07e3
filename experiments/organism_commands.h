#pragma once
// Entry points of the organism locomotion experiments for build/bin/evorof:
//
//   evorof run EXPERIMENT.toml ...        (an experiment file with [organism] or `morphology`)
//   evorof replay-organism RUN_DIR [--duration S] [--csv FILE] [--video OUT.mp4 [--fps N] [--size
//   WxH]]
//
// docs/locomotion.md describes the files and outputs.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace evorof {

/// True when `path` is an organism experiment file (a top-level `morphology`
/// key or an [organism] table). False for anything it cannot parse.
bool IsOrganismExperiment(const std::string& path);

struct OrganismRunOptions {
  std::string experiment;              ///< TOML file
  std::optional<std::uint64_t> seed;   ///< replaces [run] seed
  std::string out;                     ///< run directory; empty: runs/<stem>-seed<N>
  std::vector<std::string> overrides;  ///< --set key.path=value
  bool quiet = false;                  ///< no progress lines on stderr
};

/// Evolves an organism experiment into its run directory; prints the summary
/// JSON as the last stdout line. Returns the exit code; throws evorof::Error
/// for bad input.
int RunOrganismExperiment(const OrganismRunOptions& options);

struct ReplayOrganismOptions {
  std::string run_dir;      ///< a run directory (its best/organism.json) or an organism.json file
  double duration_s = 0.0;  ///< simulated time; 0: one evaluation window
  std::string csv;          ///< hinge angles and centre of mass per tick (optional)
  std::string video;        ///< MP4 of the replay (optional; robot3d's renderer, docs/rendering.md)
  double fps = 30;          ///< video frames per second
  std::string size = "1280x720";  ///< video size WxH
};

/// Re-simulates the best organism from a reset and prints a JSON line with its
/// displacement and speed. Throws evorof::Error for bad input.
int ReplayOrganismCommand(const ReplayOrganismOptions& options);

}  // namespace evorof
