#pragma once
// What the tests of the wheeled tasks (collision avoidance, the coordinated pair) share:
// an experiment of one environment type from a few [environment] keys, a controller that
// drives both wheels at fixed outputs, and the check that an environment's docs table is its
// declaration.

#include <string>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "evorof/common/options.h"
#include "evorof/engine/experiment.h"
#include "tests/common/docs_block.h"
#include "tests/common/function_controller.h"

namespace evorof::testing {

/// An experiment of environment `type` (registered) with `environment_keys`, stopping after 10
/// evaluations; `file` names it in errors.
inline Experiment BuildTask(const std::string& type, const std::string& environment_keys,
                            const std::string& file) {
  const toml::table table =
      toml::parse("[environment]\ntype = '" + type + "'\n" + environment_keys +
                  "\n[stop]\nmax_evaluations = 10\n");
  return BuildExperiment(table, file, FactoryControllers(), FactoryLoader());
}

/// Drives the left and right wheels at fixed outputs.
inline FunctionController Wheels(const ControllerShape& shape, double left, double right) {
  return FunctionController(shape, [=](auto, std::span<double> out) {
    out[0] = left;
    out[1] = right;
  });
}

/// The keys table between `<!-- keys:BLOCK -->` marks of docs/applications.md is made from
/// `settings`' declaration, and names every [environment] key `experiment` resolved.
template <class Settings>
void ExpectKeysTableIsTheDeclaration(Settings settings, const std::string& block,
                                     Experiment& experiment) {
  const std::string table = FieldsMarkdown(settings);
  EXPECT_EQ(DocsBlock("docs/applications.md", block), table)
      << "paste this table into docs/applications.md:\n"
      << table;
  for (auto&& [key, value] : *experiment.resolved["environment"].as_table()) {
    if (key.str() == "type" || key.str() == "workers") continue;
    // a table of keys (the engines' own) is documented by its keys, `ode.iterations` ...
    const std::string name = std::string(key.str()) + (value.is_table() ? "." : "` |");
    EXPECT_NE(table.find("| `" + name), std::string::npos) << key.str();
  }
}

}  // namespace evorof::testing
