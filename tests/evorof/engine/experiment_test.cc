#include "evorof/engine/cma_es_selection.h"
#include "evorof/engine/experiment.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "tests/common/docs_block.h"
#include "tests/evorof/engine/test_evolvable.h"

namespace evorof {
namespace {

using namespace std::string_view_literals;

// the test controller: a vector as long as the environment has outputs
ControllerMakeFunction VectorControllers() {
  return [](const std::string& type, ConfigSection& config, const ControllerShape& shape) {
    if (type != "vector")
      throw Error(SourceLocation{config.file(), 0, "controller.type"}, "unknown");
    const double sigma = config.Number("sigma", 0.1, 0.0, 10.0);
    return std::make_unique<testing::VectorEvolvable>(shape.outputs, sigma);
  };
}

std::string ErrorOf(const std::string& text,
                    const ControllerMakeFunction& make = VectorControllers()) {
  try {
    BuildExperiment(toml::parse(text), "e.toml", make);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kMinimal =
    "[environment]\ntype = \"xor\"\n[stop]\nmax_evaluations = 100\n[controller]\ntype = "
    "\"vector\"\n";

TEST(ExperimentTest, OnlyEnvironmentAndStopGiveARunnableExperimentWithDefaults) {
  Experiment e = BuildExperiment(toml::parse(kMinimal), "e.toml", VectorControllers());
  EXPECT_EQ(e.settings.max_evaluations, 100);
  EXPECT_EQ(e.settings.islands, 1);
  EXPECT_EQ(e.settings.population, 10);
  EXPECT_EQ(e.selections.size(), 1u);
  EXPECT_EQ(e.selections[0]->name(), "tournament");
  EXPECT_EQ(e.wrapper->shape().inputs, 2);
  EXPECT_EQ(e.prototype->shape().outputs, 1);
  // every key is in the resolved configuration
  EXPECT_EQ(e.resolved["run"]["seed"].value<std::int64_t>(), 1);
  EXPECT_EQ(e.resolved["selection"]["tournament_size"].value<std::int64_t>(), 2);
  EXPECT_EQ(e.resolved["fitness"]["function"].value<std::string>(), "xor_neat");
  EXPECT_EQ(e.resolved["controller"]["sigma"].value<double>(), 0.1);
  EXPECT_EQ(e.resolved["environment"]["workers"].value<std::int64_t>(), 1);
  EXPECT_TRUE(e.resolved["stop"]["fitness_threshold"].is_floating_point());
}

TEST(ExperimentTest, ControllerDefaultsToAnn) {
  std::string asked;
  auto make = [&](const std::string& type, ConfigSection&, const ControllerShape& shape) {
    asked = type;
    return std::make_unique<testing::VectorEvolvable>(shape.outputs);
  };
  BuildExperiment(toml::parse("[environment]\ntype = \"pole_double_markov\"\n[stop]\n"sv), "e.toml",
                  make);
  EXPECT_EQ(asked, "ann");
}

TEST(ExperimentTest, UnknownKeysAndSectionsAreNamed) {
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "[evolution]\npopulaton = 3\n"),
            "e.toml:8: evolution.populaton: unknown key (did you mean `population`?)");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "[evolutoin]\n"),
            "e.toml:7: evolutoin: unknown key (did you mean `evolution`?)");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "[selection]\ntype = \"tournament\"\nelites = 1\n"),
            "e.toml:9: selection.elites: unknown key");
  EXPECT_EQ(
      ErrorOf("[environment]\ntype = \"xor\"\nmax_step = 3\n[controller]\ntype = \"vector\"\n"),
      "e.toml:3: environment.max_step: unknown key");
}

TEST(ExperimentTest, OutOfRangeAndUnknownNamesAreErrors) {
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "[evolution]\npopulation = 0\n"),
            "e.toml:8: evolution.population: value 0 is out of range [1, 1000000]");
  EXPECT_EQ(ErrorOf("[environment]\ntype = \"xor\"\n[stop]\nmax_evaluations = -1\n"),
            "e.toml:4: stop.max_evaluations: value -1 is out of range [1, 1000000000000]");
  EXPECT_NE(ErrorOf("[environment]\ntype = \"xxor\"\n").find("unknown environment 'xxor'"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(std::string(kMinimal) + "[fitness]\nfunction = \"nope\"\n").find("fitness.function"),
      std::string::npos);
  EXPECT_EQ(ErrorOf("[stop]\nmax_evaluations = 5\n"),
            "e.toml: environment.type: required key is missing");
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "[selection]\ntype = \"roulette\"\n")
                .find("selection.type: unknown selection scheme 'roulette'; known: cma_es, generational, "
                      "tournament"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[environment]\ntype = \"xor\"\nworkers = 2\n").find("environment.workers"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "[evolution]\nvalidated_finalists = 3\n"),
            "e.toml:8: evolution.validated_finalists: the environment 'xor' has no validation (0: "
            "off)");
  // a metric the environment does not report would make every fitness -inf
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "[fitness]\nfunction = \"metric:error\"\n"),
            "e.toml:8: fitness.function: the environment 'xor' has no metric 'error': it reports "
            "none");
}

// every key read outside [controller] (documented in controllers.md) is in configuration.md
TEST(ExperimentTest, EveryKeyIsDocumented) {
  std::ifstream in("docs/configuration.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string docs = text.str();
  ASSERT_FALSE(docs.empty());
  const std::vector<std::string> files = {
      "[environment]\ntype = \"xor\"\n",
      "[environment]\ntype = \"pole_single\"\n[selection]\ntype = \"tournament\"\n",
      "[environment]\ntype = \"pole_double_markov\"\n",
      "[environment]\ntype = \"pole_double_nonmarkov\"\n",
      "[environment]\ntype = \"external\"\n"
      "command = \"/usr/bin/python3 tests/evorof/wrapper/env_target.py\"\n"};
  int keys = 0;
  for (const std::string& file : files) {
    Experiment e = BuildExperiment(toml::parse(file + "[controller]\ntype = \"vector\"\n"),
                                   "e.toml", VectorControllers());
    e.wrapper->Close();
    for (auto&& [section, table] : e.resolved) {
      if (section.str() == "controller") continue;
      ASSERT_TRUE(table.is_table());
      std::string heading = "## `[";
      heading.append(section.str()).append("]`");
      EXPECT_NE(docs.find(heading), std::string::npos) << heading;
      for (auto&& [key, value] : *table.as_table()) {
        ++keys;
        std::string quoted = "`";
        quoted.append(key.str()).push_back('`');
        EXPECT_NE(docs.find(quoted), std::string::npos)
            << section.str() << "." << key.str() << " is not in docs/configuration.md";
      }
    }
  }
  EXPECT_GT(keys, 60);
}

TEST(ExperimentTest, StopAndEvolutionKeysAreDeclaredOnceAndDocumented) {
  EngineSettings defaults;
  FieldTable stop{defaults, [](EngineSettings& s, auto& v) { s.StopFields(v); }};
  FieldTable evolution{defaults, [](EngineSettings& s, auto& v) { s.EvolutionFields(v); }};
  const std::string stop_table = FieldsMarkdown(stop), evolution_table = FieldsMarkdown(evolution);
  EXPECT_EQ(testing::DocsBlock("docs/configuration.md", "stop"), stop_table)
      << "paste this table into docs/configuration.md:\n"
      << stop_table;
  EXPECT_EQ(testing::DocsBlock("docs/configuration.md", "evolution"), evolution_table)
      << "paste this table into docs/configuration.md:\n"
      << evolution_table;
  const RunSettings run;
  const std::string run_table = FieldsMarkdown(run);
  EXPECT_EQ(testing::DocsBlock("docs/configuration.md", "run"), run_table)
      << "paste this table into docs/configuration.md:\n"
      << run_table;
  const GenerationalOptions generational;
  const TournamentOptions tournament;
  const std::string generational_table = FieldsMarkdown(generational),
                    tournament_table = FieldsMarkdown(tournament);
  EXPECT_EQ(testing::DocsBlock("docs/configuration.md", "generational"), generational_table)
      << "paste this table into docs/configuration.md:\n"
      << generational_table;
  EXPECT_EQ(testing::DocsBlock("docs/configuration.md", "tournament"), tournament_table)
      << "paste this table into docs/configuration.md:\n"
      << tournament_table;
  const CmaEsSelectionOptions cma_es;
  const std::string cma_es_table = FieldsMarkdown(cma_es);
  EXPECT_EQ(testing::DocsBlock("docs/configuration.md", "cma_es"), cma_es_table)
      << "paste this table into docs/configuration.md:\n"
      << cma_es_table;
}

TEST(ExperimentTest, CmaEsSelectionNeedsAnExploitationPhase) {
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "[selection]\ntype = \"cma_es\"\n")
                .find("selection.type: cma_es searches in EANT's exploitation phase: set "
                      "[evolution] exploitation_generations"),
            std::string::npos);
  Experiment e = BuildExperiment(
      toml::parse(std::string(kMinimal) +
                  "[evolution]\nexploitation_generations = 5\n[selection]\ntype = \"cma_es\"\n"
                  "sigma = 0.2\n"),
      "e.toml", VectorControllers());
  EXPECT_EQ(e.selections.at(0)->name(), "cma_es");
}

TEST(ExperimentTest, LogLevelsPerModule) {
  Experiment e = BuildExperiment(
      toml::parse(std::string(kMinimal) + "[run]\nlog_level = \"warn,engine=debug\"\n"), "e.toml",
      VectorControllers());
  EXPECT_EQ(e.log_level, "warn,engine=debug");
  EXPECT_NE(ErrorOf(std::string(kMinimal) + "[run]\nlog_level = \"info,engine=loud\"\n")
                .find("run.log_level: 'engine=loud'"),
            std::string::npos);
}

TEST(ExperimentTest, OverridesSetValuesAndRejectMalformedOnes) {
  toml::table table = toml::parse(kMinimal);
  ApplyOverride(table, "stop.max_evaluations=250");
  ApplyOverride(table, "selection.type=tournament");
  ApplyOverride(table, "evolution.islands=3");
  ApplyOverride(table, "controller.sigma=0.25");
  Experiment e = BuildExperiment(table, "e.toml", VectorControllers());
  EXPECT_EQ(e.settings.max_evaluations, 250);
  EXPECT_EQ(e.selections.size(), 3u);
  EXPECT_EQ(e.selections[0]->name(), "tournament");
  EXPECT_EQ(e.resolved["controller"]["sigma"].value<double>(), 0.25);
  for (const char* bad : {"nokey", "=3", "stop..x=1", "stop.max evaluations=2"}) {
    try {
      ApplyOverride(table, bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const Error& error) {
      EXPECT_NE(std::string(error.what()).find("--set"), std::string::npos) << error.what();
    }
  }
  EXPECT_THROW(ApplyOverride(table, "stop.max_evaluations.x=1"), Error);
}

TEST(ExperimentTest, MistakesInOverridesNameSetNotTheFile) {
  auto error_of = [](const std::string& assignment) {
    toml::table table = toml::parse(kMinimal);
    ApplyOverride(table, assignment);
    try {
      BuildExperiment(table, "e.toml", VectorControllers());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("evolution.populaton=3"),
            "--set: evolution.populaton: unknown key (did you mean `population`?)");
  EXPECT_EQ(error_of("evolution.population=0"),
            "--set: evolution.population: value 0 is out of range [1, 1000000]");
  EXPECT_EQ(error_of("evolutoin.population=3"),
            "--set: evolutoin: unknown key (did you mean `evolution`?)");
  EXPECT_EQ(error_of("controller.sigma=text with \"quotes\""),
            "--set: controller.sigma: expected a number");
  EXPECT_EQ(error_of("controller.sigma=0.5"), "");
}

TEST(ExperimentTest, LoadReportsMissingFilesAndAppliesTheSeed) {
  try {
    LoadExperiment("no/such/experiment.toml", {}, VectorControllers());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "no/such/experiment.toml: no such file");
  }
  ExperimentOptions options;
  options.seed = 1234;
  options.overrides = {"controller.sigma=0.5"};
  Experiment e =
      LoadExperiment("tests/evorof/engine/vector_xor.toml", options, VectorControllers());
  EXPECT_EQ(e.settings.seed, 1234u);
  EXPECT_EQ(e.resolved["run"]["seed"].value<std::int64_t>(), 1234);
  EXPECT_EQ(e.resolved["controller"]["sigma"].value<double>(), 0.5);
}

}  // namespace
}  // namespace evorof
