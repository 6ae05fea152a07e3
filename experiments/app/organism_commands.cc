#include "experiments/app/organism_commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evorof/common/error.h"
#include "evorof/common/files.h"
#include "evorof/genome/text_format.h"
#include "experiments/locomotion/organism_environment.h"
#include "robot3d/common/error.h"
#include "robot3d/render/state_scene.h"

namespace evorof {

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
  const locomotion::OrganismSettings settings = locomotion::ReadOrganismFile(organism, path);
  long ticks = 0;
  if (options.duration_s > 0) {
    const double tick = settings.world.physics_dt_s * settings.world.steps_per_tick;
    ticks = std::max(1L, std::lround(options.duration_s / tick));
  }
  locomotion::Trace trace;
  std::unique_ptr<robot3d::render::StateRecorder> recorder;
  auto prepare = [&](locomotion::OrganismWorld& world) {
    if (options.video.empty() && options.filmstrip.empty()) return;
    robot3d::render::RecordingFlags flags;
    flags.video = options.video;
    flags.fps = options.fps;
    flags.size = options.size;
    flags.filmstrip = options.filmstrip;
    flags.every = options.every;
    flags.progress = !options.video.empty();
    const long n = ticks > 0 ? ticks : settings.ticks;
    const double dt = world.options().physics_dt_s;
    try {
      recorder = std::make_unique<robot3d::render::StateRecorder>(
          robot3d::render::ResolveRecordingFlags(flags), dt,
          dt * world.options().steps_per_tick * static_cast<double>(n));
    } catch (const robot3d::Error& e) {
      throw Error(SourceLocation{options.video.empty() ? "--filmstrip" : "--video", 0, ""},
                  e.what());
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
  if (!options.csv.empty()) WriteFile(options.csv, locomotion::TraceCsv(trace, true, true));
  result["command"] = "replay-organism";
  std::printf("%s\n", result.dump().c_str());
  std::fflush(stdout);
  return result.value("diverged", false) ? kExitDiverged : kExitOk;
}

}  // namespace evorof
