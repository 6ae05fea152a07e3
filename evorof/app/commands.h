#pragma once
// The subcommands of build/bin/evorof.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace evorof {

struct GenerationStats;

struct RunOptions {
  std::string experiment;              ///< TOML file
  std::optional<std::uint64_t> seed;   ///< replaces [run] seed
  std::string out;                     ///< run directory; empty: runs/<stem>-seed<N>
  std::vector<std::string> overrides;  ///< --set section.key=value
  bool quiet = false;
  /// --force: an `out` that holds a run is cleared first instead of refused
  bool force = false;
  /// --resume DIR: continue the run in DIR (its config.toml and checkpoint.json)
  /// instead of starting one; `experiment`, `seed`, `out` and `overrides` stay empty.
  std::string resume;
  /// false (a library caller: the Python module): no progress lines or summary on stdout or
  /// stderr, the console log left at the caller's level and sink (SetConsoleSink; log.txt as
  /// always), and no signal caught
  bool terminal = true;
  /// called after every generation with its statistics (besides the progress line, if any)
  std::function<void(const GenerationStats&)> progress;
};

/// How a run ended: what RunCommand prints and returns.
struct RunOutcome {
  int exit_code = 0;
  std::string summary;  ///< the summary JSON (one line, no newline)
  /// the line for stderr (an interrupted run, every evaluation diverged), or ""
  std::string message;
};

/// RunCommand without printing the summary or the closing message: they are returned.
/// Throws as RunCommand.
RunOutcome RunExperiment(const RunOptions& options);

/// Evolves (or continues a run, `resume`); writes the run directory; prints the
/// summary JSON as the last stdout line. Returns the exit code; throws
/// evorof::Error for bad input, also when `out` holds a run and `force` is not set. Once
/// the run directory exists, a run stopped by an exception leaves summary.json with
/// `stop_reason` "error". A finished run given to `resume` is left as it is and its
/// summary printed.
int RunCommand(const RunOptions& options);

struct ReplayOptions {
  std::string genome;  ///< a saved controller (Serialize() text)
  std::string inputs;  ///< CSV, one row of input values per step
  std::string out;     ///< output CSV; empty: stdout
  double dt_s = 0.0;   ///< control tick handed to the brain, s (0: untimed; needed by cpg)
};

/// Runs a saved controller on recorded inputs and writes its outputs per step. A
/// non-finite output ends the replay: the rows before it are written, one line on stderr
/// names the step and output, and the exit code is 3 (kExitDiverged).
int ReplayCommand(const ReplayOptions& options);

/// Reads a CSV of numbers: an optional header line (none of its cells a number, nan and
/// inf included), then rows of `columns` finite values. Errors name the file and line.
std::vector<std::vector<double>> ReadNumberCsv(const std::string& path, int columns);
/// ReadNumberCsv on the text of a file; `path` names it in errors.
std::vector<std::vector<double>> ParseNumberCsv(const std::string& text, const std::string& path,
                                                int columns);

}  // namespace evorof
