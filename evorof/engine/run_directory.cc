#include "evorof/engine/run_directory.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "evorof/common/error.h"

namespace evorof {

RunDirectory::RunDirectory(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  std::filesystem::create_directories(path_ + "/best", ec);
  if (ec) throw Error(SourceLocation{path_, 0, ""}, "cannot create run directory: " + ec.message());
  fitness_.open(path_ + "/fitness.csv", std::ios::trunc);
  if (!fitness_) throw Error(SourceLocation{path_ + "/fitness.csv", 0, ""}, "cannot write");
  fitness_ << "evaluation,generation,island,individual,parents,fitness,genome_size\n";
}

RunDirectory::~RunDirectory() { fitness_.flush(); }

void RunDirectory::WriteFile(const std::string& name, const std::string& text) {
  const std::string file = path_ + "/" + name;
  const std::string temporary = file + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << text;
    if (!out) throw Error(SourceLocation{temporary, 0, ""}, "cannot write");
  }
  // replace atomically so a reader never sees half a file
  std::error_code ec;
  std::filesystem::rename(temporary, file, ec);
  if (ec) throw Error(SourceLocation{file, 0, ""}, "cannot write: " + ec.message());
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
           << ',' << row.parents << ',' << fitness << ',' << row.genome_size << '\n';
}

void RunDirectory::Flush() { fitness_.flush(); }

void RunDirectory::WriteBest(int island, const std::string& genome_text) {
  WriteFile("best/island-" + std::to_string(island) + ".genome", genome_text);
}

void RunDirectory::WriteChampion(const std::string& genome_text) {
  WriteFile("best/champion.genome", genome_text);
}

void RunDirectory::WriteSummary(const nlohmann::json& summary) {
  WriteFile("summary.json", summary.dump(2) + "\n");
}

}  // namespace evorof
