#pragma once
// Logging with a level per module (spdlog).
//
// Each module ("engine", "island", "wrapper", ...) gets its own named logger;
// SetLogLevels("info,engine=debug") sets the default and per-module levels.

#include <memory>
#include <string>
#include <string_view>

#include <spdlog/spdlog.h>

namespace evorof {

/// The logger of `module`, created on first use with the current default level.
/// Loggers write to stderr, and also to the file given to SetLogFile (flushed after every
/// message, so a killed process leaves its log so far).
std::shared_ptr<spdlog::logger> Logger(const std::string& module);

/// Parses "LEVEL[,MODULE=LEVEL]..." (levels: trace, debug, info, warn, error,
/// critical, off) and applies it. Throws evorof::Error naming a bad entry.
void SetLogLevels(std::string_view spec);

/// Also writes every logger's output to `path` (appending); empty stops it.
void SetLogFile(const std::string& path);

/// The least severe level shown on stderr (the loggers' levels still decide
/// what reaches the log file), e.g. warn so the terminal stays quiet while
/// log.txt gets info messages. Default: trace (no extra filtering).
void SetConsoleLogLevel(spdlog::level::level_enum level);

/// Where the loggers' console output goes instead of stderr (the Python module: Python's
/// logging); null: stderr again. Its level starts at the sink's own (SetConsoleLogLevel).
void SetConsoleSink(spdlog::sink_ptr sink);

}  // namespace evorof
