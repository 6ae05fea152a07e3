#include "robot3d/app/commands.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>

#include "evorof/common/error.h"
#include "evorof/common/files.h"
#include "evorof/common/interrupt.h"
#include "evorof/common/utf8.h"
#include "robot3d/actuation/servo.h"
#include "robot3d/actuation/sine_gait.h"
#include "robot3d/actuation/wheels.h"
#include "robot3d/app/recording_flags.h"
#include "robot3d/common/error.h"
#include "robot3d/model/descriptors.h"
#include "robot3d/model/model.h"
#include "robot3d/physics/mjcf_writer.h"
#ifdef ROBOT3D_HAS_MUJOCO
#include "robot3d/physics/mujoco/mujoco_engine.h"
#endif
#include "robot3d/sim/csv_columns.h"
#include "robot3d/sim/state.h"

namespace robot3d::app {
namespace {

LoadOptions PackageOptions(const std::vector<std::string>& packages, bool strict) {
  LoadOptions options = PackageLoadOptions(packages);
  options.strict = strict;
  return options;
}

// a CSV of shortest round-trip numbers, written through a large buffer; every write, the flush
// and the close are checked (evorof::WriteError "cannot write FILE: reason")
class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "w")) {
    if (file_ == nullptr) throw evorof::WriteError(path_, errno);
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  ~CsvWriter() {
    if (file_) std::fclose(file_);
  }
  void Text(const std::string& text) { Put(text.data(), text.size()); }
  void Number(double value, bool first) {
    char buffer[40];
    char* p = buffer;
    if (!first) *p++ = ',';
    p = std::to_chars(p, buffer + sizeof(buffer), value).ptr;
    Put(buffer, static_cast<std::size_t>(p - buffer));
  }
  void EndRow() { Put("\n", 1); }
  // flushes and closes the file; a failure of either is a write error
  void Close() {
    errno = 0;
    int failure = std::fflush(file_) != 0 ? (errno != 0 ? errno : EIO) : 0;
    if (std::fclose(file_) != 0 && failure == 0) failure = errno != 0 ? errno : EIO;
    file_ = nullptr;
    if (failure != 0) throw evorof::WriteError(path_, failure);
  }

 private:
  void Put(const char* data, std::size_t size) {
    errno = 0;
    if (std::fwrite(data, 1, size, file_) != size)
      throw evorof::WriteError(path_, errno != 0 ? errno : EIO);
  }

  std::string path_;
  std::FILE* file_;
};

// %g of a number
std::string FormatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

// CPU time of this thread (s): one core's work, whatever else runs
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// --engine: one of the engines of this build
void CheckEngine(const std::string& engine) {
  if (const std::string unknown = UnknownEngine(engine); !unknown.empty())
    throw Error(SourceLocation{"command line", 0, "--engine"}, unknown);
}

void CheckFinite(double value, const char* flag, bool positive) {
  if (!std::isfinite(value) || (positive && !(value > 0))) {
    throw Error(SourceLocation{"command line", 0, flag},
                std::string(positive ? "must be a finite number > 0" : "must be finite"));
  }
}

// a finite value in [-limit, limit] (in `unit`): beyond it the sine's targets stop being
// finite numbers, which would read as a diverged simulation
void CheckWithin(double value, const char* flag, double limit, const std::string& unit) {
  if (std::abs(value) <= limit) return;
  char range[64];
  std::snprintf(range, sizeof range, "[-%.4g, %.4g] ", limit, limit);
  throw Error(SourceLocation{"command line", 0, flag}, "must be in " + std::string(range) + unit);
}

// "X,Y" (resting on the ground there) or "X,Y,Z" (the root link's origin), in metres
SpawnPose ParseSpawn(const std::string& text) {
  SpawnPose spawn;
  double x = 0, y = 0, z = 0;
  char tail = 0;
  const int n = std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail);
  if ((n != 2 && n != 3) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) ||
      (n == 2 && text.find(',') != text.rfind(','))) {
    throw Error(SourceLocation{"command line", 0, "--spawn"},
                "expected finite numbers X,Y or X,Y,Z (m), got '" + text + "'");
  }
  // within the divergence guard's reach: a robot 1e300 m away would only diverge
  if (std::abs(x) >= 1e3 || std::abs(y) >= 1e3 || std::abs(z) >= 1e3) {
    throw Error(SourceLocation{"command line", 0, "--spawn"},
                "'" + text + "' is outside the simulated space (-1000, 1000) m");
  }
  spawn.position = {x, y, n == 3 ? z : 0.0};
  spawn.on_ground = n == 2;
  return spawn;
}

// "L,R" in rad/s
std::pair<double, double> ParseWheelSpeed(const std::string& text) {
  double left = 0, right = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &left, &right, &tail) != 2 || !std::isfinite(left) ||
      !std::isfinite(right)) {
    throw Error(SourceLocation{"command line", 0, "--wheel-speed"},
                "expected two finite numbers L,R (rad/s), got '" + text + "'");
  }
  return {left, right};
}

// the k-th of a per-robot list that has one entry per robot or one for all
template <class T>
const T& PerRobot(const std::vector<T>& values, std::size_t k) {
  return values.size() == 1 ? values[0] : values[k];
}

void CheckPerRobot(std::size_t given, std::size_t robots, const char* flag, bool one_for_all) {
  if (given == 0 || given == robots || (one_for_all && given == 1)) return;
  throw Error(SourceLocation{"command line", 0, flag},
              "given " + std::to_string(given) + " times for " + std::to_string(robots) +
                  " robots: give it once per robot" + (one_for_all ? " or once for all" : ""));
}

// the fastest default wheel speed, rad/s (0.5 m/s at the rim of a 5 cm wheel)
constexpr double kDefaultWheelSpeed = 10.0;

// what one robot of the run is and what is measured of it
struct RunRobot {
  std::string file;
  Model model;
  WheelSet wheels;
  double left = 0, right = 0;  // wheel speeds (rad/s)
  SineGait gait;               // --controller sine: each joint's sine
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector2d last = Eigen::Vector2d::Zero();
  double path = 0;  // m, of the centre of mass on the ground
};

}  // namespace

int Run(const RunSettings& s, bool bench) {
  CheckWithin(s.amplitude, "--amplitude", 2 * std::numbers::pi, "rad");
  CheckWithin(s.frequency, "--frequency", 1000, "Hz");
  CheckWithin(s.phase_lag_deg, "--phase-lag", 3600, "deg");
  CheckFinite(s.duration, "--duration", true);
  CheckFinite(s.dt, "--dt", true);
  if (s.dt > 0.1 || s.dt < 1e-6)
    throw Error(SourceLocation{"command line", 0, "--dt"}, "must be in [1e-6, 0.1] s");
  if (s.duration / s.dt > 1e12) {
    throw Error(SourceLocation{"command line", 0, "--duration"},
                "--duration / --dt is more than 10^12 steps");
  }
  if (s.controller != "none" && s.controller != "sine" && s.controller != "wheels") {
    throw Error(SourceLocation{"command line", 0, "--controller"}, "expected none, sine or wheels");
  }
  if (s.iterations < 1 || s.iterations > 1000) {
    throw Error(SourceLocation{"command line", 0, "--iterations"}, "must be in [1, 1000]");
  }
  CheckEngine(s.engine);
  if (s.morphologies.empty())
    throw Error(SourceLocation{"command line", 0, "morphology"}, "give at least one URDF");
  const std::size_t n = s.morphologies.size();
  CheckPerRobot(s.spawns.size(), n, "--spawn", false);
  CheckPerRobot(s.headings_deg.size(), n, "--heading", true);
  CheckPerRobot(s.wheel_speeds.size(), n, "--wheel-speed", true);
  CheckPerRobot(s.rolls_deg.size(), n, "--roll", true);
  CheckPerRobot(s.pitches_deg.size(), n, "--pitch", true);
  for (const auto& [flag, angles] :
       {std::pair{"--heading", &s.headings_deg}, std::pair{"--roll", &s.rolls_deg},
        std::pair{"--pitch", &s.pitches_deg}})
    for (double a : *angles) CheckWithin(a, flag, kMaxSpawnAngleDeg, "deg");
  CheckPerRobot(s.sine_files.size(), n, "--sine", true);
  if (!s.sine_files.empty() && s.controller != "sine")
    throw Error(SourceLocation{"command line", 0, "--sine"}, "only with --controller sine");
  if (!s.wheel_speeds.empty() && s.controller != "wheels") {
    throw Error(SourceLocation{"command line", 0, "--wheel-speed"},
                "only with --controller wheels");
  }
  std::vector<SpawnPose> spawns;
  for (const std::string& text : s.spawns) spawns.push_back(ParseSpawn(text));
  std::vector<std::pair<double, double>> speeds;
  for (const std::string& text : s.wheel_speeds) speeds.push_back(ParseWheelSpeed(text));
  std::vector<std::string> inputs = s.morphologies;
  inputs.push_back(s.arena);
  inputs.insert(inputs.end(), s.sine_files.begin(), s.sine_files.end());
  // no output overwrites an input, nor another output (--video X.mp4 --csv X.mp4)
  evorof::CheckNotAnInput(app::OutputFiles(s.recording, {{"--csv", s.csv}}), inputs);
  // rendering outputs are checked (ffmpeg, paths, sizes) before anything is loaded or simulated
  render::StateRecorder recorder(render::ResolveRecordingFlags(s.recording), s.dt, s.duration);
  const LoadOptions load = PackageOptions(s.packages, s.strict);
  std::vector<RunRobot> robots;
  robots.reserve(n);
  for (const std::string& file : s.morphologies) {
    RunRobot& r = robots.emplace_back();
    r.file = file;
    r.model = LoadModel(file, load);
  }

  // controllers: the travelling sine on the actuated joints in depth-first order and the sine
  // files' joints, or the wheels
  for (RunRobot& r : robots) {
    const std::size_t k = static_cast<std::size_t>(&r - robots.data());
    r.gait = SineGait::Travelling(r.model, s.amplitude, s.frequency,
                                  s.phase_lag_deg * std::numbers::pi / 180.0);
    if (!s.sine_files.empty()) ReadSineFile(PerRobot(s.sine_files, k), r.model, r.gait);
    if (s.controller != "wheels") continue;
    r.wheels = FindWheels(r.model);
    const std::string problem = r.wheels.Problem(r.file);
    if (!problem.empty()) throw Error(SourceLocation{"command line", 0, "--controller"}, problem);
    if (!speeds.empty()) {
      std::tie(r.left, r.right) = PerRobot(speeds, k);
    } else {
      // default: straight ahead at half the lowest wheel speed limit, at most kDefaultWheelSpeed
      // (files written for other simulators give limits of 1000 rad/s and more)
      const double limit = r.wheels.SpeedLimit();
      if (!(limit > 0)) {
        throw Error(SourceLocation{"command line", 0, "--wheel-speed"},
                    r.file + ": its wheels have no velocity limit: give --wheel-speed L,R");
      }
      r.left = r.right = std::min(0.5 * limit, kDefaultWheelSpeed);
    }
  }

  // placements: the arena's spawn lines, --spawn, --heading, --roll, --pitch and --rest, else
  // side by side along -y, each resting on the ground
  SimOptions options;
  options.seed = s.seed;
  options.physics.engine = s.engine;
  options.physics.ode.iterations = s.iterations;
  if (!s.arena.empty()) options.arena = LoadArenaFile(s.arena);
  std::vector<RobotPlacement> placements;
  std::vector<const Model*> models;
  for (const RunRobot& r : robots) models.push_back(&r.model);
  const std::vector<Eigen::Vector2d> side_by_side = SideBySide(models);
  for (std::size_t k = 0; k < n; ++k) {
    const Model& model = robots[k].model;
    SpawnPose pose = ArenaSpawn(options.arena, k, model, side_by_side[k]);
    if (!spawns.empty()) {
      pose.position = spawns[k].position;
      pose.on_ground = spawns[k].on_ground;
    }
    auto radians = [&](const std::vector<double>& deg) {
      return PerRobot(deg, k) * std::numbers::pi / 180.0;
    };
    if (!s.headings_deg.empty()) pose.heading_rad = radians(s.headings_deg);
    if (!s.rolls_deg.empty()) pose.roll_rad = radians(s.rolls_deg);
    if (!s.pitches_deg.empty()) pose.pitch_rad = radians(s.pitches_deg);
    const bool arena_rest = pose.rest && !s.rest;
    pose.rest = pose.rest || s.rest;
    try {
      placements.push_back(
          RobotPlacement::At(model, pose, options.spawn_clearance, options.arena.terrain));
    } catch (const Error& e) {
      throw Error(arena_rest ? SourceLocation{s.arena, pose.line, "spawn"}
                             : SourceLocation{robots[k].file, 0, "--rest"},
                  e.what());
    }
  }
  State state(placements, options);
  // wall_time: the loop, and with rendering everything rendered and written (first frame,
  // video, filmstrip), so that render_time is a part of it
  const auto clock_start = std::chrono::steady_clock::now();
  recorder.Observe(state);
  std::optional<CsvWriter> csv;
  if (!s.csv.empty()) {
    csv.emplace(s.csv);
    // one robot: joint and com columns as named; several: each prefixed with rK.
    std::string header = "t";
    for (std::size_t k = 0; k < n; ++k) {
      const std::string prefix = RobotColumnPrefix(k, n);
      for (const ModelJoint& j : robots[k].model.joints)
        header.append(",").append(JointAngleColumn(j.name, prefix));
      for (char axis : {'x', 'y', 'z'}) header.append(",").append(ComColumn(axis, prefix));
    }
    csv->Text(header + "\n");
  }
  for (std::size_t k = 0; k < n; ++k) {
    robots[k].start = state.kinematics().CenterOfMass(RobotId{static_cast<int>(k)});
    robots[k].last = robots[k].start.head<2>();
  }

  const bool sine = s.controller == "sine", wheels = s.controller == "wheels";
  const auto steps = static_cast<std::int64_t>(std::llround(s.duration / s.dt));
  // Ctrl-C or SIGTERM ends the loop after its step: the outputs and the summary are written
  if (!bench)
    evorof::CatchInterrupts(
        "robot3d: interrupted: stopping after this step (again to stop at once)\n");
  const double cpu_start = ThreadSeconds();
  for (std::int64_t step = 0; step < steps && !state.diverged() && !evorof::Interrupted(); ++step) {
    for (std::size_t k = 0; k < n; ++k) {
      const RunRobot& r = robots[k];
      const int robot = static_cast<int>(k);
      if (sine) {
        const double t = state.time();
        for (std::size_t j = 0; j < r.gait.joints.size(); ++j) {
          if (const auto& joint = r.gait.joints[j])
            state.actuators().SetJointTarget(RobotId{robot}, JointId{static_cast<int>(j)},
                                             joint->Target(t));
        }
      } else if (wheels) {
        DriveWheels(state.actuators(), RobotId{robot}, r.wheels, r.left, r.right);
      }
    }
    state.Step(s.dt);
    recorder.Observe(state);
    if (state.diverged()) break;
    for (std::size_t k = 0; k < n; ++k) {
      RunRobot& r = robots[k];
      const Eigen::Vector3d com = state.kinematics().CenterOfMass(RobotId{static_cast<int>(k)});
      r.path += (com.head<2>() - r.last).norm();
      r.last = com.head<2>();
    }
    if (csv) {
      csv->Number(state.time(), true);
      for (std::size_t k = 0; k < n; ++k) {
        const int robot = static_cast<int>(k);
        for (std::size_t j = 0; j < robots[k].model.joints.size(); ++j) {
          csv->Number(
              state.kinematics().JointPosition(RobotId{robot}, JointId{static_cast<int>(j)}),
              false);
        }
        const Eigen::Vector3d com = state.kinematics().CenterOfMass(RobotId{robot});
        csv->Number(com.x(), false);
        csv->Number(com.y(), false);
        csv->Number(com.z(), false);
      }
      csv->EndRow();
    }
  }
  const double cpu = ThreadSeconds() - cpu_start;
  if (csv) csv->Close();
  const render::RecordingSummary recording = recorder.Finish(state);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  for (const std::string& note : recording.notes) evorof::WriteStderr("robot3d: " + note + "\n");
  auto displacement = [&](std::size_t k) {
    const Eigen::Vector3d d =
        state.kinematics().CenterOfMass(RobotId{static_cast<int>(k)}) - robots[k].start;
    return std::isfinite(d.x() + d.y() + d.z()) ? nlohmann::json{d.x(), d.y(), d.z()}
                                                : nlohmann::json{nullptr, nullptr, nullptr};
  };
  const double minutes = state.time() / 60.0;
  std::int64_t collisions = 0;
  for (std::size_t k = 0; k < n; ++k) collisions += state.collisions(RobotId{static_cast<int>(k)});
  // the counts of the world: the sums over its robots (robots[k] has each one's own)
  std::size_t modules = 0, links = 0, bodies = 0, joints = 0;
  for (std::size_t k = 0; k < n; ++k) {
    modules += robots[k].model.modules.size();
    links += robots[k].model.links.size();
    bodies += robots[k].model.bodies.size();
    joints += robots[k].model.joints.size();
  }
  nlohmann::ordered_json summary;
  summary["command"] = bench ? "bench" : "run";
  summary["morphology"] = s.morphologies[0];
  summary["robot"] = robots[0].model.name;
  summary["modules"] = modules;
  summary["links"] = links;
  summary["bodies"] = bodies;
  summary["joints"] = joints;
  summary["controller"] = s.controller;
  summary["dt"] = s.dt;
  summary["engine"] = s.engine;
  summary["iterations"] = s.iterations;
  summary["seed"] = s.seed;
  summary["steps"] = state.steps();
  summary["sim_time"] = state.time();
  summary["wall_time"] = wall;
  if (recorder.active()) {
    summary["render_time"] = recording.render_seconds;
    summary["video_frames"] = recording.video_frames;
  }
  AddViewerSummary(summary, s.recording, recording);
  summary["steps_per_second"] = wall > 0 ? static_cast<double>(state.steps()) / wall : 0.0;
  summary["cpu_time"] = cpu;
  summary["cpu_steps_per_second"] = cpu > 0 ? static_cast<double>(state.steps()) / cpu : 0.0;
  summary["displacement"] = displacement(0);
  summary["collisions"] = collisions;
  summary["collisions_per_min"] = minutes > 0 ? static_cast<double>(collisions) / minutes : 0.0;
  summary["robots"] = nlohmann::json::array();
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t c = state.collisions(RobotId{static_cast<int>(k)});
    nlohmann::ordered_json r;
    r["morphology"] = s.morphologies[k];
    r["robot"] = robots[k].model.name;
    r["modules"] = robots[k].model.modules.size();
    r["bodies"] = robots[k].model.bodies.size();
    r["displacement"] = displacement(k);
    r["distance_m"] = robots[k].path;
    r["collisions"] = c;
    r["collisions_per_min"] = minutes > 0 ? static_cast<double>(c) / minutes : 0.0;
    summary["robots"].push_back(r);
  }
  if (evorof::Interrupted()) {
    summary["interrupted"] = true;
    char time[32];
    std::snprintf(time, sizeof(time), "%.4f", state.time());
    evorof::WriteStderr(std::string("robot3d: interrupted at t = ") + time + " s\n");
  }
  summary["diverged"] = state.diverged();
  if (state.diverged()) {
    summary["divergence"] = state.divergence();
    char time[32];
    std::snprintf(time, sizeof(time), "%.4f", state.time());
    evorof::WriteStderr("robot3d: " + s.morphologies[0] + ": simulation diverged at t = " + time +
                        " s: " + state.divergence() + "\n");
  }
  evorof::WriteStdout(summary.dump() + "\n");
  if (state.diverged()) return evorof::kExitDiverged;
  return evorof::Interrupted() ? evorof::InterruptedExitCode() : evorof::kExitOk;
}

std::vector<Eigen::Vector2d> SideBySide(const std::vector<const Model*>& models) {
  std::vector<Eigen::Vector2d> positions;
  double y = 0;
  for (std::size_t k = 0; k < models.size(); ++k) {
    positions.emplace_back(0.0, y);
    if (k + 1 < models.size()) {
      const MorphologyDescriptors d = Describe(*models[k]), next = Describe(*models[k + 1]);
      y -= 0.5 * (std::max(d.Get("bbox_x_m"), d.Get("bbox_y_m")) +
                  std::max(next.Get("bbox_x_m"), next.Get("bbox_y_m"))) +
           0.2;
    }
  }
  return positions;
}

namespace {

// the morphology of `robot3d check` loaded, compiled and (on an engine other than ODE) built
struct CheckedMorphology {
  RobotSpec spec;
  Model model;
};

CheckedMorphology LoadChecked(const std::string& morphology,
                              const std::vector<std::string>& packages, bool strict,
                              const std::string& engine) {
  CheckEngine(engine);
  CheckedMorphology checked;
  checked.spec = LoadUrdfFile(morphology, PackageOptions(packages, strict));
  checked.model = Compile(checked.spec);
  if (engine != "ode") {
    // the engine builds it (its own compiler may refuse what ODE takes)
    SimOptions options;
    options.physics.engine = engine;
    try {
      const State world(checked.model, options);
    } catch (const Error& e) {
      throw Error(SourceLocation{morphology, 0, "--engine " + engine}, e.what());
    }
  }
  return checked;
}

int FixedJoints(const RobotSpec& spec) {
  int fixed = 0;
  for (const JointSpec& j : spec.joints) fixed += j.type == JointType::kFixed ? 1 : 0;
  return fixed;
}

nlohmann::ordered_json CheckSummary(const std::string& morphology, const CheckedMorphology& checked,
                                    const std::string& engine) {
  const Model& model = checked.model;
  nlohmann::ordered_json summary;
  summary["command"] = "check";
  summary["morphology"] = morphology;
  summary["robot"] = model.name;
  summary["modules"] = model.modules.size();
  summary["links"] = model.links.size();
  summary["bodies"] = model.bodies.size();
  summary["joints"] = model.joints.size();
  summary["fixed_joints"] = FixedJoints(checked.spec);
  summary["ir_sensors"] = model.ir_sensors.size();
  summary["total_mass"] = model.total_mass;
  for (const auto& [name, value] : Describe(model).values) summary["descriptors"][name] = value;
  summary["engine"] = engine;
  summary["valid"] = true;
  return summary;
}

}  // namespace

std::string CheckSummaryJson(const std::string& morphology,
                             const std::vector<std::string>& packages, bool strict,
                             const std::string& engine) {
  return CheckSummary(morphology, LoadChecked(morphology, packages, strict, engine), engine).dump();
}

int Check(const std::string& morphology, const std::vector<std::string>& packages, bool strict,
          const std::string& engine) {
  const CheckedMorphology checked = LoadChecked(morphology, packages, strict, engine);
  const RobotSpec& spec = checked.spec;
  const Model& model = checked.model;
  std::map<std::string, int> types, joint_types;
  for (const ModelModule& m : model.modules) ++types[m.type];
  const int fixed = FixedJoints(spec);
  for (const JointSpec& j : spec.joints) ++joint_types[JointTypeName(j.type)];
  std::printf("robot '%s' from %s%s\n", model.name.c_str(), morphology.c_str(),
              spec.has_extensions ? "" : " (plain URDF: one module per link)");
  std::printf("modules: %zu\n", model.modules.size());
  for (const ModelModule& m : model.modules) {
    std::printf("  %s (%s): %zu links, %zu joints (%zu hinges, %zu wheels), %zu IR sensors, "
                "neighbours:",
                m.name.c_str(), m.type.c_str(), m.links.size(), m.joints.size(), m.hinges.size(),
                m.wheels.size(), m.ir_sensors.size());
    for (int n : m.neighbours) std::printf(" %s", model.modules[n].name.c_str());
    std::printf("\n");
  }
  std::printf("links: %zu (fused into %zu rigid bodies%s)\n", model.links.size(),
              model.bodies.size(), model.fixed_to_world ? ", fixed to the world" : ", floating");
  std::printf("joints: %zu moving, %d fixed;", model.joints.size(), fixed);
  for (const auto& [type, count] : joint_types) std::printf(" %s %d", type.c_str(), count);
  std::printf("\n");
  for (const ModelJoint& j : model.joints) {
    // a continuous joint (a wheel) has no position limits to show
    const std::string limits =
        j.type != JointType::kContinuous
            ? "limits [" + FormatNumber(j.lower) + ", " + FormatNumber(j.upper) + "]"
            : std::string("no position limits");
    std::string rollers;
    for (const ModelGeom& g : model.collisions)
      if (g.rollers && g.link == j.child_link)
        rollers = ", rollers at " + FormatNumber(g.rollers->angle) + " rad (friction ratio " +
                  FormatNumber(g.rollers->friction_ratio) + ")";
    std::printf("  %s (%s) %s effort %g velocity %g kp %g, %s-controlled%s\n", j.name.c_str(),
                JointTypeName(j.type), limits.c_str(), j.effort, j.velocity, j.kp,
                JointControlName(j.control), rollers.c_str());
  }
  std::printf("sensors: %zu IR, %zu hinge angle/velocity, %zu IMU, %zu touch, %zu position\n",
              model.ir_sensors.size(), model.joints.size(), model.modules.size(),
              model.modules.size(), model.modules.size());
  std::printf("geoms: %zu collision, %zu visual\n", model.collisions.size(), model.visuals.size());
  std::printf("total mass: %.6g kg\n", model.total_mass);
  const MorphologyDescriptors descriptors = Describe(model);
  std::printf("descriptors:\n");
  for (const auto& [name, value] : descriptors.values)
    std::printf("  %-16s %.6g\n", name.c_str(), value);
  std::printf("%s\n", CheckSummary(morphology, checked, engine).dump().c_str());
  evorof::CheckStdout();
  return evorof::kExitOk;
}

int Export(const ExportSettings& s) {
  if (s.mjcf.empty())
    throw Error(SourceLocation{"command line", 0, "--mjcf"}, "give the output file");
  std::vector<std::string> inputs{s.morphology, s.arena};
  evorof::CheckNotAnInput(s.mjcf, "--mjcf", inputs);
  const Model model = LoadModel(s.morphology, PackageOptions(s.packages, s.strict));
  MjcfWorld world;
  if (!s.arena.empty()) world.options.arena = LoadArenaFile(s.arena);
  // where a run puts it: at the arena's first spawn line, else resting on the ground at the
  // origin (fixed robots where they are)
  RobotPlacement placement{&model, Eigen::Vector3d::Zero(), 0.0};
  if (!world.options.arena.spawns.empty()) {
    try {
      placement = RobotPlacement::At(model, world.options.arena.spawns.front(),
                                     world.options.spawn_clearance, world.options.arena.terrain);
    } catch (const Error& e) {
      throw Error(SourceLocation{s.arena, world.options.arena.spawns.front().line, "spawn"},
                  e.what());
    }
  } else if (!model.fixed_to_world) {
    placement = RobotPlacement::OnGround(model, 0, 0, 0, world.options.spawn_clearance,
                                         world.options.arena.terrain);
  }
  world.robots.push_back(placement);
  // the terrain's elevation beside the document: OUT.xml refers to OUT.hfield
  const std::filesystem::path mjcf_path(s.mjcf);
  world.terrain_file = mjcf_path.stem().string() + ".hfield";
  const std::vector<MjcfFile> files = MjcfFiles(world);
  const std::string text = WriteMjcf(world);
#ifdef ROBOT3D_HAS_MUJOCO
  // what MuJoCo's own compiler refuses is not written
  if (const MjcfReport report = LoadMjcfReport(text, files); !report.error.empty()) {
    throw Error(SourceLocation{s.morphology, 0, "export"},
                "MuJoCo does not load its MJCF: " + evorof::PrintableExcerpt(report.error, 300));
  }
#endif
  for (const MjcfFile& file : files) {
    const std::string path = (mjcf_path.parent_path() / file.name).string();
    evorof::CheckNotAnInput(path, "--mjcf", inputs);
    if (mjcf_path.filename() == file.name)
      throw Error(SourceLocation{"command line", 0, "--mjcf"},
                  "'" + evorof::PrintableExcerpt(s.mjcf, 200) +
                      "' is the name of the terrain's elevation file: give the MJCF file the "
                      "extension .xml");
    evorof::WriteFileAtomically(path, file.bytes);
  }
  evorof::WriteFileAtomically(s.mjcf, text);
  nlohmann::ordered_json summary;
  summary["command"] = "export";
  summary["morphology"] = s.morphology;
  summary["mjcf"] = s.mjcf;
  if (!files.empty()) summary["terrain"] = (mjcf_path.parent_path() / files[0].name).string();
  summary["bodies"] = model.bodies.size();
  summary["joints"] = model.joints.size();
  summary["geoms"] = model.collisions.size();
  std::printf("%s\n", summary.dump().c_str());
  evorof::CheckStdout();
  return evorof::kExitOk;
}

}  // namespace robot3d::app
