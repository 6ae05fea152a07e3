// The Python module evorof (docs/python.md): experiment files run, resumed and read back as
// `evorof run` runs them (the same run directory, the same fitness.csv for a seed), progress
// through a callback, saved controllers stepped in one's own loop. Every bad input is an
// evorof.Error carrying the library's one-line message; nothing here writes to the terminal,
// catches a signal or ends the process (Ctrl-C stops a run at the end of a generation as a
// KeyboardInterrupt).
//
// The module sits above both libraries as build/bin/evorof does (experiments/app/): it
// registers the experiments' environments, so an organism experiment runs from Python too.

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <spdlog/sinks/base_sink.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "evorof/app/commands.h"
#include "evorof/common/error.h"
#include "evorof/common/files.h"
#include "evorof/common/log.h"
#include "evorof/control/evolvable.h"
#include "evorof/engine/engine.h"
#include "evorof/fitness/fitness.h"
#include "evorof/wrapper/environment.h"
#include "experiments/environments.h"
#include "experiments/locomotion/organism_environment.h"
#include "experiments/locomotion/organism_world.h"
#include "robot3d/model/urdf_loader.h"

namespace py = pybind11;

namespace evorof::python {
namespace {

// the loggers' lines to Python's logging: logger "evorof.MODULE" ("evorof.engine"), the level
// mapped (trace: 5), so that Python's logging configuration decides what is shown and where
class PythonLogSink final : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& message) override {
    if (!Py_IsInitialized()) return;
    static constexpr int kLevels[] = {5, 10, 20, 30, 40, 50, 0};  // trace .. critical, off
    py::gil_scoped_acquire gil;
    try {
      py::module_::import("logging")
          .attr("getLogger")("evorof." +
                             std::string(message.logger_name.begin(), message.logger_name.end()))
          .attr("log")(kLevels[static_cast<int>(message.level)],
                       std::string(message.payload.begin(), message.payload.end()));
    } catch (py::error_already_set& e) {
      e.discard_as_unraisable("evorof logging");  // a failing handler stops no run
    }
  }
  void flush_() override {}
};

// a run of `options` with the GIL released; `progress` (a Python callable or None) is called
// after every generation with a dict of its statistics, and Ctrl-C pressed meanwhile raises
// KeyboardInterrupt there (the run's summary then records the error)
py::tuple Run(RunOptions options, py::object progress) {
  RegisterExperimentEnvironments();
  options.terminal = false;
  options.quiet = true;
  options.progress = [progress](const GenerationStats& stats) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (progress.is_none()) return;
    py::dict values;
    values["generation"] = stats.generation;
    values["evaluations"] = stats.evaluations;
    values["best"] = stats.best;
    values["island_mean"] = stats.island_mean;
    values["island_best"] = stats.island_best;
    values["evaluations_per_second"] = stats.evaluations_per_second;
    progress(values);
  };
  RunOutcome outcome;
  {
    py::gil_scoped_release release;
    outcome = RunExperiment(options);
  }
  return py::make_tuple(outcome.exit_code, outcome.summary, outcome.message);
}

// a running brain of a controller: a saved one's, or an agent's during an episode
class PyBrain {
 public:
  explicit PyBrain(const Evolvable& controller)
      : brain_(controller.MakeBrain()),
        shape_(controller.shape()),
        keeps_time_(controller.keeps_time()),
        type_(controller.type()) {
    outputs_.assign(static_cast<std::size_t>(shape_.outputs), 0.0);
  }
  void Reset() { brain_->Reset(); }
  py::array_t<double> Step(
      const py::array_t<double, py::array::c_style | py::array::forcecast>& inputs, double dt) {
    const int n = shape_.inputs;
    if (inputs.ndim() != 1 || inputs.shape(0) != n)
      throw Error(SourceLocation{"step()", 0, "inputs"},
                  "expected an array of shape (" + std::to_string(n) + ",), one per input");
    for (int k = 0; k < n; ++k)
      if (!std::isfinite(inputs.data()[k]))
        throw Error(SourceLocation{"step()", 0, "inputs"}, "non-finite input " + std::to_string(k));
    if (!(std::isfinite(dt) && dt >= 0))
      throw Error(SourceLocation{"step()", 0, "dt"}, "must be a finite time >= 0 s");
    if (keeps_time_ && dt == 0)
      throw Error(SourceLocation{"step()", 0, "dt"},
                  "a '" + type_ + "' controller keeps time: give the control tick");
    brain_->Step(dt, std::span<const double>(inputs.data(), static_cast<std::size_t>(n)), outputs_);
    py::array_t<double> out(static_cast<py::ssize_t>(outputs_.size()));
    std::copy(outputs_.begin(), outputs_.end(), out.mutable_data());
    return out;
  }

 private:
  std::unique_ptr<Brain> brain_;
  ControllerShape shape_;
  bool keeps_time_;
  std::string type_;
  std::vector<double> outputs_;
};

// a saved controller (a genome file) and one running brain of it
class PyController {
 public:
  explicit PyController(const std::string& path)
      : controller_(ControllerFactory::Instance().Load(ReadFile(path), path)),
        brain_(*controller_) {}
  std::string type() const { return controller_->type(); }
  int inputs() const { return controller_->shape().inputs; }
  int outputs() const { return controller_->shape().outputs; }
  bool keeps_time() const { return controller_->keeps_time(); }
  std::string genome() const { return controller_->Serialize(); }
  PyBrain& brain() { return brain_; }

 private:
  std::unique_ptr<Evolvable> controller_;
  PyBrain brain_;
};

// an evolved organism (best/organism.json) in its world, stepped tick by tick in one's own
// loop as docs/locomotion.md's C++ program steps it
class PyOrganism {
 public:
  explicit PyOrganism(const std::string& path) {
    const nlohmann::json organism = nlohmann::json::parse(ReadFile(path), nullptr, false);
    if (organism.is_discarded()) throw Error(SourceLocation{path, 0, ""}, "not JSON");
    settings_ = locomotion::ReadOrganismFile(organism, path, &controllers_);
    world_ =
        std::make_unique<locomotion::OrganismWorld>(settings_.world, settings_.fitness_options());
    Reset();
  }
  /// back to the spawn pose at t = 0 with fresh brains (a failed module stays failed)
  void Reset() {
    world_->Reset();
    if (settings_.failure_module >= 0) world_->FailModule(settings_.failure_module);
    brains_.clear();
    modules_.clear();
    for (const auto& controller : controllers_) {
      brains_.push_back(controller ? controller->MakeBrain() : nullptr);
      modules_.push_back(brains_.back().get());
    }
    start_ = world_->state().kinematics().CenterOfMass(robot3d::RobotId{0});
  }
  // the GIL released, taken back every 1000 ticks to see Ctrl-C (KeyboardInterrupt)
  void Tick(long long ticks) {
    if (ticks < 0) throw Error(SourceLocation{"tick()", 0, "n"}, "the tick count must be >= 0");
    for (long long done = 0; done < ticks && !world_->state().diverged();) {
      const long long chunk = std::min(ticks - done, 1000LL);
      {
        py::gil_scoped_release release;
        for (long long k = 0; k < chunk && !world_->state().diverged(); ++k) world_->Tick(modules_);
      }
      done += chunk;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }
  const robot3d::State& state() const { return world_->state(); }
  int window_ticks() const { return settings_.ticks; }
  double tick_s() const { return world_->tick_s(); }
  int modules() const { return world_->modules(); }
  double Displacement() const {
    return world_->Project(state().kinematics().CenterOfMass(robot3d::RobotId{0}) - start_);
  }
  py::array_t<double> CenterOfMass() const {
    const Eigen::Vector3d c = state().kinematics().CenterOfMass(robot3d::RobotId{0});
    py::array_t<double> out(3);
    std::copy(c.data(), c.data() + 3, out.mutable_data());
    return out;
  }
  py::array_t<double> JointPositions() const {
    const int joints = static_cast<int>(world_->model().joints.size());
    py::array_t<double> out(joints);
    for (int j = 0; j < joints; ++j)
      out.mutable_data()[j] =
          state().kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{j});
    return out;
  }

 private:
  locomotion::OrganismSettings settings_;
  std::vector<std::unique_ptr<Evolvable>> controllers_;  // one per module (null: none)
  std::unique_ptr<locomotion::OrganismWorld> world_;
  std::vector<std::unique_ptr<Brain>> brains_;
  std::vector<Brain*> modules_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
};

// one agent's controller during an episode of a Python environment: it makes brains (valid
// only while the episode runs)
struct PyAgent {
  const Evolvable* controller = nullptr;
  const Evolvable& Checked() const {
    if (!controller) throw Error("Agent: its episode has ended");
    return *controller;
  }
};

// where a Python environment's record is wrong: its type and the episode's method
SourceLocation RecordPlace(const std::string& type, const std::string& key) {
  return SourceLocation{"environment '" + type + "'", 0,
                        key.empty() ? "episode()" : "episode(): " + key};
}

// a record as a Python environment returns it: a dict of the EpisodeRecord's fields
EpisodeRecord ToRecord(py::handle item, const std::string& type,
                       const std::vector<std::string>& metric_names) {
  if (!py::isinstance<py::dict>(item))
    throw Error(RecordPlace(type, ""),
                "a record is a dict (reported, errors, success, steps, "
                "max_steps, took_part, damping_sum, metrics)");
  EpisodeRecord record;
  for (auto [key_handle, value] : item.cast<py::dict>()) {
    const std::string key = py::str(key_handle);
    auto number = [&] {
      const double v = value.cast<double>();
      if (!std::isfinite(v) && key != "reported")
        throw Error(RecordPlace(type, key), "non-finite value");
      return v;
    };
    try {
      if (key == "reported")
        record.reported = number();
      else if (key == "damping_sum")
        record.damping_sum = number();
      else if (key == "steps")
        record.steps = value.cast<long>();
      else if (key == "max_steps")
        record.max_steps = value.cast<long>();
      else if (key == "success")
        record.success = value.cast<bool>();
      else if (key == "took_part")
        record.took_part = value.cast<bool>();
      else if (key == "errors")
        record.errors = value.cast<std::vector<double>>();
      else if (key == "metrics") {
        const auto metrics = value.cast<std::map<std::string, double>>();
        for (const std::string& name : metric_names) {
          const auto found = metrics.find(name);
          if (found == metrics.end())
            throw Error(RecordPlace(type, "metrics"), "no metric '" + name + "'");
          record.metrics.push_back({name, found->second});
        }
        if (metrics.size() != metric_names.size())
          throw Error(RecordPlace(type, "metrics"), "a metric not in metric_names()");
      } else {
        throw Error(
            RecordPlace(type, key),
            "unknown record key" + DidYouMean(key, {"reported", "damping_sum", "steps", "max_steps",
                                                    "success", "took_part", "errors", "metrics"}));
      }
    } catch (const py::cast_error&) {
      throw Error(RecordPlace(type, key),
                  "wrong type: " + std::string(py::str(py::type::of(value).attr("__name__"))));
    }
  }
  if (record.metrics.empty() && !metric_names.empty())
    throw Error(RecordPlace(type, "metrics"), "missing: the environment names metrics");
  return record;
}

// an environment written in Python, run in this process by the engine as a C++ one is: the
// object's methods are the contract's (evorof/wrapper/environment.h, docs/python.md)
class PyEnvironment final : public Environment {
 public:
  PyEnvironment(std::string type, py::object object) : type_(std::move(type)) {
    py::gil_scoped_acquire gil;
    object_.reset(new py::object(std::move(object)));
    const py::tuple shape = Call("shape").cast<py::tuple>();
    if (shape.size() != 2) throw Error(RecordPlace(type_, "shape()"), "returns (inputs, outputs)");
    shape_.inputs = shape[0].cast<int>();
    shape_.outputs = shape[1].cast<int>();
    if (shape_.inputs < 0 || shape_.outputs < 1)
      throw Error(RecordPlace(type_, "shape()"), "needs inputs >= 0 and outputs >= 1");
    agents_ = Has("agents") ? Call("agents").cast<int>() : 1;
    if (agents_ < 1) throw Error(RecordPlace(type_, "agents()"), "must be at least 1");
    if (Has("metric_names")) metric_names_ = Call("metric_names").cast<std::vector<std::string>>();
    default_fitness_ = Has("default_fitness") ? Call("default_fitness").cast<std::string>()
                                              : std::string("reported");
    if (Has("default_controller"))
      default_controller_ = Call("default_controller").cast<std::string>();
    success_ = Has("has_success_criterion") && Call("has_success_criterion").cast<bool>();
  }
  std::string type() const override { return type_; }
  ControllerShape shape() const override { return shape_; }
  int agents() const override { return agents_; }
  std::vector<std::string> metric_names() const override { return metric_names_; }
  std::string default_fitness() const override { return default_fitness_; }
  std::string default_controller() const override { return default_controller_; }
  bool has_success_criterion() const override { return success_; }

  EpisodeRecords RunEpisode(std::span<Evolvable* const> controllers, std::uint64_t seed) override {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    py::list agents;
    for (Evolvable* c : controllers) agents.append(c ? py::cast(PyAgent{c}) : py::none());
    py::object result;
    try {
      result = object_->attr("episode")(agents, seed);
    } catch (...) {
      for (py::handle a : agents)
        if (!a.is_none()) a.cast<PyAgent&>().controller = nullptr;
      throw;
    }
    for (py::handle a : agents)
      if (!a.is_none()) a.cast<PyAgent&>().controller = nullptr;
    EpisodeRecords records;
    if (py::isinstance<py::dict>(result)) {
      records.push_back(ToRecord(result, type_, metric_names_));
    } else {
      for (py::handle item : result) records.push_back(ToRecord(item, type_, metric_names_));
    }
    if (records.size() != controllers.size())
      throw Error(RecordPlace(type_, ""), "returned " + std::to_string(records.size()) +
                                              " records for " + std::to_string(controllers.size()) +
                                              " agents");
    return records;
  }

 private:
  bool Has(const char* name) const { return py::hasattr(*object_, name); }
  py::object Call(const char* name) const { return object_->attr(name)(); }

  std::string type_;
  // the Python object, released with the GIL held (the engine owns this without it)
  struct GilDelete {
    void operator()(py::object* object) const {
      py::gil_scoped_acquire gil;
      delete object;
    }
  };
  std::unique_ptr<py::object, GilDelete> object_;
  ControllerShape shape_;
  int agents_ = 1;
  std::vector<std::string> metric_names_;
  std::string default_fitness_;
  std::string default_controller_ = "ann";
  bool success_ = false;
};

// the Python factories of the environments and fitness functions registered from Python, by
// name: registering a name again replaces its factory (the C++ registry keeps the first entry,
// which looks the name up here)
std::map<std::string, py::object>& EnvironmentFactories() {
  static auto* factories = new std::map<std::string, py::object>;  // never destroyed: no GIL then
  return *factories;
}
std::map<std::string, py::object>& FitnessFunctions() {
  static auto* functions = new std::map<std::string, py::object>;
  return *functions;
}

// keeps `object` as the Python side of `name` among `objects`; true when the name is new there
// (the caller then registers it in `registry`, whose entry looks it up). A name the registry
// has of its own (built in, or registered by C++) is refused.
template <class Registry>
bool KeepPythonEntry(const Registry& registry, std::map<std::string, py::object>& objects,
                     const std::string& name, py::object object, const char* call,
                     const char* what) {
  if (registry.Has(name) && !objects.count(name))
    throw Error(SourceLocation{call, 0, name},
                std::string("a built-in ") + what + " has this name");
  const bool first = !objects.count(name);
  objects[name] = std::move(object);
  return first;
}

void RegisterEnvironment(const std::string& name, py::object factory) {
  RegisterExperimentEnvironments();
  EnvironmentRegistry& registry = EnvironmentRegistry::Instance();
  if (!KeepPythonEntry(registry, EnvironmentFactories(), name, std::move(factory),
                       "register_environment()", "environment"))
    return;
  registry.Register(
      name, [name](ConfigSection&, const EnvironmentContext&) -> std::unique_ptr<Environment> {
        py::gil_scoped_acquire gil;
        return std::make_unique<PyEnvironment>(name, EnvironmentFactories().at(name)());
      });
}

py::dict RecordDict(const EpisodeRecord& record) {
  py::dict d;
  d["reported"] = record.reported;
  d["errors"] = record.errors;
  d["success"] = record.success;
  d["steps"] = record.steps;
  d["max_steps"] = record.max_steps;
  d["took_part"] = record.took_part;
  d["damping_sum"] = record.damping_sum;
  py::dict metrics;
  for (const Metric& m : record.metrics) metrics[py::str(m.name)] = m.value;
  d["metrics"] = metrics;
  return d;
}

void RegisterFitness(const std::string& name, py::object function) {
  FitnessRegistry& registry = FitnessRegistry::Instance();
  if (!KeepPythonEntry(registry, FitnessFunctions(), name, std::move(function),
                       "register_fitness()", "fitness function"))
    return;
  registry.Register(name, [name](const EpisodeRecord& record) {
    py::gil_scoped_acquire gil;
    return FitnessFunctions().at(name)(RecordDict(record)).cast<double>();
  });
}

}  // namespace
}  // namespace evorof::python

PYBIND11_MODULE(_evorof, m) {
  using namespace evorof;
  using namespace evorof::python;
  m.doc() = "evorof: evolving controllers of the experiment files (docs/python.md)";
  // nothing on the terminal: log lines to Python's logging, URDF warnings (organism runs) to
  // Python's warnings
  SetConsoleSink(std::make_shared<PythonLogSink>());
  robot3d::SetDefaultWarn([](const std::string& line) {
    py::gil_scoped_acquire gil;
    if (PyErr_WarnEx(PyExc_UserWarning, line.c_str(), 1) < 0) throw py::error_already_set();
  });
  static py::exception<Error> error(m, "Error");
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {  // robot3d::Error too
      error(e.what());
    }
  });

  m.def(
      "run_experiment",
      [](const std::string& experiment, const std::string& out, std::optional<std::uint64_t> seed,
         std::vector<std::string> overrides, bool force, py::object progress) {
        RunOptions options;
        options.experiment = experiment;
        options.out = out;
        options.seed = seed;
        options.overrides = std::move(overrides);
        options.force = force;
        return Run(std::move(options), std::move(progress));
      },
      py::arg("experiment"), py::arg("out"), py::arg("seed"), py::arg("overrides"),
      py::arg("force"), py::arg("progress"),
      "(exit code, summary JSON, message) of `evorof run` (evorof.run wraps it)");
  m.def(
      "resume_run",
      [](const std::string& directory, py::object progress) {
        RunOptions options;
        options.resume = directory;
        return Run(std::move(options), std::move(progress));
      },
      py::arg("directory"), py::arg("progress"),
      "(exit code, summary JSON, message) of `evorof run --resume` (evorof.resume wraps it)");

  py::class_<PyAgent>(m, "Agent", "An agent's controller during an episode of a Python environment")
      .def_property_readonly("type", [](const PyAgent& a) { return a.Checked().type(); })
      .def_property_readonly("genome", [](const PyAgent& a) { return a.Checked().Serialize(); })
      .def(
          "make_brain", [](const PyAgent& a) { return PyBrain(a.Checked()); },
          "a fresh brain running the agent's controller");
  py::class_<PyBrain>(m, "Brain", "A running controller: reset() and step(inputs, dt)")
      .def("reset", &PyBrain::Reset)
      .def("step", &PyBrain::Step, py::arg("inputs"), py::arg("dt") = 0.0,
           "one control step of dt s: (inputs,) float64 -> (outputs,) float64");
  m.def("register_environment", &RegisterEnvironment, py::arg("name"), py::arg("factory"),
        "[environment] type = NAME makes factory() and runs its episodes in this process");
  m.def("register_fitness", &RegisterFitness, py::arg("name"), py::arg("function"),
        "[fitness] function = NAME scores each record (a dict) with function(record)");

  py::class_<PyOrganism>(m, "Organism",
                         "An evolved organism (best/organism.json) stepped in one's own loop")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def("tick", &PyOrganism::Tick, py::arg("n") = 1,
           "n control ticks in C++ (messages, every module's brain, the physics)")
      .def("reset", &PyOrganism::Reset, "back to the spawn pose at t = 0, fresh brains")
      .def_property_readonly("window_ticks", &PyOrganism::window_ticks,
                             "control ticks of the run's evaluation window")
      .def_property_readonly("tick_s", &PyOrganism::tick_s, "s per control tick")
      .def_property_readonly("modules", &PyOrganism::modules)
      .def_property_readonly(
          "time", [](const PyOrganism& o) { return o.state().time(); }, "s")
      .def_property_readonly("diverged", [](const PyOrganism& o) { return o.state().diverged(); })
      .def("displacement", &PyOrganism::Displacement,
           "m since the spawn, as the fitness counts it (evorof replay-organism's displacement_m)")
      .def("center_of_mass", &PyOrganism::CenterOfMass, "(3,) m, world")
      .def("joint_positions", &PyOrganism::JointPositions, "(joints,) rad");

  py::class_<PyController>(m, "Controller", "A saved controller (genome file) and its brain")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("type", &PyController::type)
      .def_property_readonly("inputs", &PyController::inputs)
      .def_property_readonly("outputs", &PyController::outputs)
      .def_property_readonly("keeps_time", &PyController::keeps_time)
      .def_property_readonly("genome", &PyController::genome, "the genome's text format")
      .def(
          "reset", [](PyController& c) { c.brain().Reset(); }, "back to a fresh brain")
      .def(
          "step",
          [](PyController& c,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& inputs,
             double dt) { return c.brain().Step(inputs, dt); },
          py::arg("inputs"), py::arg("dt") = 0.0,
          "one control step of dt s: (inputs,) float64 -> (outputs,) float64");
}
