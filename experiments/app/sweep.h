#pragma once
// `evorof sweep`: every combination of morphologies, treatments and seeds of a
// sweep file as an ordinary run (docs/comparisons.md), then one table of
// results, the statistics comparing them (evorof/statistics) and a report
// with plots (tools/plot_sweep) and a filmstrip of each morphology's best.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace evorof {

struct SweepOptions {
  std::string sweep;  ///< the sweep file (TOML)
  std::string out;    ///< the sweep directory
  int jobs = 1;       ///< runs at once (worker processes)
  bool quiet = false;
};

/// One run of a sweep: a morphology (or none), a treatment and a seed.
struct SweepRun {
  std::string morphology;       ///< its name (the file name without extension), or "base"
  std::string morphology_path;  ///< the URDF (relative to the working directory); empty: none
  std::string treatment;
  std::vector<std::string> overrides;  ///< `section.key=value`, as --set takes them
  std::uint64_t seed = 1;
  std::string directory;  ///< DIR/runs/<morphology>/<treatment>/seed-<n>
};

/// A sweep file read: the experiment (relative to the working directory) and
/// every run in order (morphology, then treatment, then seed).
struct SweepPlan {
  std::string experiment;
  std::vector<std::string> morphologies;  ///< names in the file's order
  std::vector<std::string> treatments;    ///< names in the file's order
  std::vector<std::uint64_t> seeds;
  std::vector<SweepRun> runs;
};

/// Reads a sweep file (paths relative to its folder; absolute paths too).
/// Throws evorof::Error naming the file, the line and the key.
SweepPlan ReadSweep(const toml::table& table, const std::string& file, const std::string& out);

/// The "format" of sweep.json, the record of a sweep directory's runs.
inline constexpr const char* kSweepRecordFormat = "evorof-sweep 1";

/// sweep.json of `plan`: the format, the experiment and every run's folder, seed and overrides.
nlohmann::json SweepIdentity(const SweepPlan& plan);

/// Checks `text`, the sweep.json found at `path`, against this sweep's SweepIdentity: the runs
/// both name must be the same runs (seeds, morphologies or treatments may be added). Throws
/// evorof::Error when the file is not JSON (naming the line and column), not the record of a
/// sweep, or the record of another sweep.
void CheckSweepRecord(const std::string& text, const std::string& path,
                      const nlohmann::json& identity);

/// Runs the sweep; returns the exit code. Throws evorof::Error for bad input.
int SweepCommand(const SweepOptions& options);

}  // namespace evorof
