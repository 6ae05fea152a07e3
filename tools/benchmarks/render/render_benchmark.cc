// Rendering speed at 1280x720 (OSMesa llvmpipe): time per frame of synthetic
// caterpillar-like and hexapod-like scenes and of the simulated caterpillar and
// hexapod morphologies; whole 20 s videos at 30 fps rendered and encoded
// through ffmpeg (rendering pipelined with encoding), alone and as part of a
// simulated run. Run from the repository root (it reads morphologies/).
//
//   build-*/bin/render_benchmark [--benchmark_filter=...]

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "robot3d/actuation/servo.h"
#include "robot3d/model/model.h"
#include "robot3d/render/camera.h"
#include "robot3d/render/font.h"
#include "robot3d/render/frame_schedule.h"
#include "robot3d/render/renderer.h"
#include "robot3d/render/state_scene.h"
#include "robot3d/render/video_writer.h"

namespace robot3d::render {
namespace {

constexpr ImageSize kSize{1280, 720};

// one module: a 10 cm body with a hinge cylinder and two docking plates
void AddModule(Scene& scene, int id, ModuleType type, const Eigen::Vector3d& centre,
               const Eigen::Matrix3d& rotation) {
  Drawable body = Drawable::Box({0.045, 0.045, 0.04}, centre).WithModule(id, type);
  body.rotation = rotation;
  scene.drawables.push_back(body);
  Drawable hinge = Drawable::Cylinder(0.02, 0.095, centre + rotation * Eigen::Vector3d(0.05, 0, 0))
                       .WithModule(id, type);
  hinge.rotation = rotation * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).matrix();
  scene.drawables.push_back(hinge);
  for (double side : {-1.0, 1.0}) {
    Drawable plate =
        Drawable::Box({0.005, 0.035, 0.03}, centre + rotation * Eigen::Vector3d(0, side * 0.05, 0))
            .WithModule(id, type);
    plate.rotation = rotation * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
    scene.drawables.push_back(plate);
  }
}

// 5 Backbones in a line with a travelling wave at time t
Scene Caterpillar(double t) {
  Scene scene;
  for (int i = 0; i < 5; ++i) {
    const double angle = 0.4 * std::sin(2 * M_PI * 0.5 * t - i * M_PI / 2);
    AddModule(scene, i, ModuleType::kBackbone,
              {0.02 * t + 0.105 * (i - 2), 0, 0.045 + 0.01 * std::sin(angle)},
              Eigen::AngleAxisd(angle * 0.3, Eigen::Vector3d::UnitY()).matrix());
  }
  return scene;
}

// a spine of 3 Backbones with three pairs of two-module legs
Scene Hexapod(double t) {
  Scene scene;
  int id = 0;
  for (int i = 0; i < 3; ++i) {
    AddModule(scene, id++, ModuleType::kBackbone, {0.02 * t + 0.105 * (i - 1), 0, 0.2},
              Eigen::Matrix3d::Identity());
    for (double side : {-1.0, 1.0}) {
      const double swing =
          0.3 * std::sin(2 * M_PI * 0.5 * t + i * M_PI / 3 + (side > 0 ? M_PI : 0));
      const Eigen::Matrix3d leg = (Eigen::AngleAxisd(swing, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(side * 1.0, Eigen::Vector3d::UnitX()))
                                      .matrix();
      for (int k = 1; k <= 2; ++k) {
        const Eigen::Vector3d offset = leg * Eigen::Vector3d(0, side * 0.105 * k, 0);
        AddModule(scene, id++, k == 1 ? ModuleType::kScout : ModuleType::kActiveWheel,
                  Eigen::Vector3d(0.02 * t + 0.105 * (i - 1), 0, 0.2) + offset, leg);
      }
    }
  }
  return scene;
}

Scene Make(int which, double t) { return which == 0 ? Caterpillar(t) : Hexapod(t); }
const char* Name(int which) { return which == 0 ? "caterpillar" : "hexapod"; }

// one frame at 1280x720: args scene (0 caterpillar, 1 hexapod), supersampling x 10
void BM_RenderFrame(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  RenderOptions options;
  options.supersample = state.range(1) / 10.0;
  Renderer renderer(options);
  Camera camera;
  Image image;
  double t = 0;
  for (auto _ : state) {
    const Scene scene = Make(which, t);
    const CameraView view = camera.Update(t, OrganismExtent(scene).centre, 0.35);
    renderer.RenderInto(scene, view, kSize, image);
    DrawOverlay(image, OverlayLines(t));
    benchmark::DoNotOptimize(image.data());
    t += 1.0 / 30;
  }
  state.SetLabel(std::string(Name(which)) + " " + renderer.gl_renderer());
}

// a whole 20 s, 30 fps, 1280x720 video: render, overlay, encode (ffmpeg) and close;
// args scene, supersampling x 10, preset (0 ultrafast, 1 superfast, 2 veryfast)
void BM_Video20s(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  static const char* kPresets[] = {"ultrafast", "superfast", "veryfast"};
  RenderOptions options;
  options.supersample = state.range(1) / 10.0;
  VideoOptions video_options;
  video_options.fps = 30;
  video_options.preset = kPresets[state.range(2)];
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("render-benchmark-" + std::to_string(getpid()) + ".mp4"))
                               .string();
  const FrameSchedule schedule(0.005, 30, 20);
  for (auto _ : state) {
    Renderer renderer(options);
    Camera camera;
    VideoWriter video(path, kSize, video_options);
    Image image;
    for (std::int64_t k = 0; k < schedule.frame_count(); ++k) {
      const double t = schedule.StepOfFrame(k) * 0.005;
      const Scene scene = Make(which, t);
      renderer.RenderInto(scene, camera.Update(t, OrganismExtent(scene).centre, 0.35), kSize,
                          image);
      DrawOverlay(image, OverlayLines(t));
      video.Write(image);
    }
    video.Close();
  }
  std::filesystem::remove(path);
  state.SetLabel(std::string(Name(which)) + " " + video_options.preset);
  state.counters["frames"] = static_cast<double>(schedule.frame_count());
}

// the travelling sine of `robot3d run` (A 0.6 rad, f 0.5 Hz, lag 90 degrees), one step
void SineStep(const Model& model, State& state, double dt) {
  int k = 0;
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    if (!model.joints[j].actuated()) continue;
    state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
                                     TravellingSine(k++, state.time(), 0.6, 0.5, M_PI / 2));
  }
  state.Step(dt);
}

const char* kMorphologies[] = {"morphologies/caterpillar.urdf", "morphologies/hexapod.urdf"};

// one frame of a simulated morphology at 1280x720 (scene from the state + render + overlay);
// args: morphology (0 caterpillar, 1 hexapod), supersampling x 10
void BM_RenderMorphology(benchmark::State& state) {
  const Model model = LoadModel(kMorphologies[state.range(0)]);
  State sim(model);
  for (int k = 0; k < 400; ++k) SineStep(model, sim, 0.005);  // 2 s into the gait
  RenderOptions options;
  options.supersample = state.range(1) / 10.0;
  Renderer renderer(options);
  Camera camera;
  StateSceneBuilder builder;
  Scene scene;
  Image image;
  for (auto _ : state) {
    builder.Build(sim, scene);
    renderer.RenderInto(
        scene, camera.Update(sim.time(), sim.kinematics().CenterOfMass(robot3d::RobotId{0}), 0.3),
        kSize, image);
    DrawOverlay(image, OverlayLines(sim.time()));
    benchmark::DoNotOptimize(image.data());
  }
  state.SetLabel(kMorphologies[state.range(0)]);
}

// what `robot3d run MORPHOLOGY --duration 20 --video out.mp4` does: load, simulate 20 s at
// dt 5 ms with the sine gait, render 600 frames at 1280x720 and encode them (defaults of the
// command line: 1.5x supersampling, x264 ultrafast, crf 24); args: morphology
void BM_RunWithVideo20s(benchmark::State& state) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("render-benchmark-run-" + std::to_string(getpid()) + ".mp4"))
                               .string();
  RecordingFlags flags;
  flags.video = path;
  flags.progress = false;
  std::int64_t frames = 0;
  for (auto _ : state) {
    StateRecorder recorder(ResolveRecordingFlags(flags), 0.005, 20.0);
    const Model model = LoadModel(kMorphologies[state.range(0)]);
    State sim(model);
    recorder.Observe(sim);
    for (int k = 0; k < 4000; ++k) {
      SineStep(model, sim, 0.005);
      recorder.Observe(sim);
    }
    frames = recorder.Finish(sim).video_frames;
  }
  std::filesystem::remove(path);
  state.SetLabel(kMorphologies[state.range(0)]);
  state.counters["frames"] = static_cast<double>(frames);
}

void FrameArgs(benchmark::internal::Benchmark* b) {
  for (int which : {0, 1}) {
    for (int ss : {10, 15, 20}) b->Args({which, ss});
  }
}

void VideoArgs(benchmark::internal::Benchmark* b) {
  for (int which : {0, 1}) {
    for (int ss : {10, 15}) {
      for (int preset : {0, 1, 2}) b->Args({which, ss, preset});
    }
  }
}

// wall time, and CPU time of the whole process: llvmpipe rasterises in its own threads
BENCHMARK(BM_RenderFrame)
    ->Apply(FrameArgs)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_RenderMorphology)
    ->Args({0, 10})
    ->Args({0, 15})
    ->Args({0, 20})
    ->Args({1, 10})
    ->Args({1, 15})
    ->Args({1, 20})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_RunWithVideo20s)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK(BM_Video20s)->Apply(VideoArgs)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace robot3d::render

BENCHMARK_MAIN();
