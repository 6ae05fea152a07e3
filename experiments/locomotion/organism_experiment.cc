#include "experiments/locomotion/organism_experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "evorof/common/config_section.h"
#include "evorof/common/error.h"
#include "evorof/common/log.h"
#include "evorof/control/cpg_controller.h"
#include "evorof/engine/engine.h"
#include "evorof/engine/experiment.h"
#include "evorof/engine/selection.h"
#include "evorof/fitness/fitness.h"
#include "evorof/genome/text_format.h"

namespace evorof::locomotion {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::unique_ptr<Selection> MakeModuleSelection(const OrganismExperiment& e) {
  ConfigSection section(&e.selection, e.file, "selection", nullptr);
  section.String("type", "generational", {"generational", "tournament"});
  std::unique_ptr<Selection> selection = MakeSelection(e.selection_type, section, e.population);
  section.Finish();
  return selection;
}

// mean and best over the evaluated, finite members
std::pair<double, double> MeanBest(const std::vector<Individual>& population) {
  double sum = 0.0, best = -kInf;
  int n = 0;
  for (const Individual& ind : population) {
    if (!ind.evaluated || !std::isfinite(ind.fitness)) continue;
    sum += ind.fitness;
    best = std::max(best, ind.fitness);
    ++n;
  }
  return {n ? sum / n : 0.0, best};
}

std::string Number(double v) {
  return std::isfinite(v) ? FormatExact(v) : (v > 0 ? "inf" : "-inf");
}

// the windows of a run on one organism: resets (off-line), candidate swaps
// with phase continuity (on-line), the module failure, windows.csv
class WindowRunner {
 public:
  WindowRunner(const OrganismExperiment& e, RunDirectory* directory)
      : e_(e),
        world_(e.world, e.fitness),
        phases_(static_cast<std::size_t>(world_.modules()), 0.0) {
    if (e.failure_module >= world_.modules())
      throw Error(SourceLocation{e.file, 0, "organism.failure_module"},
                  "the morphology has " + std::to_string(world_.modules()) + " modules");
    if (directory) {
      windows_.open(directory->path() + "/windows.csv");
      if (!windows_)
        throw Error(SourceLocation{directory->path() + "/windows.csv", 0, ""}, "cannot write");
      windows_ << "window,generation,sim_time_s,com_x,com_y,com_displacement_m,speed_m_per_s,"
                  "alive_modules\n";
    }
  }

  OrganismWorld& world() { return world_; }
  std::int64_t windows() const { return window_; }

  /// One evaluation window with controllers[m] on module m (null: none).
  WindowResult Run(const std::vector<Evolvable*>& controllers, std::int64_t generation) {
    if (e_.failure_module >= 0 && window_ == e_.failure_window)
      world_.FailModule(e_.failure_module);
    const bool reset = !e_.online || window_ == 0 || world_.state().diverged();
    if (reset && window_ > 0) world_.Reset();
    for (std::size_t m = 0; m < controllers.size(); ++m) {
      Evolvable* c = controllers[m];
      if (!c) continue;
      c->Reset();
      // on-line: the new candidate takes over the module's running phase
      if (!reset)
        if (auto* cpg = dynamic_cast<CpgController*>(c)) cpg->set_phase(phases_[m]);
    }
    WindowResult r = world_.RunWindow(controllers, e_.online ? e_.settle_ticks : 0, e_.ticks);
    for (std::size_t m = 0; m < controllers.size(); ++m)
      if (auto* cpg = dynamic_cast<CpgController*>(controllers[m])) phases_[m] = cpg->phase();
    if (windows_.is_open()) {
      int alive = 0;
      for (int m = 0; m < world_.modules(); ++m) alive += world_.alive(m) ? 1 : 0;
      windows_ << window_ << ',' << generation << ',' << Number(world_.state().time()) << ','
               << Number(r.com_end.x()) << ',' << Number(r.com_end.y()) << ','
               << Number(r.com_displacement) << ','
               << Number(r.duration_s > 0 ? r.com_displacement / r.duration_s : 0.0) << ',' << alive
               << '\n';
    }
    if (r.diverged)
      Logger("locomotion")
          ->warn("window {}: simulation diverged ({}); the organism is reset", window_,
                 r.divergence);
    ++window_;
    return r;
  }
  void Flush() {
    if (windows_.is_open()) windows_.flush();
  }

 private:
  const OrganismExperiment& e_;
  OrganismWorld world_;
  std::vector<double> phases_;
  std::int64_t window_ = 0;
  std::ofstream windows_;
};

// generations.csv: per generation and module, the population's mean and best
class GenerationLog {
 public:
  explicit GenerationLog(RunDirectory* directory) {
    if (!directory) return;
    out_.open(directory->path() + "/generations.csv");
    if (!out_)
      throw Error(SourceLocation{directory->path() + "/generations.csv", 0, ""}, "cannot write");
    out_ << "generation,evaluations,module,mean,best,best_ever\n";
  }
  void Write(const OrganismProgress& p) {
    if (!out_.is_open()) return;
    for (std::size_t m = 0; m < p.module_mean.size(); ++m)
      out_ << p.generation << ',' << p.evaluations << ',' << m << ',' << Number(p.module_mean[m])
           << ',' << Number(p.module_best[m]) << ',' << Number(p.best) << '\n';
    out_.flush();
  }

 private:
  std::ofstream out_;
};

// one module's island: it picks its next candidate, gets its fitness,
// selects and reproduces alone (the engine's streams and schemes)
class ModuleIsland {
 public:
  ModuleIsland(const OrganismExperiment& e, int module)
      : e_(e), module_(module), selection_(MakeModuleSelection(e)) {
    for (int k = 0; k < e.population; ++k) {
      Individual ind;
      ind.controller = e.prototype->Clone();
      ind.id = next_id_++;
      Rng rng(StreamSeed(e.seed, module, 0, ind.id, SeedPurpose::kInitialize));
      ind.controller->Initialize(rng);
      pending_.push_back(std::move(ind));
    }
    births_ = e.population;
  }

  bool finished() const { return finished_; }
  std::int64_t generation() const { return generation_; }
  Evolvable* candidate() { return finished_ ? nullptr : pending_[cursor_].controller.get(); }
  const Individual* best() const { return best_.controller ? &best_ : nullptr; }
  const std::vector<Individual>& population() const { return population_; }

  /// The fitness of the current candidate; true when it ended a generation.
  bool Report(double fitness, RunDirectory* directory, std::int64_t& evaluations) {
    Individual& ind = pending_[cursor_++];
    if (std::isnan(fitness)) fitness = -kInf;
    ind.fitness = fitness;
    ind.evaluated = true;
    ++evaluations;
    if (directory) {
      EvaluationRow row;
      row.evaluation = evaluations;
      row.generation = ind.generation;
      row.island = module_;
      row.individual = ind.id;
      for (std::size_t p = 0; p < ind.parents.size(); ++p) {
        if (p > 0) row.parents.push_back(';');
        row.parents.append(std::to_string(ind.parents[p]));
      }
      row.fitness = fitness;
      row.genome_size = ind.controller->size();
      directory->AppendEvaluation(row);
    }
    if (!best_.controller || fitness > best_.fitness) best_ = ind.Copy();
    if (cursor_ < pending_.size()) return false;
    if (population_.empty())
      population_ = std::move(pending_);
    else
      selection_->Merge(population_, std::move(pending_));
    pending_.clear();
    cursor_ = 0;
    const bool done = selection_->generational() || births_ >= e_.population;
    if (done) {
      ++generation_;
      if (generation_ >= e_.generations) finished_ = true;
      births_ = selection_->generational() ? 0 : births_ - e_.population;
    }
    if (!finished_) {
      BreedContext context{e_.seed, module_, generation_, true, &next_id_};
      pending_ = selection_->Breed(population_, context);
      births_ += static_cast<std::int64_t>(pending_.size());
    }
    return done;
  }

 private:
  const OrganismExperiment& e_;
  int module_;
  std::unique_ptr<Selection> selection_;
  std::vector<Individual> population_, pending_;
  std::size_t cursor_ = 0;
  std::uint64_t next_id_ = 0;
  std::int64_t births_ = 0;
  std::int64_t generation_ = 0;  ///< completed generations
  bool finished_ = false;
  Individual best_;
};

// the off-board wrapper: candidate k of every island evaluated together
class OrganismWrapper : public Wrapper {
 public:
  OrganismWrapper(WindowRunner& runner, int modules) : runner_(runner), modules_(modules) {}
  std::string description() const override { return "organism"; }
  ControllerShape shape() const override { return {0, CpgController::kOutputs}; }
  void set_generation(std::int64_t g) { generation_ = g; }
  std::vector<EpisodeRecord> Evaluate(const std::vector<EvaluationJob>& jobs) override {
    const std::size_t n = static_cast<std::size_t>(modules_);
    if (jobs.size() % n != 0)
      throw EvaluationError(Error("organism: " + std::to_string(jobs.size()) +
                                  " jobs do not split into " + std::to_string(n) + " islands"),
                            std::vector<std::optional<EpisodeRecord>>(jobs.size()));
    const std::size_t k = jobs.size() / n;
    std::vector<EpisodeRecord> records(jobs.size());
    std::vector<Evolvable*> controllers(n);
    for (std::size_t c = 0; c < k; ++c) {
      for (std::size_t m = 0; m < n; ++m)
        controllers[m] =
            runner_.world().alive(static_cast<int>(m)) ? jobs[m * k + c].controller : nullptr;
      const WindowResult r = runner_.Run(controllers, generation_);
      for (std::size_t m = 0; m < n; ++m) {
        records[m * k + c].reported = r.fitness[m];
      }
    }
    return records;
  }

 private:
  WindowRunner& runner_;
  int modules_;
  std::int64_t generation_ = 0;
};

void WriteTraces(RunDirectory& directory, const OrganismWorld& world, const Trace& trace) {
  std::ofstream hinges(directory.path() + "/hinges.csv"), com(directory.path() + "/com.csv");
  if (!hinges || !com) throw Error(SourceLocation{directory.path(), 0, ""}, "cannot write traces");
  hinges << "t";
  for (int m = 0; m < world.modules(); ++m) {
    const int j = world.hinge(m);
    hinges << ','
           << (j >= 0 ? world.model().joints[static_cast<std::size_t>(j)].name
                      : world.model().modules[static_cast<std::size_t>(m)].name + ".none");
  }
  hinges << '\n';
  com << "t,x,y,z\n";
  for (std::size_t t = 0; t < trace.time.size(); ++t) {
    hinges << FormatExact(trace.time[t]);
    for (double a : trace.hinges[t]) hinges << ',' << (std::isfinite(a) ? FormatExact(a) : "nan");
    hinges << '\n';
    com << FormatExact(trace.time[t]) << ',' << FormatExact(trace.com[t].x()) << ','
        << FormatExact(trace.com[t].y()) << ',' << FormatExact(trace.com[t].z()) << '\n';
  }
}

nlohmann::json WorldJson(const WorldOptions& w, const FitnessOptions& f) {
  return {{"morphology", w.morphology},
          {"physics_dt_s", w.physics_dt_s},
          {"steps_per_tick", w.steps_per_tick},
          {"iterations", w.iterations},
          {"seed", w.seed},
          {"latency_ticks", w.latency_ticks},
          {"drop_probability", w.drop_probability},
          {"ir_noise_m", w.ir_noise_m},
          {"inputs",
           {{"hinge", w.inputs.hinge},
            {"imu", w.inputs.imu},
            {"touch", w.inputs.touch},
            {"ir_slots", w.inputs.ir_slots},
            {"port_slots", w.inputs.port_slots},
            {"message_timeout_ticks", w.inputs.message_timeout_ticks},
            {"amplitude_scale_rad", w.inputs.amplitude_scale_rad}}},
          {"fitness", {{"global", f.global}, {"direction", {f.direction.x(), f.direction.y()}}}}};
}

}  // namespace

OrganismExperiment BuildOrganismExperiment(const toml::table& input, const std::string& file) {
  OrganismExperiment e;
  e.file = file;
  toml::table* resolved = &e.resolved;
  ConfigSection root(&input, file, "", resolved);
  e.world.morphology = root.String("morphology", "morphologies/caterpillar.urdf");

  ConfigSection run = root.Section("run");
  e.seed = static_cast<std::uint64_t>(
      run.Integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  e.log_level = run.String("log_level", "info");
  run.Finish();

  ConfigSection organism = root.Section("organism");
  e.onboard = organism.String("evolution", "on-board", {"on-board", "off-board"}) == "on-board";
  e.online = organism.String("mode", "off-line", {"off-line", "on-line"}) == "on-line";
  e.population = static_cast<int>(organism.Integer("population", 10, 1, 100000));
  e.generations = static_cast<int>(organism.Integer("generations", 30, 1, 1000000));
  e.ticks = static_cast<int>(organism.Integer("ticks", 800, 1, 100000000));
  e.settle_ticks = static_cast<int>(organism.Integer("settle_ticks", 0, 0, 100000000));
  e.fitness.global = organism.String("fitness", "local", {"local", "global"}) == "global";
  const std::vector<double> direction = organism.Numbers("direction", {1.0, 0.0}, 2);
  e.fitness.direction = Eigen::Vector2d(direction[0], direction[1]);
  if (!e.fitness.direction.allFinite())
    throw Error(SourceLocation{file, 0, "organism.direction"}, "must be finite");
  if (e.fitness.direction.squaredNorm() > 0) e.fitness.direction.normalize();
  e.failure_module = static_cast<int>(organism.Integer("failure_module", -1, -1, 100000));
  e.failure_window = organism.Integer("failure_window", 0, 0, 1000000000);
  organism.Finish();

  ConfigSection sim = root.Section("simulation");
  e.world.physics_dt_s = sim.Number("physics_dt_s", 0.005, 1e-5, 0.05);
  e.world.steps_per_tick = static_cast<int>(sim.Integer("steps_per_tick", 1, 1, 1000));
  e.world.iterations = static_cast<int>(sim.Integer("iterations", 10, 1, 1000));
  e.world.seed = static_cast<std::uint64_t>(
      sim.Integer("seed", static_cast<std::int64_t>(DeriveSeed(e.seed, "organism-simulation") >> 1),
                  0, std::numeric_limits<std::int64_t>::max()));
  e.world.latency_ticks = static_cast<int>(sim.Integer("latency_ticks", 1, 1, 10000));
  e.world.drop_probability = sim.Number("drop_probability", 0.0, 0.0, 1.0);
  e.world.ir_noise_m = sim.Number("ir_noise_m", -1.0, -1.0, 10.0);
  sim.Finish();

  ConfigSection inputs = root.Section("inputs");
  InputOptions& in = e.world.inputs;
  in.hinge = inputs.Boolean("hinge", true);
  in.imu = inputs.Boolean("imu", true);
  in.touch = inputs.Boolean("touch", true);
  in.ir_slots = static_cast<int>(inputs.Integer("ir_slots", 4, 0, 64));
  in.port_slots = static_cast<int>(inputs.Integer("port_slots", 4, 0, 64));
  in.message_timeout_ticks =
      static_cast<int>(inputs.Integer("message_timeout_ticks", 10, 1, 1000000));
  in.amplitude_scale_rad = inputs.Number("amplitude_scale_rad", 1.0, 1e-6, 100.0);
  inputs.Finish();

  ConfigSection selection = root.Section("selection");
  e.selection_type = selection.String("type", "generational", {"generational", "tournament"});
  if (const toml::table* t = input["selection"].as_table()) e.selection = *t;
  // read once here for the resolved configuration and the errors
  MakeSelection(e.selection_type, selection, e.population);
  selection.Finish();

  // the controller's tick is the simulation's
  root.Section("controller");  // read below, from a copy with the tick filled in
  toml::table controller_table;
  if (const toml::table* t = input["controller"].as_table()) controller_table = *t;
  const double tick = e.world.physics_dt_s * e.world.steps_per_tick;
  if (const auto given = controller_table["tick_s"].value<double>()) {
    if (std::abs(*given - tick) > 1e-12 * tick)
      throw Error(SourceLocation{file, 0, "controller.tick_s"},
                  "must equal simulation.physics_dt_s * steps_per_tick (" + FormatExact(tick) +
                      ") or be left out");
  }
  controller_table.insert_or_assign("tick_s", tick);
  ConfigSection controller(&controller_table, file, "controller", resolved);
  const std::string type = controller.String("type", "cpg", {"cpg"});
  e.prototype = ControllerFactory::Instance().Make(type, controller,
                                                   {InputCount(in), CpgController::kOutputs});
  controller.Finish();
  root.Finish();

  // the morphology must load, and the failing module exist
  OrganismWorld probe(e.world, e.fitness);
  if (e.failure_module >= probe.modules())
    throw Error(SourceLocation{file, 0, "organism.failure_module"},
                "the morphology has " + std::to_string(probe.modules()) + " modules");
  return e;
}

OrganismExperiment LoadOrganismExperiment(const std::string& path,
                                          std::optional<std::uint64_t> seed,
                                          const std::vector<std::string>& overrides) {
  toml::table table = ParseTomlFile(path);
  if (seed) {
    auto [it, inserted] = table.insert("run", toml::table{});
    toml::table* run = it->second.as_table();
    if (!run) throw Error(SourceLocation{path, 0, "run"}, "expected a table");
    run->insert_or_assign("seed", static_cast<std::int64_t>(*seed));
  }
  for (const std::string& o : overrides) ApplyOverride(table, o);
  return BuildOrganismExperiment(table, path);
}

nlohmann::json OrganismFile(const OrganismExperiment& e,
                            const std::vector<std::unique_ptr<Evolvable>>& best) {
  nlohmann::json j;
  j["format"] = "evorof-organism 1";
  j["world"] = WorldJson(e.world, e.fitness);
  j["ticks"] = e.ticks;
  j["failure_module"] = e.failure_module;
  nlohmann::json modules = nlohmann::json::array();
  for (const auto& c : best)
    modules.push_back(c ? nlohmann::json(c->Serialize()) : nlohmann::json());
  j["modules"] = modules;
  return j;
}

nlohmann::json ReplayOrganismFile(const nlohmann::json& organism, const std::string& source,
                                  long ticks, Trace* trace,
                                  const std::function<void(OrganismWorld&)>& prepare) {
  WorldOptions w;
  FitnessOptions f;
  std::vector<std::unique_ptr<Evolvable>> controllers;
  int failure_module = -1;
  try {
    if (organism.at("format") != "evorof-organism 1")
      throw Error(SourceLocation{source, 0, "format"}, "not an organism file");
    const auto& world = organism.at("world");
    w.morphology = world.at("morphology").get<std::string>();
    w.physics_dt_s = world.at("physics_dt_s").get<double>();
    w.steps_per_tick = world.at("steps_per_tick").get<int>();
    w.iterations = world.at("iterations").get<int>();
    w.seed = world.at("seed").get<std::uint64_t>();
    w.latency_ticks = world.at("latency_ticks").get<int>();
    w.drop_probability = world.at("drop_probability").get<double>();
    w.ir_noise_m = world.at("ir_noise_m").get<double>();
    const auto& in = world.at("inputs");
    w.inputs.hinge = in.at("hinge").get<bool>();
    w.inputs.imu = in.at("imu").get<bool>();
    w.inputs.touch = in.at("touch").get<bool>();
    w.inputs.ir_slots = in.at("ir_slots").get<int>();
    w.inputs.port_slots = in.at("port_slots").get<int>();
    w.inputs.message_timeout_ticks = in.at("message_timeout_ticks").get<int>();
    w.inputs.amplitude_scale_rad = in.at("amplitude_scale_rad").get<double>();
    f.global = world.at("fitness").at("global").get<bool>();
    f.direction = {world.at("fitness").at("direction").at(0).get<double>(),
                   world.at("fitness").at("direction").at(1).get<double>()};
    if (ticks <= 0) ticks = organism.at("ticks").get<long>();
    failure_module = organism.value("failure_module", -1);
    int index = 0;
    for (const auto& m : organism.at("modules")) {
      const std::string where = source + " (module " + std::to_string(index++) + ")";
      controllers.push_back(
          m.is_null() ? nullptr : ControllerFactory::Instance().Load(m.get<std::string>(), where));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(SourceLocation{source, 0, ""}, std::string("malformed organism file: ") + e.what());
  }
  if (!(w.physics_dt_s > 0 && w.physics_dt_s <= 0.05) || w.steps_per_tick < 1 || w.iterations < 1 ||
      w.latency_ticks < 1)
    throw Error(SourceLocation{source, 0, "world"}, "settings out of range");
  OrganismWorld world(w, f);
  if (static_cast<int>(controllers.size()) != world.modules())
    throw Error(SourceLocation{source, 0, "modules"},
                std::to_string(controllers.size()) + " controllers for " +
                    std::to_string(world.modules()) + " modules of " + w.morphology);
  const int inputs = InputCount(w.inputs);
  std::vector<Evolvable*> pointers;
  for (std::size_t m = 0; m < controllers.size(); ++m) {
    if (controllers[m] && controllers[m]->shape().inputs != inputs)
      throw Error(SourceLocation{source, 0, "modules"},
                  "module " + std::to_string(m) + ": controller has " +
                      std::to_string(controllers[m]->shape().inputs) + " inputs, the inputs give " +
                      std::to_string(inputs));
    if (controllers[m]) controllers[m]->Reset();
    pointers.push_back(controllers[m].get());
  }
  if (failure_module >= 0 && failure_module < world.modules()) world.FailModule(failure_module);
  if (prepare) prepare(world);
  const WindowResult r = world.RunWindow(pointers, 0, static_cast<int>(ticks), trace);
  return {{"morphology", w.morphology},
          {"modules", world.modules()},
          {"ticks", ticks},
          {"duration_s", r.duration_s},
          {"displacement_m", r.com_displacement},
          {"speed_m_per_s", r.duration_s > 0 ? r.com_displacement / r.duration_s : 0.0},
          {"com_displacement",
           {r.com_end.x() - r.com_start.x(), r.com_end.y() - r.com_start.y(),
            r.com_end.z() - r.com_start.z()}},
          {"diverged", r.diverged}};
}

OrganismResult RunOrganism(const OrganismExperiment& e, RunDirectory* directory,
                           const std::function<void(const OrganismProgress&)>& progress) {
  auto log = Logger("locomotion");
  const auto start = Clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  WindowRunner runner(e, directory);
  const int n = runner.world().modules();
  GenerationLog generations(directory);
  RunSummary summary;
  std::vector<std::unique_ptr<Evolvable>> best(static_cast<std::size_t>(n));
  log->info(
      "organism run: {} ({} modules), {}, {}, population {} per module, {} generations, {} "
      "ticks per window, selection {}",
      e.world.morphology, n, e.onboard ? "on-board" : "off-board",
      e.online ? "on-line" : "off-line", e.population, e.generations, e.ticks, e.selection_type);
  auto report = [&](OrganismProgress p) {
    const double s = seconds();
    p.ticks_per_second = s > 0 ? static_cast<double>(runner.world().times().ticks) / s : 0.0;
    generations.Write(p);
    log->info("generation {}: evaluations {}, best {:.6g}", p.generation, p.evaluations, p.best);
    if (progress) progress(p);
  };

  if (e.onboard) {
    std::vector<std::unique_ptr<ModuleIsland>> islands;
    for (int m = 0; m < n; ++m) islands.push_back(std::make_unique<ModuleIsland>(e, m));
    std::int64_t evaluations = 0;
    std::vector<Evolvable*> controllers(static_cast<std::size_t>(n));
    for (;;) {
      // every working module's current candidate, all at once in the same organism
      bool any = false;
      for (int m = 0; m < n; ++m) {
        auto& island = *islands[static_cast<std::size_t>(m)];
        const bool works = runner.world().alive(m) &&
                           !(e.failure_module == m && runner.windows() >= e.failure_window);
        controllers[static_cast<std::size_t>(m)] = works ? island.candidate() : nullptr;
        any = any || controllers[static_cast<std::size_t>(m)];
      }
      if (!any) break;
      const std::int64_t generation = [&] {
        for (auto& island : islands)
          if (!island->finished()) return island->generation();
        return std::int64_t{0};
      }();
      const WindowResult r = runner.Run(controllers, generation);
      bool generation_done = false;
      for (int m = 0; m < n; ++m) {
        if (!controllers[static_cast<std::size_t>(m)]) continue;
        const double fitness = r.fitness[static_cast<std::size_t>(m)];
        if (fitness > summary.best_fitness) {
          summary.best_fitness = fitness;
          summary.best_island = m;
          summary.best_genome_size = controllers[static_cast<std::size_t>(m)]->size();
        }
        // (the candidate may be gone after its island bred)
        generation_done =
            islands[static_cast<std::size_t>(m)]->Report(fitness, directory, evaluations) ||
            generation_done;
      }
      if (generation_done) {
        OrganismProgress p;
        p.generation = generation;
        p.evaluations = evaluations;
        p.best = summary.best_fitness;
        for (auto& island : islands) {
          const auto [mean, top] = MeanBest(island->population());
          p.module_mean.push_back(mean);
          p.module_best.push_back(top);
        }
        summary.generations = generation + 1;
        report(p);
        if (directory) directory->Flush();
      }
    }
    summary.evaluations = evaluations;
    summary.stop_reason = "max_generations";
    summary.wall_time_s = seconds();
    for (int m = 0; m < n; ++m) {
      const Individual* b = islands[static_cast<std::size_t>(m)]->best();
      RunSummary::IslandBest ib;
      if (b) {
        ib = {b->fitness, b->id, b->controller->size()};
        best[static_cast<std::size_t>(m)] = b->controller->Clone();
        if (directory) directory->WriteBest(m, b->controller->Serialize());
      }
      summary.islands.push_back(ib);
    }
  } else {
    EngineSettings settings;
    settings.seed = e.seed;
    settings.islands = n;
    settings.population = e.population;
    settings.max_generations = e.generations;
    settings.max_evaluations = std::numeric_limits<std::int64_t>::max() / 4;
    settings.fitness = FitnessByName("reported");
    std::vector<std::unique_ptr<Selection>> selections;
    for (int m = 0; m < n; ++m) selections.push_back(MakeModuleSelection(e));
    OrganismWrapper wrapper(runner, n);
    Engine engine(settings, std::move(selections), wrapper, *e.prototype, directory);
    engine.set_progress([&](const GenerationStats& s) {
      OrganismProgress p;
      p.generation = s.generation;
      p.evaluations = s.evaluations;
      p.best = s.best;
      p.module_mean = s.island_mean;
      p.module_best = s.island_best;
      wrapper.set_generation(s.generation + 1);
      report(p);
    });
    summary = engine.Run();
    for (int m = 0; m < n; ++m)
      if (const Individual* b = engine.best(m))
        best[static_cast<std::size_t>(m)] = b->controller->Clone();
  }
  runner.Flush();
  const TickTimes evolution_times = runner.world().times();

  // the final best controllers of all modules together, from a reset, for one window
  OrganismWorld& world = runner.world();
  world.Reset();
  std::vector<Evolvable*> pointers;
  for (int m = 0; m < n; ++m) {
    Evolvable* c = world.alive(m) ? best[static_cast<std::size_t>(m)].get() : nullptr;
    if (c) c->Reset();
    pointers.push_back(c);
  }
  Trace trace;
  const WindowResult final_run = world.RunWindow(pointers, 0, e.ticks, &trace);
  const double speed =
      final_run.duration_s > 0 ? final_run.com_displacement / final_run.duration_s : 0.0;

  nlohmann::json j = summary.ToJson(e.seed);
  j["morphology"] = e.world.morphology;
  j["modules"] = n;
  j["evolution"] = e.onboard ? "on-board" : "off-board";
  j["mode"] = e.online ? "on-line" : "off-line";
  j["selection"] = e.selection_type;
  j["windows"] = runner.windows();
  j["best_displacement_m"] = final_run.com_displacement;
  j["best_speed_m_per_s"] = speed;
  j["best_diverged"] = final_run.diverged;
  const double ticks = static_cast<double>(std::max<std::int64_t>(1, evolution_times.ticks));
  j["ticks"] = evolution_times.ticks;
  j["tick_time_us"] = {{"physics", 1e6 * evolution_times.physics / ticks},
                       {"controllers", 1e6 * evolution_times.controllers / ticks},
                       {"messaging", 1e6 * evolution_times.messaging / ticks}};
  j["wall_time_s"] = seconds();
  log->info("best organism: displacement {:.6g} m, speed {:.6g} m/s", final_run.com_displacement,
            speed);
  if (directory) {
    WriteTraces(*directory, world, trace);
    std::ofstream organism(directory->path() + "/best/organism.json");
    organism << OrganismFile(e, best).dump(1) << '\n';
    if (!organism)
      throw Error(SourceLocation{directory->path() + "/best/organism.json", 0, ""}, "cannot write");
    directory->WriteSummary(j);
  }
  OrganismResult result;
  result.summary = std::move(j);
  result.best = std::move(best);
  return result;
}

}  // namespace evorof::locomotion
