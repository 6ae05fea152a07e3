#include "evorof/control/ann_controller.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <tuple>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/common/rng.h"
#include "evorof/control/evolvable.h"
#include "tests/common/docs_block.h"
#include "tests/common/error_of.h"

namespace evorof {
namespace {

using namespace std::string_view_literals;

const auto ErrorOf = &test_support::ErrorOf<Error>;

std::unique_ptr<Evolvable> Make(const std::string& toml, ControllerShape shape,
                                toml::table* resolved = nullptr) {
  toml::table file = toml::parse(toml);
  ConfigSection section(file["controller"].as_table(), "c.toml", "controller", resolved);
  auto controller = ControllerFactory::Instance().Make("ann", section, shape);
  section.Finish();
  return controller;
}

std::vector<double> Outputs(Evolvable& c, const std::vector<std::vector<double>>& inputs) {
  std::vector<double> all, out(static_cast<std::size_t>(c.shape().outputs));
  const std::unique_ptr<Brain> brain = c.MakeBrain();
  for (const auto& in : inputs) {
    brain->Step(0.0, in, out);
    all.insert(all.end(), out.begin(), out.end());
  }
  return all;
}

const std::vector<std::vector<double>> kXorInputs = {{0, 0}, {0, 1}, {1, 0}, {1, 1}};

TEST(ControllerFactoryTest, KnowsAnnAndRejectsUnknownTypes) {
  ControllerFactory& f = ControllerFactory::Instance();
  EXPECT_TRUE(f.Has("ann"));
  EXPECT_FALSE(f.Has("gru"));
  toml::table file;
  ConfigSection section(nullptr, "c.toml", "controller", nullptr);
  const std::string error = ErrorOf([&] { f.Make("gru", section, {2, 1}); });
  EXPECT_EQ(error, "c.toml: controller.type: unknown controller type 'gru'; known: ann, cpg, sine, snn");
  EXPECT_EQ(ErrorOf([&] {
              f.Load("evorof-genome 1 gru\n", "g.txt");
            }).rfind("g.txt:1: header: unknown controller type 'gru'", 0),
            0u);
}

TEST(AnnControllerTest, DefaultsAreMinimalSigmoidAndResolved) {
  toml::table resolved;
  auto c = Make("[controller]\n", {2, 1}, &resolved);
  EXPECT_EQ(c->type(), "ann");
  EXPECT_EQ(c->shape().inputs, 2);
  EXPECT_EQ(c->shape().outputs, 1);
  Rng rng(1);
  c->Initialize(rng);
  EXPECT_EQ(c->size(), 4u);  // neuron, 2 inputs, bias
  EXPECT_EQ(resolved["controller"]["activation"].value<std::string>(), "sigmoid");
  EXPECT_EQ(resolved["controller"]["initialization"].value<std::string>(), "minimal");
  EXPECT_DOUBLE_EQ(*resolved["controller"]["steepness"].value<double>(), 4.924273);
  // outputs of a sigmoid net lie in (0, 1)
  for (double y : Outputs(*c, kXorInputs)) {
    EXPECT_GT(y, 0.0);
    EXPECT_LT(y, 1.0);
  }
}

// a task whose inputs leave out state it depends on gets recurrence unless the file says
TEST(AnnControllerTest, RecurrentByDefaultWhereTheTaskNeedsMemory) {
  ControllerShape shape{3, 1};
  shape.needs_memory = true;
  for (const auto& [text, needs, expected] :
       {std::tuple{"[controller]\n", false, false}, std::tuple{"[controller]\n", true, true},
        std::tuple{"[controller]\nrecurrent = false\n", true, false}}) {
    toml::table resolved;
    shape.needs_memory = needs;
    Make(text, shape, &resolved);
    EXPECT_EQ(resolved["controller"]["recurrent"].value<bool>(), expected) << text << needs;
  }
}

TEST(AnnControllerTest, UnknownAndOutOfRangeKeysAreErrors) {
  EXPECT_EQ(ErrorOf([] {
              Make("[controller]\nweight_sigmaa = 1\n", {2, 1});
            }),
            "c.toml:2: controller.weight_sigmaa: unknown key (did you mean `weight_sigma`?)");
  EXPECT_EQ(ErrorOf([] {
              Make("[controller]\nactivation = \"relu\"\n", {2, 1});
            }).rfind("c.toml:2: controller.activation:", 0),
            0u);
  EXPECT_EQ(ErrorOf([] {
              Make("[controller]\nweight_mutation_probability = 2\n", {2, 1});
            }),
            "c.toml:2: controller.weight_mutation_probability: value 2 is out of range [0, 1]");
  EXPECT_EQ(ErrorOf([] {
              Make("[controller]\nhidden = false\ninitialization = \"hidden-layer\"\n", {2, 1});
            }),
            "c.toml:3: controller.initialization: 'hidden-layer' needs hidden = true");
}

TEST(AnnControllerTest, SerializeLoadRoundTripGivesIdenticalOutputs) {
  auto c = Make(
      "[controller]\nactivation = \"tanh\"\nsteepness = 1.5\nrecurrent = true\n"
      "initialization = \"eant\"\neant_mutations = 6\n",
      {2, 2});
  Rng rng(42);
  c->Initialize(rng);
  for (int i = 0; i < 20; ++i) c->Mutate(rng, true);
  const std::string text = c->Serialize();
  EXPECT_EQ(text.rfind("evorof-genome 1 ann\n", 0), 0u);
  auto loaded = ControllerFactory::Instance().Load(text, "saved.txt");
  EXPECT_EQ(loaded->type(), "ann");
  EXPECT_EQ(loaded->Serialize(), text);
  EXPECT_EQ(Outputs(*loaded, kXorInputs), Outputs(*c, kXorInputs));
  const auto& ann = dynamic_cast<const AnnController&>(*loaded);
  EXPECT_EQ(ann.hidden_activation().kind, ActivationKind::kTanh);
  EXPECT_EQ(ann.output_activation().steepness, 1.5);
}

TEST(AnnControllerTest, LoadErrorsNameTheLine) {
  EXPECT_EQ(ErrorOf([] {
              ControllerFactory::Instance().Load(
                  "evorof-genome 1 ann\ninputs 1\noutputs 1\nactivation relu\nneuron 0 0 1\n"
                  " bias 1\n",
                  "x.txt");
            }),
            "x.txt:4: activation: 'relu' is not one of sigmoid, tanh, linear, step");
  EXPECT_EQ(ErrorOf([] {
              ControllerFactory::Instance().Load(
                  "evorof-genome 1 ann\ninputs 1\noutputs 1\ncolour red\nneuron 0 0 1\n bias 1\n",
                  "x.txt");
            }),
            "x.txt:4: colour: unknown setting");
  // a setting's declared range holds in a genome as in a configuration
  EXPECT_EQ(ErrorOf([] {
              ControllerFactory::Instance().Load(
                  "evorof-genome 1 ann\ninputs 1\noutputs 1\nsteepness 0\nneuron 0 0 1\n"
                  " bias 1\n",
                  "x.txt");
            }),
            "x.txt:4: steepness: value 0 is out of range [1e-06, 1e+06]");
}

TEST(AnnControllerTest, SameSeedSameOperationsBitIdentical) {
  auto run = [] {
    auto c = Make("[controller]\nrecurrent = true\n", {3, 2});
    Rng rng(DeriveSeed(9, "test"));
    c->Initialize(rng);
    auto other = c->Clone();
    other->Initialize(rng);
    for (int g = 0; g < 30; ++g) {
      c->Mutate(rng, g % 2 == 0);
      other->Mutate(rng, true);
      if (g % 5 == 0) c = c->Crossover(*other, rng);
    }
    return c->Serialize();
  };
  EXPECT_EQ(run(), run());
}

TEST(AnnControllerTest, CloneIsExactAndIndependent) {
  auto c = Make(
      "[controller]\nrecurrent = true\nadd_subgenome_probability = 1\n"
      "weight_mutation_probability = 1\n",
      {2, 1});
  Rng rng(3);
  c->Initialize(rng);
  for (int i = 0; i < 10; ++i) c->Mutate(rng, true);
  auto copy = c->Clone();
  EXPECT_EQ(copy->Serialize(), c->Serialize());
  EXPECT_EQ(Outputs(*copy, kXorInputs), Outputs(*c, kXorInputs));
  copy->Mutate(rng, false);
  EXPECT_NE(copy->Serialize(), c->Serialize());
}

}  // namespace
}  // namespace evorof

namespace evorof {
namespace {

int Count(const Evolvable& c, const char* word) {
  const std::string text = c.Serialize();
  int n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

TEST(AnnControllerTest, PerceptronAndFeedForwardSwitches) {
  const std::string rates =
      "add_subgenome_probability = 1\nadd_forward_jumper_probability = 1\n"
      "add_recurrent_jumper_probability = 1\n";
  auto perceptron = Make("[controller]\nhidden = false\n" + rates, {3, 2});
  auto feed_forward = Make("[controller]\n" + rates, {3, 2});
  auto recurrent = Make("[controller]\nrecurrent = true\n" + rates, {3, 2});
  Rng rng(12);
  for (auto* c : {perceptron.get(), feed_forward.get(), recurrent.get()}) {
    c->Initialize(rng);
    for (int i = 0; i < 30; ++i) c->Mutate(rng, true);
  }
  EXPECT_EQ(Count(*perceptron, "neuron "), 2);
  EXPECT_EQ(Count(*perceptron, "  recurrent "), 0);  // gene lines (indented), not settings
  EXPECT_EQ(Count(*feed_forward, "neuron "), 32);
  EXPECT_EQ(Count(*feed_forward, "  recurrent "), 0);
  EXPECT_GT(Count(*recurrent, "  recurrent "), 10);
}

TEST(AnnControllerTest, NonStructuralMutationKeepsTheStructure) {
  auto c = Make(
      "[controller]\nrecurrent = true\nadd_subgenome_probability = 1\n"
      "weight_mutation_probability = 1\ninitialization = \"eant\"\n",
      {2, 1});
  Rng rng(2);
  c->Initialize(rng);
  const std::size_t size = c->size();
  const std::string before = c->Serialize();
  for (int i = 0; i < 10; ++i) c->Mutate(rng, false);
  EXPECT_EQ(c->size(), size);
  EXPECT_NE(c->Serialize(), before);
  c->Mutate(rng, true);
  EXPECT_GT(c->size(), size);
}

TEST(AnnControllerTest, HiddenLayerInitialization) {
  auto c = Make("[controller]\ninitialization = \"hidden-layer\"\nhidden_layer_size = 5\n", {4, 1});
  Rng rng(2);
  c->Initialize(rng);
  EXPECT_EQ(Count(*c, "neuron "), 6);
  EXPECT_EQ(c->size(), 1u + 5u * (1u + 4u + 1u) + 1u);
}

}  // namespace
}  // namespace evorof

namespace evorof {
namespace {

// the example of docs/genome-format.md loads and is an XOR network
TEST(AnnControllerTest, DocumentedExampleGenomeSolvesXor) {
  std::ifstream doc("docs/genome-format.md");
  ASSERT_TRUE(doc) << "run from the repository root";
  std::string line, text;
  bool inside = false;
  while (std::getline(doc, line)) {
    if (line.rfind("```", 0) == 0) {
      if (inside) break;
      inside = true;
      continue;
    }
    if (inside) text += line + "\n";
  }
  ASSERT_EQ(text.rfind("evorof-genome 1 ann\n", 0), 0u) << text;
  auto c = ControllerFactory::Instance().Load(text, "docs/genome-format.md");
  const std::vector<double> y = Outputs(*c, kXorInputs);
  ASSERT_EQ(y.size(), 4u);
  EXPECT_LT(y[0], 0.5);
  EXPECT_GT(y[1], 0.5);
  EXPECT_GT(y[2], 0.5);
  EXPECT_LT(y[3], 0.5);
  EXPECT_EQ(c->Serialize(), text);  // the example is in the writer's own form
}

}  // namespace
}  // namespace evorof

namespace evorof {
namespace {

TEST(CgeOptionsTest, DeclaredOnceAndDocumented) {
  const CgeOptions defaults;
  const std::string table = FieldsMarkdown(defaults);
  EXPECT_EQ(testing::DocsBlock("docs/controllers.md", "cge"), table)
      << "paste this table into docs/controllers.md:\n"
      << table;
}

TEST(AnnOptionsTest, DeclaredOnceAndDocumented) {
  const AnnOptions defaults;
  const std::string table = FieldsMarkdown(defaults);
  EXPECT_EQ(testing::DocsBlock("docs/controllers.md", "ann"), table)
      << "paste this table into docs/controllers.md:\n"
      << table;
}

TEST(AnnOptionsTest, OutputsFollowTheHiddenActivationUnlessGiven) {
  for (const auto& [config, output, steepness] :
       {std::tuple{"activation = \"tanh\"\nsteepness = 2\n", ActivationKind::kTanh, 2.0},
        std::tuple{"activation = \"tanh\"\noutput_activation = \"linear\"\n",
                   ActivationKind::kLinear, Activation{}.steepness},
        std::tuple{"output_steepness = 0.5\n", ActivationKind::kSigmoid, 0.5}}) {
    toml::table file = toml::parse(std::string("[controller]\n") + config);
    ConfigSection section(file["controller"].as_table(), "a.toml", "controller", nullptr);
    auto c = ControllerFactory::Instance().Make("ann", section, {2, 1});
    section.Finish();
    const auto& ann = dynamic_cast<const AnnController&>(*c);
    EXPECT_EQ(ann.output_activation().kind, output) << config;
    EXPECT_EQ(ann.output_activation().steepness, steepness) << config;
    // and the saved genome keeps them
    auto loaded = ControllerFactory::Instance().Load(c->Serialize(), "saved.txt");
    EXPECT_EQ(dynamic_cast<const AnnController&>(*loaded).output_activation().kind, output);
    EXPECT_EQ(loaded->Serialize(), c->Serialize());
  }
}

TEST(CgeOptionsTest, SavedControllersEvolveOnAsConfigured) {
  for (const char* type : {"ann", "snn"}) {
    toml::table file = toml::parse(
        "[controller]\nrecurrent = true\nweight_sigma = 0.25\nadd_forward_jumper_probability = "
        "0.9\nadd_recurrent_jumper_probability = 0.7\nremove_gene_probability = 0.1\n"
        "crossover_other_disjoint = 0.5\n");
    if (std::string(type) == "snn")
      file["controller"].as_table()->insert("parameter_mutation_probability", 0.6);
    ConfigSection section(file["controller"].as_table(), "c.toml", "controller", nullptr);
    auto configured = ControllerFactory::Instance().Make(type, section, {3, 2});
    section.Finish();
    Rng init(5);
    configured->Initialize(init);
    // a loaded copy mutates exactly like the configured controller, not with defaults
    std::unique_ptr<Evolvable> loaded =
        ControllerFactory::Instance().Load(configured->Serialize(), "saved.genome");
    EXPECT_EQ(loaded->Serialize(), configured->Serialize()) << type;
    Rng a(9), b(9);
    for (int k = 0; k < 20; ++k) {
      configured->Mutate(a, true);
      loaded->Mutate(b, true);
    }
    EXPECT_EQ(loaded->Serialize(), configured->Serialize()) << type;
    EXPECT_NE(configured->Serialize().find("cge.weight_sigma 0.25"), std::string::npos) << type;
    // a genome without the settings (an earlier version) loads with the defaults
    std::string text = configured->Serialize();
    std::string without;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("cge.", 0) != 0) without += line + "\n";
    EXPECT_NO_THROW(ControllerFactory::Instance().Load(without, "old.genome")) << type;
    // an unknown or out-of-range setting names its line
    std::string bad = text;
    bad.replace(bad.find("cge.weight_sigma 0.25"), 21, "cge.weight_sigma -1");
    EXPECT_NE(ErrorOf([&] {
                ControllerFactory::Instance().Load(bad, "bad.genome");
              }).find("weight_sigma"),
              std::string::npos);
    bad = text;
    bad.replace(bad.find("cge.weight_sigma 0.25"), 21, "cge.weight_sigmaa 0.5");
    EXPECT_NE(ErrorOf([&] {
                ControllerFactory::Instance().Load(bad, "bad.genome");
              }).find("weight_sigmaa"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace evorof
