#include "evorof/common/config_section.h"

#include <gtest/gtest.h>

#include "evorof/common/error.h"
#include "tests/common/error_of.h"

namespace evorof {
namespace {

using namespace std::string_view_literals;

const auto ErrorOf = &test_support::ErrorOf<Error>;

TEST(ConfigSectionTest, ReadsValuesAndDefaultsIntoResolved) {
  toml::table file = toml::parse("[stop]\nmax_evaluations = 500\nfitness_threshold = 3.9\n"sv);
  toml::table resolved;
  ConfigSection stop(file["stop"].as_table(), "x.toml", "stop", &resolved);
  EXPECT_EQ(stop.Integer("max_evaluations", 100, 1, 1000000), 500);
  EXPECT_DOUBLE_EQ(stop.Number("fitness_threshold", 1.0, -1e9, 1e9), 3.9);
  EXPECT_EQ(stop.Integer("max_generations", 77, 1, 1000), 77);
  stop.Finish();
  EXPECT_EQ(resolved["stop"]["max_generations"].value<std::int64_t>(), 77);
  EXPECT_EQ(resolved["stop"]["max_evaluations"].value<std::int64_t>(), 500);
}

TEST(ConfigSectionTest, UnknownKeyNamesFileLineAndKey) {
  toml::table file = toml::parse("[stop]\nmax_evaluations = 5\nmax_evalutions = 6\n"sv);
  ConfigSection stop(file["stop"].as_table(), "x.toml", "stop", nullptr);
  stop.Integer("max_evaluations", 1, 1, 10);
  EXPECT_EQ(ErrorOf([&] { stop.Finish(); }),
            "x.toml:3: stop.max_evalutions: unknown key (did you mean `max_evaluations`?)");
}

TEST(ConfigSectionTest, UnknownKeySuggestsOnlyANearKey) {
  toml::table file = toml::parse("[stop]\nmax_generatons = 5\nwall = 6\n"sv);
  ConfigSection stop(file["stop"].as_table(), "x.toml", "stop", nullptr);
  stop.Integer("max_generations", 1, 1, 10);
  stop.Integer("max_evaluations", 1, 1, 10);
  EXPECT_EQ(ErrorOf([&] { stop.Finish(); }),
            "x.toml:2: stop.max_generatons: unknown key (did you mean `max_generations`?)");
  toml::table far = toml::parse("[stop]\nwall = 6\n"sv);
  ConfigSection other(far["stop"].as_table(), "x.toml", "stop", nullptr);
  other.Integer("max_generations", 1, 1, 10);
  EXPECT_EQ(ErrorOf([&] { other.Finish(); }), "x.toml:2: stop.wall: unknown key");
  EXPECT_EQ(DidYouMean("--seeds", {"--seed", "--out"}), " (did you mean `--seed`?)");
  EXPECT_EQ(DidYouMean("--x", {"--seed", "--out"}), "");
}

TEST(ConfigSectionTest, IgnoredKeysPassFinish) {
  toml::table file = toml::parse("[c]\ndt_ms = 1\nsigma = 2\nbad = 3\n"sv);
  ConfigSection c(file["c"].as_table(), "x.toml", "c", nullptr);
  c.Number("sigma", 1, 0, 10);
  EXPECT_EQ(c.Ignore({"dt_ms", "sigma", "absent"}), std::vector<std::string>{"dt_ms"});
  EXPECT_EQ(ErrorOf([&] { c.Finish(); }), "x.toml:4: c.bad: unknown key");
}

TEST(ConfigSectionTest, OutOfRangeAndWrongType) {
  toml::table file = toml::parse("[a]\nn = -3\ns = 4\nx = \"many\"\n"sv);
  ConfigSection a(file["a"].as_table(), "y.toml", "a", nullptr);
  EXPECT_EQ(ErrorOf([&] { a.Integer("n", 1, 0, 10); }),
            "y.toml:2: a.n: value -3 is out of range [0, 10]");
  EXPECT_EQ(ErrorOf([&] { a.String("s", ""); }), "y.toml:3: a.s: expected a string");
  EXPECT_EQ(ErrorOf([&] { a.Number("x", 0, 0, 1); }), "y.toml:4: a.x: expected a number");
}

TEST(ConfigSectionTest, AllowedStringsAndNestedSections) {
  toml::table file = toml::parse("[c]\ntype = \"snn\"\n[c.neuron]\npreset = \"RS\"\n"sv);
  toml::table resolved;
  ConfigSection c(file["c"].as_table(), "z.toml", "c", &resolved);
  EXPECT_EQ(c.String("type", "ann", {"ann", "snn"}), "snn");
  ConfigSection neuron = c.Section("neuron");
  EXPECT_EQ(neuron.String("preset", "FS", {"RS", "FS"}), "RS");
  neuron.Finish();
  c.Finish();
  EXPECT_EQ(resolved["c"]["neuron"]["preset"].value<std::string>(), "RS");
  toml::table bad = toml::parse("[c]\ntype = \"gru\"\n"sv);
  ConfigSection c2(bad["c"].as_table(), "z.toml", "c", nullptr);
  EXPECT_EQ(ErrorOf([&] {
              c2.String("type", "ann", {"ann", "snn"});
            }),
            "z.toml:2: c.type: 'gru' is not one of: ann, snn");
}

TEST(ConfigSectionTest, MissingFileAndSyntaxError) {
  EXPECT_EQ(ErrorOf([] { ParseTomlFile("no/such.toml"); }), "no/such.toml: no such file");
  const std::string message = ErrorOf([] { ParseTomlFile("tests/evorof/common/bad_syntax.toml"); });
  EXPECT_EQ(message.rfind("tests/evorof/common/bad_syntax.toml:2: ", 0), 0u) << message;
}

}  // namespace
}  // namespace evorof
