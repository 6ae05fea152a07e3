#include "evorof/engine/run_directory.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "evorof/common/error.h"
#include "evorof/common/files.h"
#include "evorof/wrapper/environment.h"

namespace evorof {

namespace {

namespace fs = std::filesystem;

// fitness.csv, config.toml, ...: what marks a directory as holding a run
bool HoldsRun(const std::string& path) {
  std::error_code ec;
  for (const char* name : {"config.toml", "fitness.csv", "checkpoint.json", "summary.json"})
    if (fs::exists(path + "/" + name, ec)) return true;
  return false;
}

// the stream's state after a write: a failure is "cannot write FILE: reason"
void CheckStream(const std::ofstream& out, const std::string& file) {
  if (!out) throw WriteError(file, errno != 0 ? errno : EIO);
}

// `path`, made if missing; throws evorof::Error when it cannot be
const std::string& MadeDirectory(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw Error(SourceLocation{path, 0, ""}, "cannot create run directory: " + ec.message());
  return path;
}

// `path`, an existing directory; throws evorof::Error when it is not one
const std::string& ExistingDirectory(const std::string& path) {
  if (!fs::is_directory(path)) throw Error(SourceLocation{path, 0, ""}, "no such run directory");
  return path;
}

}  // namespace

std::string RunDirectory::UnusedPath(const std::string& base) {
  std::string path = base;
  for (int n = 2; HoldsRun(path); ++n) path = base + "-" + std::to_string(n);
  return path;
}

RunDirectory::RunDirectory(std::string path, ExistingRun existing)
    : path_(std::move(path)), lock_(MadeDirectory(path_)) {
  std::error_code ec;
  if (HoldsRun(path_)) {
    if (existing == ExistingRun::kRefuse)
      throw Error(SourceLocation{path_, 0, "--out"},
                  "already holds a run: give --force to replace it or --resume " + path_ +
                      " to continue it");
    // the previous run's files, so that nothing of it stays beside the new one
    for (const char* name : kRunFiles) fs::remove(path_ + "/" + name, ec);
    for (const auto& entry : fs::directory_iterator(path_, ec)) {
      const fs::path& p = entry.path();
      const std::string name = p.filename().string();
      // the logs of the other ranks of an MPI job too (docs/distributed.md)
      if (p.extension() == ".csv" || p.extension() == ".tmp" ||
          (name.rfind("log-rank-", 0) == 0 && p.extension() == ".txt"))
        fs::remove(p, ec);
    }
    fs::remove_all(path_ + "/best", ec);
    if (HoldsRun(path_)) throw Error(SourceLocation{path_, 0, "--force"}, "cannot clear the run");
  }
  fs::create_directories(path_ + "/best", ec);
  if (ec) throw Error(SourceLocation{path_, 0, ""}, "cannot create run directory: " + ec.message());
  BeginEvaluations({});
}

RunDirectory::RunDirectory(std::string path, ExistingTag)
    : path_(std::move(path)), lock_(ExistingDirectory(path_)) {}

RunDirectory RunDirectory::Existing(std::string path) {
  return RunDirectory(std::move(path), ExistingTag{});
}

nlohmann::json RunDirectory::FileLengths() {
  Flush();
  auto length = [](std::ofstream& out) -> std::int64_t {
    if (!out.is_open()) return 0;
    out.flush();
    return static_cast<std::int64_t>(out.tellp());
  };
  return {{"fitness.csv", length(fitness_)}, {"generations.csv", length(generations_)}};
}

void RunDirectory::ResumeEvaluations(const std::vector<std::string>& metric_names,
                                     const nlohmann::json& lengths) {
  metric_names_ = metric_names;
  for (const char* name : {"fitness.csv", "generations.csv"}) {
    const std::string file = path_ + "/" + name;
    const std::int64_t length = lengths.value(name, std::int64_t{0});
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    if (length == 0) continue;  // not started yet: begun anew on first use
    if (ec || static_cast<std::int64_t>(size) < length)
      throw Error(SourceLocation{file, 0, ""}, "shorter than the checkpoint says (" +
                                                   std::to_string(length) +
                                                   " bytes): the run directory was changed");
    // rows written after the checkpoint are written again
    std::filesystem::resize_file(file, static_cast<std::uintmax_t>(length), ec);
    if (ec) throw Error(SourceLocation{file, 0, ""}, "cannot shorten: " + ec.message());
  }
  fitness_.close();
  if (lengths.value("fitness.csv", std::int64_t{0}) == 0) {
    BeginEvaluations(metric_names);
  } else {
    fitness_.open(path_ + "/fitness.csv", std::ios::app);
    if (!fitness_) throw WriteError(path_ + "/fitness.csv", errno);
  }
  if (lengths.value("generations.csv", std::int64_t{0}) > 0) {
    generations_.open(path_ + "/generations.csv", std::ios::app);
    if (!generations_) throw WriteError(path_ + "/generations.csv", errno);
  }
}

void RunDirectory::WriteCheckpoint(const nlohmann::json& checkpoint) {
  WriteFile("checkpoint.json", checkpoint.dump(1) + "\n");
}

bool RunDirectory::Finished(const nlohmann::json& summary) {
  if (!summary.is_object() || summary.contains("error")) return false;
  const auto reason = summary.find("stop_reason");
  return reason == summary.end() || !reason->is_string() || *reason != "interrupted";
}

nlohmann::json RunDirectory::ReadCheckpoint(const std::string& path) {
  const std::string file = path + "/checkpoint.json";
  if (!std::filesystem::exists(file)) return nullptr;
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != "evorof-checkpoint 1")
    throw Error(SourceLocation{file, 0, ""}, "not a checkpoint of this version");
  return j;
}

void RunDirectory::BeginEvaluations(const std::vector<std::string>& metric_names) {
  metric_names_ = metric_names;
  fitness_.close();
  fitness_.open(path_ + "/fitness.csv", std::ios::trunc);
  if (!fitness_) throw WriteError(path_ + "/fitness.csv", errno);
  fitness_ << "evaluation,generation,island,individual,parents,fitness,genome_size";
  for (const std::string& name : metric_names_) fitness_ << ',' << name;
  fitness_ << '\n';
  CheckStream(fitness_, path_ + "/fitness.csv");
}

namespace {

std::string Number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace

void RunDirectory::AppendGeneration(std::int64_t generation, std::int64_t evaluations,
                                    const std::vector<double>& island_mean,
                                    const std::vector<double>& island_best, double best_ever) {
  if (!generations_.is_open()) {
    generations_.open(path_ + "/generations.csv", std::ios::trunc);
    if (!generations_) throw WriteError(path_ + "/generations.csv", errno);
    generations_ << "generation,evaluations,island,mean,best,best_ever\n";
  }
  for (std::size_t i = 0; i < island_mean.size(); ++i)
    generations_ << generation << ',' << evaluations << ',' << i << ',' << Number(island_mean[i])
                 << ',' << Number(island_best[i]) << ',' << Number(best_ever) << '\n';
  generations_.flush();
  CheckStream(generations_, path_ + "/generations.csv");
}

RunDirectory::~RunDirectory() { fitness_.flush(); }  // errors were reported by Flush

void RunDirectory::WriteFile(const std::string& name, const std::string& text) {
  WriteFileAtomically(path_ + "/" + name, text);
}

void RunDirectory::WriteConfig(const toml::table& resolved) {
  std::ostringstream text;
  text << "# resolved configuration: every key with the value used\n" << resolved << "\n";
  WriteFile("config.toml", text.str());
}

void RunDirectory::AppendEvaluation(const EvaluationRow& row) {
  char fitness[40];
  std::snprintf(fitness, sizeof fitness, "%.17g", row.fitness);
  fitness_ << row.evaluation << ',' << row.generation << ',' << row.island << ',' << row.individual
           << ',' << row.parents << ',' << fitness << ',' << row.genome_size;
  // the metrics in the declared column order (an absent one is left empty)
  for (const std::string& name : metric_names_) {
    fitness_ << ',';
    if (!row.metrics) continue;
    for (const Metric& m : *row.metrics)
      if (m.name == name) {
        fitness_ << Number(m.value);
        break;
      }
  }
  fitness_ << '\n';
  CheckStream(fitness_, path_ + "/fitness.csv");
}

void RunDirectory::Flush() {
  if (!fitness_.is_open()) return;
  fitness_.flush();
  CheckStream(fitness_, path_ + "/fitness.csv");
}

void RunDirectory::WriteBest(int island, const std::string& genome_text) {
  WriteFile("best/island-" + std::to_string(island) + ".genome", genome_text);
}

void RunDirectory::WriteChampion(const std::string& genome_text) {
  WriteFile("best/champion.genome", genome_text);
}

void RunDirectory::WriteSummary(const nlohmann::json& summary) {
  summary_written_ = true;  // tried: a second attempt after a failed write would fail too
  // text from outside (an error quoting a protocol line) never stops the summary
  WriteFile("summary.json",
            summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace evorof
