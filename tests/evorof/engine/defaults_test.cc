// The engine's defaults (docs/configuration.md, "Defaults"):
// - every CGE mutation default has one value: the options structs of evorof/genome/mutation.h,
//   the [controller] reader (the resolved config.toml of `evorof run` on a file with only
//   [environment] and [stop]) and the table of docs/controllers.md agree;
// - one seed of the external double pole (tests/evorof/wrapper/double_pole_env.cc) is solved
//   by a file with only [environment] and [stop].
// The 10-seed checks of all three minimal files are the slow test evorof_defaults_slow.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <toml++/toml.h>
#include "tests/common/last_json_line.h"
#include "tests/common/scratch_dir.h"

#include "evorof/genome/mutation.h"

namespace evorof {
namespace {

std::string Bin() {
  const char* bin = std::getenv("EVOROF_BIN");
  return bin ? bin : "build/bin";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// runs `evorof run FILE --out DIR --quiet ARGS`; the exit code, stdout into `out`
int RunEvorof(const std::string& file, const std::string& dir, const std::string& args,
              std::string& out) {
  const std::string stdout_file = dir + ".out";
  const std::string command = Bin() + "/evorof run " + file + " --out " + dir + " --quiet " + args +
                              " > " + stdout_file + " 2>&1";
  const int status = std::system(command.c_str());
  out = Slurp(stdout_file);
  return WEXITSTATUS(status);
}

nlohmann::json LastLine(const std::string& text) { return evorof::testing::LastJsonLine(text); }

// the default column of the key rows of docs/controllers.md's first table
std::map<std::string, std::string> DocumentedDefaults() {
  std::ifstream in("docs/controllers.md");
  std::map<std::string, std::string> defaults;
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("## Keys of every CGE controller", 0) == 0) {
      in_table = true;
      continue;
    }
    if (in_table && line.rfind("## ", 0) == 0) break;
    if (!in_table || line.rfind("| `", 0) != 0) continue;
    const std::size_t key_end = line.find('`', 3);
    const std::size_t cell = line.find('|', key_end);
    const std::size_t cell_end = line.find('|', cell + 1);
    std::string value = line.substr(cell + 1, cell_end - cell - 1);
    value.erase(0, value.find_first_not_of(' '));
    value.erase(value.find_last_not_of(' ') + 1);
    defaults[line.substr(3, key_end - 3)] = value;
  }
  return defaults;
}

TEST(Defaults, MutationDefaultsAgreeInStructReaderAndDocs) {
  const test_support::ScratchDir scratch("evorof_defaults_resolved");
  const std::string dir = scratch / "run";
  const std::string file = dir + ".toml";
  {
    std::ofstream f(file);
    f << "[environment]\ntype = \"xor\"\n\n[stop]\nmax_evaluations = 1\n";
  }
  std::string out;
  ASSERT_EQ(RunEvorof(file, dir, "", out), 0) << out;
  const toml::table resolved = toml::parse_file(dir + "/config.toml");
  const std::map<std::string, std::string> documented = DocumentedDefaults();
  ASSERT_FALSE(documented.empty()) << "no key table found in docs/controllers.md";

  const WeightMutationOptions w;
  const StructuralMutationOptions s;
  const std::map<std::string, double> declared = {
      {"add_recurrent_jumper_probability", s.add_recurrent_probability},
      {"add_forward_jumper_probability", s.add_forward_probability},
      {"add_subgenome_probability", s.add_subgenome_probability},
      {"remove_gene_probability", s.remove_gene_probability},
      {"subgenome_input_fraction", s.subgenome_input_fraction},
      {"weight_mutation_probability", w.probability},
      {"weight_sigma", w.sigma},
      {"weight_replace_probability", w.replace_probability},
      {"initial_weight_range", w.initial_range},
      {"weight_limit", w.limit},
  };
  for (const auto& [key, value] : declared) {
    const std::optional<double> read = resolved["controller"][key].value<double>();
    ASSERT_TRUE(read.has_value()) << key << " missing from the resolved config.toml";
    EXPECT_EQ(*read, value) << key
                            << ": the [controller] reader's default differs from the "
                               "options struct's";
    ASSERT_TRUE(documented.count(key)) << key << " missing from docs/controllers.md";
    EXPECT_EQ(std::stod(documented.at(key)), value)
        << key << ": docs/controllers.md says " << documented.at(key);
  }
  const std::optional<bool> self = resolved["controller"]["recurrent_self"].value<bool>();
  ASSERT_TRUE(self.has_value());
  EXPECT_EQ(*self, s.recurrent_self);
  EXPECT_EQ(documented.at("recurrent_self"), s.recurrent_self ? "`true`" : "`false`");
}

// one seed of the external double pole with the engine's defaults (seed 7: 1,117 evaluations)
TEST(Defaults, ExternalDoublePoleIsSolvedWithTheDefaults) {
  const test_support::ScratchDir scratch("evorof_defaults_external");
  const std::string dir = scratch / "run";
  const std::string env =
      (std::filesystem::absolute(Bin()) / ".." / "tests" / "evorof_double_pole_env").string();
  ASSERT_TRUE(std::filesystem::exists(env)) << env;
  std::string out;
  ASSERT_EQ(RunEvorof("tests/evorof/engine/defaults/pole_double_external.toml", dir,
                      "--seed 7 --set 'environment.command=\"" + env + "\"'", out),
            0)
      << out;
  const nlohmann::json summary = LastLine(out);
  EXPECT_TRUE(summary["solved"].get<bool>()) << out;
  EXPECT_LE(summary["evaluations"].get<long>(), 10000) << out;
  EXPECT_EQ(summary["best_fitness"].get<double>(), 10000.0) << out;
  // nothing but [environment] and [stop] in the file
  const toml::table file =
      toml::parse_file("tests/evorof/engine/defaults/pole_double_external.toml");
  for (const auto& [key, value] : file) {
    (void)value;
    EXPECT_TRUE(key.str() == "environment" || key.str() == "stop") << key.str();
  }
}

}  // namespace
}  // namespace evorof
