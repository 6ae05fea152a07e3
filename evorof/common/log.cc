#include "evorof/common/log.h"

#include <map>
#include <mutex>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/dist_sink.h>
#include <spdlog/sinks/stdout_sinks.h>

#include "evorof/common/error.h"

namespace evorof {
namespace {

struct LogRegistry {
  std::mutex mutex;
  std::shared_ptr<spdlog::sinks::dist_sink_mt> sinks;
  std::shared_ptr<spdlog::sinks::sink> console_sink;
  std::shared_ptr<spdlog::sinks::sink> file_sink;
  std::map<std::string, std::shared_ptr<spdlog::logger>> loggers;
  std::map<std::string, spdlog::level::level_enum> module_levels;
  spdlog::level::level_enum default_level = spdlog::level::warn;

  LogRegistry()
      : sinks(std::make_shared<spdlog::sinks::dist_sink_mt>()),
        console_sink(std::make_shared<spdlog::sinks::stderr_sink_mt>()) {
    sinks->add_sink(console_sink);
  }

  spdlog::level::level_enum LevelOf(const std::string& module) const {
    auto it = module_levels.find(module);
    return it == module_levels.end() ? default_level : it->second;
  }
};

LogRegistry& Registry() {
  static LogRegistry registry;
  return registry;
}

spdlog::level::level_enum ParseLevel(std::string_view name, std::string_view entry) {
  static const std::map<std::string_view, spdlog::level::level_enum> kLevels = {
      {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug},
      {"info", spdlog::level::info},   {"warn", spdlog::level::warn},
      {"error", spdlog::level::err},   {"critical", spdlog::level::critical},
      {"off", spdlog::level::off}};
  auto it = kLevels.find(name);
  if (it == kLevels.end()) {
    throw Error(SourceLocation{"", 0, "log level '" + std::string(entry) + "'"},
                "expected one of trace, debug, info, warn, error, critical, off");
  }
  return it->second;
}

}  // namespace

std::shared_ptr<spdlog::logger> Logger(const std::string& module) {
  LogRegistry& registry = Registry();
  std::lock_guard lock(registry.mutex);
  auto it = registry.loggers.find(module);
  if (it != registry.loggers.end()) return it->second;
  auto logger = std::make_shared<spdlog::logger>(module, registry.sinks);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  logger->flush_on(spdlog::level::trace);  // log.txt holds every line as soon as it is logged
  logger->set_level(registry.LevelOf(module));
  registry.loggers.emplace(module, logger);
  return logger;
}

void SetLogLevels(std::string_view spec) {
  spdlog::level::level_enum default_level = Registry().default_level;
  std::map<std::string, spdlog::level::level_enum> module_levels;
  std::size_t start = 0;
  while (start <= spec.size()) {
    std::size_t end = spec.find(',', start);
    if (end == std::string_view::npos) end = spec.size();
    std::string_view entry = spec.substr(start, end - start);
    if (!entry.empty()) {
      std::size_t eq = entry.find('=');
      if (eq == std::string_view::npos) {
        default_level = ParseLevel(entry, entry);
      } else {
        module_levels[std::string(entry.substr(0, eq))] = ParseLevel(entry.substr(eq + 1), entry);
      }
    }
    start = end + 1;
  }
  LogRegistry& registry = Registry();
  std::lock_guard lock(registry.mutex);
  registry.default_level = default_level;
  for (auto& [module, level] : module_levels) registry.module_levels[module] = level;
  for (auto& [module, logger] : registry.loggers) logger->set_level(registry.LevelOf(module));
}

void SetConsoleLogLevel(spdlog::level::level_enum level) {
  LogRegistry& registry = Registry();
  std::lock_guard lock(registry.mutex);
  registry.console_sink->set_level(level);
}

void SetConsoleSink(spdlog::sink_ptr sink) {
  LogRegistry& registry = Registry();
  std::lock_guard lock(registry.mutex);
  if (!sink) sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  registry.sinks->remove_sink(registry.console_sink);
  registry.console_sink = std::move(sink);
  registry.sinks->add_sink(registry.console_sink);
}

void SetLogFile(const std::string& path) {
  LogRegistry& registry = Registry();
  std::lock_guard lock(registry.mutex);
  if (registry.file_sink) registry.sinks->remove_sink(registry.file_sink);
  registry.file_sink.reset();
  if (path.empty()) return;
  try {
    registry.file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path);
  } catch (const spdlog::spdlog_ex& e) {
    throw Error(SourceLocation{path, 0, ""}, std::string("cannot open log file: ") + e.what());
  }
  registry.sinks->add_sink(registry.file_sink);
}

}  // namespace evorof
