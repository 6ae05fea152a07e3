#include "evorof/common/registry.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "evorof/common/config_section.h"
#include "evorof/common/error.h"
#include "evorof/control/evolvable.h"
#include "evorof/engine/selection.h"
#include "evorof/fitness/fitness.h"
#include "evorof/wrapper/environment.h"

namespace evorof {
namespace {

std::string ErrorOf(const auto& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RegistryTest, ANameIsRegisteredOnceAndFoundByName) {
  Registry<int> registry("colour");
  registry.Register("red", 1);
  registry.Register("blue", 2);
  EXPECT_TRUE(registry.Has("red"));
  EXPECT_FALSE(registry.Has("green"));
  EXPECT_EQ(registry.Get("blue", {}), 2);
  ASSERT_NE(registry.Find("red"), nullptr);
  EXPECT_EQ(*registry.Find("red"), 1);
  EXPECT_EQ(registry.Find("green"), nullptr);
  try {
    registry.Register("red", 3);
    FAIL() << "a second registration of red was accepted";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "colour 'red' registered twice");
  }
  EXPECT_EQ(registry.Get("red", {}), 1);  // the first entry stays
}

TEST(RegistryTest, NamesAreSortedWhateverTheRegistrationOrder) {
  Registry<int> registry("colour");
  registry.Register("red", 1);
  registry.Register("blue", 2);
  registry.Register("green", 3);
  EXPECT_EQ(registry.Names(), (std::vector<std::string>{"blue", "green", "red"}));
  // registration order is kept for visits
  ASSERT_EQ(registry.entries().size(), 3u);
  EXPECT_EQ(registry.entries()[0].first, "red");
}

TEST(RegistryTest, AnUnknownNameIsOneErrorListingTheNamesSorted) {
  Registry<int> registry("colour");
  registry.Register("red", 1);
  registry.Register("blue", 2);
  EXPECT_EQ(ErrorOf([&] {
              registry.Get("purple", SourceLocation{"c.toml", 3, "paint.colour"});
            }),
            "c.toml:3: paint.colour: unknown colour 'purple'; known: blue, red");
  EXPECT_EQ(ErrorOf([&] {
              registry.Get("rde", SourceLocation{"c.toml", 3, "paint.colour"});
            }),
            "c.toml:3: paint.colour: unknown colour 'rde' (did you mean `red`?); known: blue, red");
  // names the caller handles itself are listed among them
  EXPECT_EQ(ErrorOf([&] { registry.Get("purple", {}, {"clear"}); }),
            "unknown colour 'purple'; known: blue, clear, red");
}

// the four registries of evorof behave alike
TEST(RegistryTest, EveryRegistryOfEvorofRefusesADuplicateAndListsItsNames) {
  EXPECT_THROW(EnvironmentRegistry::Instance().Register("xor", {}), std::logic_error);
  EXPECT_THROW(ControllerFactory::Instance().Register("ann", {}), std::logic_error);
  EXPECT_THROW(FitnessRegistry::Instance().Register("reported", {}), std::logic_error);
  EXPECT_THROW(SelectionRegistry::Instance().Register("tournament", {}), std::logic_error);

  EXPECT_EQ(ControllerFactory::Instance().Names(), (std::vector<std::string>{"ann", "cpg", "sine", "snn"}));
  EXPECT_EQ(SelectionRegistry::Instance().Names(),
            (std::vector<std::string>{"cma_es", "generational", "tournament"}));
  const std::vector<std::string> environments = EnvironmentRegistry::Instance().Names();
  EXPECT_EQ(environments, (std::vector<std::string>{"pole_double_markov", "pole_double_nonmarkov",
                                                    "pole_single", "xor"}));

  ConfigSection section(nullptr, "x.toml", "s", nullptr);
  EXPECT_EQ(ErrorOf([&] { EnvironmentRegistry::Instance().Make("xxor", section); }),
            "x.toml: s.type: unknown environment 'xxor' (did you mean `xor`?); known: external, "
            "pole_double_markov, pole_double_nonmarkov, pole_single, xor");
  EXPECT_EQ(ErrorOf([&] {
              ControllerFactory::Instance().Make("gru", section, {2, 1});
            }),
            "x.toml: s.type: unknown controller type 'gru'; known: ann, cpg, sine, snn");
  EXPECT_EQ(ErrorOf([&] { MakeSelection("roulette", section, 10); }),
            "x.toml: s.type: unknown selection scheme 'roulette'; known: cma_es, generational, "
            "tournament");
  EXPECT_EQ(ErrorOf([&] {
              FitnessByName("fastest", SourceLocation{"x.toml", 0, "s.function"});
            }),
            "x.toml: s.function: unknown fitness function 'fastest'; known: balance_fraction, "
            "balance_steps, gruau_damping, metric:NAME, reported, sum_squared_error, xor_neat");
}

}  // namespace
}  // namespace evorof
