// The Python module robot3d (docs/python.md): morphologies, worlds of one or several robots
// stepped in C++, their state as numpy arrays, commands, frames and videos. Every bad input is a
// robot3d.Error carrying the library's one-line message; nothing here writes to the terminal
// or ends the process (URDF warnings go to Python's `warnings`, ODE's failures are exceptions).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot3d/actuation/wheels.h"
#include "robot3d/app/commands.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "robot3d/render/camera.h"
#include "robot3d/render/renderer.h"
#include "robot3d/render/scene.h"
#include "robot3d/render/state_scene.h"
#include "robot3d/render/video_writer.h"
#include "robot3d/sim/state.h"

namespace py = pybind11;

namespace robot3d::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// URDF warnings: Python's warnings.warn (a filter may turn them into errors, or hide them)
void WarnInPython(const std::string& line) {
  py::gil_scoped_acquire gil;
  if (PyErr_WarnEx(PyExc_UserWarning, line.c_str(), 1) < 0) throw py::error_already_set();
}

LoadOptions PythonLoadOptions(bool strict) {
  LoadOptions options;
  options.strict = strict;
  options.warn = WarnInPython;
  return options;
}

// a compiled morphology, shared by the worlds built from it (a world keeps its models alive)
struct PyModel {
  std::shared_ptr<const Model> model;
};

PyModel LoadPyModel(const std::string& path, bool strict) {
  return {std::make_shared<const Model>(LoadModel(path, PythonLoadOptions(strict)))};
}

// a (rows, columns) float64 array filled by fill(row, pointer to the row)
template <class Fill>
py::array_t<double> Rows(int rows, int columns, Fill fill) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(columns)});
  double* data = out.mutable_data();
  for (int r = 0; r < rows; ++r) fill(r, data + static_cast<std::ptrdiff_t>(r) * columns);
  return out;
}

template <class Value>
py::array_t<double> Column(int rows, Value value) {
  py::array_t<double> out(static_cast<py::ssize_t>(rows));
  double* data = out.mutable_data();
  for (int r = 0; r < rows; ++r) data[r] = value(r);
  return out;
}

// "(2, 3)"
std::string ShapeText(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t k = 0; k < array.ndim(); ++k)
    text += (k ? ", " : "") + std::to_string(array.shape(k));
  return text + (array.ndim() == 1 ? ",)" : ")");
}

// one value per joint of `model`, finite, as a (joints,) array: `what` names it in errors
std::vector<double> PerJoint(const Array& values, const Model& model, const char* what) {
  const py::ssize_t joints = static_cast<py::ssize_t>(model.joints.size());
  if (values.ndim() != 1 || values.shape(0) != joints)
    throw Error(SourceLocation{model.file, 0, what},
                "expected an array of shape (" + std::to_string(joints) +
                    ",), one per joint, got shape " + ShapeText(values));
  std::vector<double> out(values.data(), values.data() + joints);
  for (std::size_t j = 0; j < out.size(); ++j)
    if (!std::isfinite(out[j]))
      throw Error(SourceLocation{model.file, 0, what},
                  "non-finite value for joint '" + model.joints[j].name + "'");
  return out;
}

class PyWorld {
 public:
  PyWorld(std::vector<PyModel> models, const std::string& arena, std::uint64_t seed,
          const std::string& engine, double dt,
          std::optional<std::vector<std::vector<double>>> positions,
          std::optional<std::vector<double>> headings)
      : dt_(dt) {
    if (models.empty()) throw Error("World(): give at least one morphology");
    if (!(dt > 0 && std::isfinite(dt)))
      throw Error(SourceLocation{"World()", 0, "dt"}, "the time step must be finite and > 0 s");
    SimOptions options;
    options.seed = seed;
    options.physics.engine = engine;
    if (!arena.empty()) options.arena = LoadArenaFile(arena);
    const std::size_t n = models.size();
    if (positions && positions->size() != n)
      throw Error(SourceLocation{"World()", 0, "positions"},
                  "give one position per robot (" + std::to_string(n) + ")");
    if (headings && headings->size() != n)
      throw Error(SourceLocation{"World()", 0, "headings"},
                  "give one heading per robot (" + std::to_string(n) + ")");
    for (const PyModel& m : models) models_.push_back(m.model);
    if (n == 1 && !positions && !headings) {
      state_ = std::make_unique<State>(*models_[0], options);
    } else {
      // unplaced robots as `robot3d run` places them: the arena's spawn lines, else side by
      // side along -y, resting on the ground
      std::vector<const Model*> raw;
      for (const auto& m : models_) raw.push_back(m.get());
      const std::vector<Eigen::Vector2d> side_by_side = app::SideBySide(raw);
      std::vector<RobotPlacement> placements;
      for (std::size_t r = 0; r < n; ++r) {
        SpawnPose pose = ArenaSpawn(options.arena, r, *models_[r], side_by_side[r]);
        if (positions) {
          const std::vector<double>& p = (*positions)[r];
          if (p.size() != 2 && p.size() != 3)
            throw Error(SourceLocation{"World()", 0, "positions"},
                        "a position is [x, y] (resting on the ground) or [x, y, z] (m)");
          pose.position = {p[0], p[1], p.size() == 3 ? p[2] : 0.0};
          pose.on_ground = p.size() == 2;
        }
        if (headings) pose.heading_rad = (*headings)[r];
        placements.push_back(
            RobotPlacement::At(*models_[r], pose, options.spawn_clearance, options.arena.terrain));
      }
      state_ = std::make_unique<State>(std::move(placements), options);
    }
  }

  State& state() { return *state_; }
  const State& state() const { return *state_; }
  double dt() const { return dt_; }
  RobotId Robot(int robot) const {
    CheckId(RobotId{robot}, static_cast<std::size_t>(state_->robots()), "the world");
    return RobotId{robot};
  }
  const Model& model(int robot) const { return state_->model(Robot(robot)); }

  // the GIL released, taken back every kSignalCheckSteps steps to see Ctrl-C (KeyboardInterrupt)
  void Step(long long steps) {
    if (steps < 0) throw Error(SourceLocation{"step()", 0, "n"}, "the step count must be >= 0");
    for (long long done = 0; done < steps && !state_->diverged();) {
      const long long chunk = std::min(steps - done, kSignalCheckSteps);
      {
        py::gil_scoped_release release;
        for (long long k = 0; k < chunk && !state_->diverged(); ++k) state_->Step(dt_);
      }
      done += chunk;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }
  static constexpr long long kSignalCheckSteps = 10000;

  void SetJointTargets(const Array& targets, int robot) {
    const RobotId id = Robot(robot);
    const std::vector<double> values = PerJoint(targets, model(robot), "joint targets");
    for (std::size_t j = 0; j < values.size(); ++j)
      state_->actuators().SetJointTarget(id, JointId{static_cast<int>(j)}, values[j]);
  }

  void SetJointVelocities(const Array& velocities, int robot) {
    const RobotId id = Robot(robot);
    const std::vector<double> values = PerJoint(velocities, model(robot), "joint velocities");
    for (std::size_t j = 0; j < values.size(); ++j)
      state_->actuators().SetJointVelocity(id, JointId{static_cast<int>(j)}, values[j]);
  }

  void SetWheelSpeeds(double left, double right, int robot) {
    const RobotId id = Robot(robot);
    if (!std::isfinite(left) || !std::isfinite(right))
      throw Error(SourceLocation{model(robot).file, 0, "wheel speeds"}, "non-finite wheel speed");
    const WheelSet wheels = FindWheels(model(robot));
    if (wheels.wheels.empty())
      throw Error(SourceLocation{model(robot).file, 0, "wheel speeds"},
                  "the robot has no drive wheels");
    DriveWheels(state_->actuators(), id, wheels, left, right);
  }

  py::array_t<std::uint8_t> Render(int width, int height, const std::string& camera) {
    const render::ImageSize size{width, height};
    render::ValidateImageSize(size, "render() size");
    if (!renderer_) renderer_ = std::make_unique<render::Renderer>();
    render::CameraOptions options;
    options.mode = render::ParseCameraMode(camera);
    if (!camera_ || camera_->options().mode != options.mode) camera_.emplace(options);
    render::Scene scene;
    builder_.Build(*state_, scene);
    const render::CameraView view =
        camera_->Update(state_->time(), state_->kinematics().CenterOfMass(RobotId{0}),
                        render::OrganismExtent(scene).radius);
    renderer_->RenderInto(scene, view, size, frame_);
    py::array_t<std::uint8_t> out({height, width, 3});
    std::copy(frame_.data(), frame_.data() + frame_.byte_size(), out.mutable_data());
    return out;
  }

 private:
  double dt_;
  std::vector<std::shared_ptr<const Model>> models_;  // before state_: it outlives the world
  std::unique_ptr<State> state_;
  std::unique_ptr<render::Renderer> renderer_;
  render::StateSceneBuilder builder_;
  std::optional<render::Camera> camera_;
  render::Image frame_;
};

// a video file written frame by frame from (height, width, 3) uint8 arrays
class PyVideo {
 public:
  PyVideo(const std::string& path, int width, int height, double fps) : size_{width, height} {
    render::VideoOptions options;
    options.fps = fps;
    writer_ = std::make_unique<render::VideoWriter>(path, size_, options);
  }
  void Write(const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& frame) {
    if (!writer_) throw Error("Video.write(): the video is closed");
    if (frame.ndim() != 3 || frame.shape(0) != size_.height || frame.shape(1) != size_.width ||
        frame.shape(2) != 3)
      throw Error(SourceLocation{"Video.write()", 0, "frame"},
                  "expected a uint8 array of shape (" + std::to_string(size_.height) + ", " +
                      std::to_string(size_.width) + ", 3)");
    render::Image image(size_.width, size_.height);
    std::copy(frame.data(), frame.data() + image.byte_size(), image.data());
    writer_->Write(image);
  }
  void Close() {
    if (!writer_) return;
    std::unique_ptr<render::VideoWriter> writer = std::move(writer_);
    writer->Close();
  }

 private:
  render::ImageSize size_;
  std::unique_ptr<render::VideoWriter> writer_;
};

std::vector<std::string> JointNames(const Model& model) {
  std::vector<std::string> names;
  for (const ModelJoint& j : model.joints) names.push_back(j.name);
  return names;
}

std::vector<std::string> ModuleNames(const Model& model) {
  std::vector<std::string> names;
  for (const ModelModule& m : model.modules) names.push_back(m.name);
  return names;
}

}  // namespace
}  // namespace robot3d::python

PYBIND11_MODULE(_robot3d, m) {
  using namespace robot3d;
  using namespace robot3d::python;
  m.doc() = "robot3d: modular robot organisms simulated in C++ (docs/python.md)";
  SetDefaultWarn(WarnInPython);  // loads the module makes without its own warn (arenas' models)
  static py::exception<evorof::Error> error(m, "Error");
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const evorof::Error& e) {  // robot3d::Error too
      error(e.what());
    }
  });

  py::class_<PyModel>(m, "Model",
                      "A compiled morphology (URDF), shared by the worlds built from it")
      .def(py::init(&LoadPyModel), py::arg("path"), py::arg("strict") = false,
           "Loads and compiles a URDF; strict: unknown elements and missing visual meshes are "
           "errors, not warnings")
      .def_property_readonly("name", [](const PyModel& p) { return p.model->name; })
      .def_property_readonly("file", [](const PyModel& p) { return p.model->file; })
      .def_property_readonly(
          "joints", [](const PyModel& p) { return JointNames(*p.model); },
          "names of the moving joints, in the order of every joint array")
      .def_property_readonly(
          "modules", [](const PyModel& p) { return ModuleNames(*p.model); },
          "names of the modules, in the order of every module array")
      .def_property_readonly("ir_sensors",
                             [](const PyModel& p) {
                               std::vector<std::string> names;
                               for (const ModelIrSensor& s : p.model->ir_sensors)
                                 names.push_back(s.name);
                               return names;
                             })
      .def_property_readonly(
          "mass", [](const PyModel& p) { return p.model->total_mass; }, "kg");

  py::class_<PyWorld>(m, "World", "A world of one or several robots, stepped in C++")
      .def(py::init([](py::object morphologies, const std::string& arena, std::uint64_t seed,
                       const std::string& engine, double dt,
                       std::optional<std::vector<std::vector<double>>> positions,
                       std::optional<std::vector<double>> headings, bool strict) {
             std::vector<PyModel> models;
             auto add = [&](py::handle item) {
               if (py::isinstance<PyModel>(item))
                 models.push_back(item.cast<PyModel>());
               else
                 models.push_back(LoadPyModel(py::str(item).cast<std::string>(), strict));
             };
             if (py::isinstance<py::str>(morphologies) || py::isinstance<PyModel>(morphologies) ||
                 py::hasattr(morphologies, "__fspath__"))
               add(morphologies);
             else
               for (py::handle item : morphologies) add(item);
             return new PyWorld(std::move(models), arena, seed, engine, dt, positions, headings);
           }),
           py::arg("morphologies"), py::arg("arena") = "", py::arg("seed") = 1,
           py::arg("engine") = "ode", py::arg("dt") = 0.005, py::arg("positions") = py::none(),
           py::arg("headings") = py::none(), py::arg("strict") = false)
      .def_property_readonly("robots", [](const PyWorld& w) { return w.state().robots(); })
      .def_property_readonly(
          "time", [](const PyWorld& w) { return w.state().time(); }, "s")
      .def_property_readonly("steps", [](const PyWorld& w) { return w.state().steps(); })
      .def_property_readonly("dt", &PyWorld::dt, "s per step")
      .def_property_readonly("engine", [](const PyWorld& w) { return w.state().engine_name(); })
      .def_property_readonly("diverged", [](const PyWorld& w) { return w.state().diverged(); })
      .def_property_readonly("divergence", [](const PyWorld& w) { return w.state().divergence(); })
      .def("step", &PyWorld::Step, py::arg("n") = 1,
           "n physics steps of dt in C++ (the GIL released); stops early once diverged")
      .def("reset", [](PyWorld& w) { w.state().Reset(); })
      .def(
          "begin_tick", [](PyWorld& w) { w.state().BeginControlTick(); },
          "starts a control tick: messages due delivered, IR rays cast")
      .def("cast_ir", [](PyWorld& w) { w.state().UpdateIrSensors(); })
      .def(
          "joint_names", [](const PyWorld& w, int robot) { return JointNames(w.model(robot)); },
          py::arg("robot") = 0)
      .def(
          "module_names", [](const PyWorld& w, int robot) { return ModuleNames(w.model(robot)); },
          py::arg("robot") = 0)
      .def(
          "joint_positions",
          [](const PyWorld& w, int robot) {
            const RobotId id = w.Robot(robot);
            return Column(static_cast<int>(w.model(robot).joints.size()), [&](int j) {
              return w.state().kinematics().JointPosition(id, JointId{j});
            });
          },
          py::arg("robot") = 0, "(joints,) rad (hinges) or m (sliders)")
      .def(
          "joint_velocities",
          [](const PyWorld& w, int robot) {
            const RobotId id = w.Robot(robot);
            return Column(static_cast<int>(w.model(robot).joints.size()), [&](int j) {
              return w.state().kinematics().JointVelocity(id, JointId{j});
            });
          },
          py::arg("robot") = 0, "(joints,) rad/s or m/s")
      .def(
          "module_poses",
          [](const PyWorld& w, int robot) {
            const RobotId id = w.Robot(robot);
            const Model& model = w.model(robot);
            return Rows(static_cast<int>(model.modules.size()), 7, [&](int k, double* row) {
              const Eigen::Isometry3d pose = w.state().kinematics().LinkPose(
                  id, LinkId{model.modules[static_cast<std::size_t>(k)].main_link});
              const Eigen::Quaterniond q(pose.linear());
              const double values[7] = {pose.translation().x(),
                                        pose.translation().y(),
                                        pose.translation().z(),
                                        q.w(),
                                        q.x(),
                                        q.y(),
                                        q.z()};
              std::copy(values, values + 7, row);
            });
          },
          py::arg("robot") = 0,
          "(modules, 7): each module's main link in the world, x y z (m) and the unit "
          "quaternion w x y z")
      .def(
          "center_of_mass",
          [](const PyWorld& w, int robot) {
            const Eigen::Vector3d c = w.state().kinematics().CenterOfMass(w.Robot(robot));
            return Column(3, [&](int k) { return c[k]; });
          },
          py::arg("robot") = 0, "(3,) m, world")
      .def(
          "imu",
          [](const PyWorld& w, int robot) {
            const RobotId id = w.Robot(robot);
            const int modules = static_cast<int>(w.model(robot).modules.size());
            std::vector<ImuReading> readings;
            for (int k = 0; k < modules; ++k)
              readings.push_back(w.state().sensors().Imu(id, ModuleId{k}));
            py::dict out;
            out["orientation"] = Rows(modules, 4, [&](int k, double* row) {
              const Eigen::Quaterniond& q = readings[static_cast<std::size_t>(k)].orientation;
              row[0] = q.w(), row[1] = q.x(), row[2] = q.y(), row[3] = q.z();
            });
            out["angular_velocity"] = Rows(modules, 3, [&](int k, double* row) {
              const Eigen::Vector3d& v = readings[static_cast<std::size_t>(k)].angular_velocity;
              row[0] = v.x(), row[1] = v.y(), row[2] = v.z();
            });
            out["linear_velocity"] = Rows(modules, 3, [&](int k, double* row) {
              const Eigen::Vector3d& v = readings[static_cast<std::size_t>(k)].linear_velocity;
              row[0] = v.x(), row[1] = v.y(), row[2] = v.z();
            });
            return out;
          },
          py::arg("robot") = 0,
          "per module: orientation (modules, 4) w x y z of the link frame in the world, "
          "angular_velocity (modules, 3) rad/s in the link frame, linear_velocity (modules, 3) "
          "m/s in the world")
      .def(
          "touch",
          [](const PyWorld& w, int robot) {
            const RobotId id = w.Robot(robot);
            const int modules = static_cast<int>(w.model(robot).modules.size());
            py::array_t<bool> out(modules);
            for (int k = 0; k < modules; ++k)
              out.mutable_data()[k] = w.state().sensors().Touching(id, ModuleId{k});
            return out;
          },
          py::arg("robot") = 0, "(modules,) bool: touched something in the last step")
      .def(
          "ir",
          [](const PyWorld& w, int robot) {
            const RobotId id = w.Robot(robot);
            return Column(static_cast<int>(w.model(robot).ir_sensors.size()),
                          [&](int s) { return w.state().sensors().IrDistance(id, SensorId{s}); });
          },
          py::arg("robot") = 0, "(sensors,) m in [0, range] from the last cast_ir()/begin_tick()")
      .def(
          "broadcast",
          [](PyWorld& w, int module, const Array& payload, int robot) {
            if (payload.ndim() != 1 || payload.shape(0) != kMessageFloats)
              throw Error(SourceLocation{"broadcast()", 0, "payload"},
                          "expected an array of shape (" + std::to_string(kMessageFloats) +
                              ",), got shape " + ShapeText(payload));
            MessagePayload data{};
            for (int k = 0; k < kMessageFloats; ++k)
              data[static_cast<std::size_t>(k)] = static_cast<float>(payload.data()[k]);
            w.state().bus(w.Robot(robot)).Broadcast(ModuleId{module}, data);
          },
          py::arg("module"), py::arg("payload"), py::arg("robot") = 0,
          "sends the (4,) payload to every neighbour of the module, delivered at a later tick")
      .def(
          "inbox",
          [](const PyWorld& w, int module, int robot) {
            const auto messages = w.state().bus(w.Robot(robot)).Inbox(ModuleId{module});
            return Rows(static_cast<int>(messages.size()), 1 + kMessageFloats,
                        [&](int k, double* row) {
                          const Message& message = messages[static_cast<std::size_t>(k)];
                          row[0] = message.from;
                          for (int f = 0; f < kMessageFloats; ++f)
                            row[1 + f] = message.data[static_cast<std::size_t>(f)];
                        });
          },
          py::arg("module"), py::arg("robot") = 0,
          "(messages, 5): the sending module, then the 4 floats, of this tick's messages")
      .def("set_joint_targets", &PyWorld::SetJointTargets, py::arg("targets"), py::arg("robot") = 0,
           "servo every joint to its (joints,) target, rad or m")
      .def("set_joint_velocities", &PyWorld::SetJointVelocities, py::arg("velocities"),
           py::arg("robot") = 0, "drive every joint at its (joints,) velocity, rad/s or m/s")
      .def("set_wheel_speeds", &PyWorld::SetWheelSpeeds, py::arg("left"), py::arg("right"),
           py::arg("robot") = 0, "the drive wheels' speeds, rad/s, forward positive")
      .def("render", &PyWorld::Render, py::arg("width") = 640, py::arg("height") = 480,
           py::arg("camera") = "follow",
           "an off-screen frame as a (height, width, 3) uint8 array (camera follow, fixed, top "
           "or orbit)");

  py::class_<PyVideo>(m, "Video", "An H.264 video written through ffmpeg, frame by frame")
      .def(py::init<const std::string&, int, int, double>(), py::arg("path"), py::arg("width"),
           py::arg("height"), py::arg("fps") = 30.0)
      .def("write", &PyVideo::Write, py::arg("frame"), "a (height, width, 3) uint8 frame")
      .def("close", &PyVideo::Close)
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](PyVideo& v, py::object, py::object, py::object) { v.Close(); });

  m.def(
      "check_json",
      [](const std::string& path, bool strict, const std::string& engine) {
        return app::CheckSummaryJson(path, {}, strict, engine);
      },
      py::arg("path"), py::arg("strict") = false, py::arg("engine") = "ode",
      "the summary JSON of `robot3d check PATH` (robot3d.check gives it as a dict)");
}
