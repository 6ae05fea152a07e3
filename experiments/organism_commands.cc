#include "experiments/organism_commands.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <spdlog/sinks/dist_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <nlohmann/json.hpp>

#include "evorof/common/config_section.h"
#include "evorof/common/error.h"
#include "evorof/common/log.h"
#include "evorof/engine/run_directory.h"
#include "evorof/genome/text_format.h"
#include "experiments/locomotion/organism_experiment.h"
#include "robot3d/common/error.h"
#include "robot3d/render/state_scene.h"

namespace evorof {

namespace {

// log.txt gets the configured level; the terminal only warnings and errors
void QuietTerminalLog() {
  for (const auto& sink : Logger("locomotion")->sinks()) {
    auto dist = std::dynamic_pointer_cast<spdlog::sinks::dist_sink_mt>(sink);
    if (!dist) continue;
    for (const auto& child : dist->sinks())
      if (std::dynamic_pointer_cast<spdlog::sinks::stderr_sink_mt>(child))
        child->set_level(spdlog::level::warn);
  }
}

}  // namespace

bool IsOrganismExperiment(const std::string& path) {
  try {
    const toml::table table = ParseTomlFile(path);
    return table.contains("morphology") || table["organism"].is_table();
  } catch (const Error&) {
    return false;
  }
}

int RunOrganismExperiment(const OrganismRunOptions& options) {
  locomotion::OrganismExperiment experiment =
      locomotion::LoadOrganismExperiment(options.experiment, options.seed, options.overrides);
  std::string out = options.out;
  if (out.empty())
    out = "runs/" + std::filesystem::path(options.experiment).stem().string() + "-seed" +
          std::to_string(experiment.seed);
  RunDirectory directory(out);
  directory.WriteConfig(experiment.resolved);
  SetLogLevels(experiment.log_level);
  QuietTerminalLog();
  SetLogFile(directory.log_path());
  Logger("locomotion")->info("experiment {} -> {}", options.experiment, out);
  auto last = std::chrono::steady_clock::now() - std::chrono::hours(1);
  auto progress = [&](const locomotion::OrganismProgress& p) {
    if (options.quiet) return;
    const auto now = std::chrono::steady_clock::now();
    const bool final = p.generation + 1 >= experiment.generations;
    if (!final && now - last < std::chrono::milliseconds(500)) return;
    last = now;
    double mean = 0.0;
    for (double m : p.module_mean) mean += m;
    if (!p.module_mean.empty()) mean /= static_cast<double>(p.module_mean.size());
    std::fprintf(stderr, "generation %lld  evaluations %lld  best %.6g  mean %.6g  %.0f ticks/s\n",
                 static_cast<long long>(p.generation), static_cast<long long>(p.evaluations),
                 p.best, mean, p.ticks_per_second);
  };
  locomotion::OrganismResult result;
  try {
    result = locomotion::RunOrganism(experiment, &directory, progress);
  } catch (...) {
    SetLogFile("");
    throw;
  }
  SetLogFile("");
  std::printf("%s\n", result.summary.dump().c_str());
  std::fflush(stdout);
  return kExitOk;
}

int ReplayOrganismCommand(const ReplayOrganismOptions& options) {
  std::string path = options.run_dir;
  if (std::filesystem::is_directory(path)) path += "/best/organism.json";
  std::ifstream in(path);
  if (!in) throw Error(SourceLocation{path, 0, ""}, "no organism file (best/organism.json)");
  nlohmann::json organism;
  try {
    organism = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(SourceLocation{path, 0, ""}, std::string("not JSON: ") + e.what());
  }
  if (!(options.duration_s >= 0) || !std::isfinite(options.duration_s))
    throw Error(SourceLocation{"--duration", 0, ""}, "must be a finite time >= 0");
  long ticks = 0;
  if (options.duration_s > 0) {
    const auto& w = organism.value("world", nlohmann::json::object());
    const double tick = w.value("physics_dt_s", 0.005) * w.value("steps_per_tick", 1);
    ticks = std::max(1L, std::lround(options.duration_s / tick));
  }
  locomotion::Trace trace;
  std::unique_ptr<robot3d::render::StateRecorder> recorder;
  auto prepare = [&](locomotion::OrganismWorld& world) {
    if (options.video.empty()) return;
    robot3d::render::RecordingFlags flags;
    flags.video = options.video;
    flags.fps = options.fps;
    flags.size = options.size;
    const long n = ticks > 0 ? ticks : organism.value("ticks", 800L);
    const double dt = world.options().physics_dt_s;
    try {
      recorder = std::make_unique<robot3d::render::StateRecorder>(
          robot3d::render::ResolveRecordingFlags(flags), dt,
          dt * world.options().steps_per_tick * static_cast<double>(n));
    } catch (const robot3d::Error& e) {
      throw Error(SourceLocation{"--video", 0, ""}, e.what());
    }
    recorder->Observe(world.state());
    world.set_observer([&](const robot3d::State& state) { recorder->Observe(state); });
  };
  nlohmann::json result = locomotion::ReplayOrganismFile(organism, path, ticks, &trace, prepare);
  if (recorder) {
    // the world is gone: finish from the recorder's own step count
    const robot3d::render::RecordingSummary video =
        recorder->recorder().Finish(!result.value("diverged", false));
    result["video_frames"] = video.video_frames;
  }
  if (!options.csv.empty()) {
    std::ofstream csv(options.csv);
    if (!csv) throw Error(SourceLocation{options.csv, 0, ""}, "cannot write");
    csv << "t";
    const std::size_t n = trace.hinges.empty() ? 0 : trace.hinges[0].size();
    for (std::size_t m = 0; m < n; ++m) csv << ",module" << m << ".hinge";
    csv << ",com.x,com.y,com.z\n";
    for (std::size_t t = 0; t < trace.time.size(); ++t) {
      csv << FormatExact(trace.time[t]);
      for (double a : trace.hinges[t]) csv << ',' << (std::isfinite(a) ? FormatExact(a) : "nan");
      csv << ',' << FormatExact(trace.com[t].x()) << ',' << FormatExact(trace.com[t].y()) << ','
          << FormatExact(trace.com[t].z()) << '\n';
    }
  }
  result["command"] = "replay-organism";
  std::printf("%s\n", result.dump().c_str());
  std::fflush(stdout);
  return result.value("diverged", false) ? kExitDiverged : kExitOk;
}

}  // namespace evorof
