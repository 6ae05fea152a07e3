#include "evorof/control/snn_controller.h"

#include <gtest/gtest.h>

#include <functional>

#include "evorof/common/error.h"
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
  ConfigSection section(file["controller"].as_table(), "s.toml", "controller", resolved);
  auto controller = ControllerFactory::Instance().Make("snn", section, shape);
  section.Finish();
  return controller;
}

std::vector<double> Outputs(Evolvable& c, int steps) {
  std::vector<double> all, in(static_cast<std::size_t>(c.shape().inputs)),
      out(static_cast<std::size_t>(c.shape().outputs));
  const std::unique_ptr<Brain> brain = c.MakeBrain();
  for (int s = 0; s < steps; ++s) {
    for (std::size_t i = 0; i < in.size(); ++i) in[i] = 0.5 + 0.5 * std::sin(0.3 * s + i);
    brain->Step(0.0, in, out);
    all.insert(all.end(), out.begin(), out.end());
  }
  return all;
}

TEST(SnnControllerTest, DefaultsAndResolvedKeys) {
  toml::table resolved;
  auto c = Make("[controller]\n", {3, 2}, &resolved);
  EXPECT_EQ(c->type(), "snn");
  EXPECT_TRUE(ControllerFactory::Instance().Has("snn"));
  Rng rng(1);
  c->Initialize(rng);
  const auto& snn = dynamic_cast<SnnController&>(*c);
  EXPECT_EQ(snn.genome().genes[0].params, (std::array<double, 4>{0.02, 0.2, -65, 8}));  // RS
  EXPECT_EQ(snn.spiking_options().substeps(), 40);  // 20 ms of 0.5 ms
  EXPECT_EQ(resolved["controller"]["model"].value<std::string>(), "izhikevich");
  EXPECT_EQ(resolved["controller"]["preset"].value<std::string>(), "RS");
  EXPECT_EQ(resolved["controller"]["output_decoding"].value<std::string>(), "rate");
  for (double y : Outputs(*c, 20)) EXPECT_GE(y, 0.0);
}

TEST(SnnControllerTest, BadKeysAreErrors) {
  EXPECT_EQ(ErrorOf([] {
              Make("[controller]\npreset = \"XX\"\n", {1, 1});
            }).rfind("s.toml:2: controller.preset:", 0),
            0u);
  EXPECT_EQ(ErrorOf([] {
              Make("[controller]\ndt_ms = 0.3\nstep_ms = 1.0\n", {1, 1});
            }),
            "s.toml:3: controller.step_ms: step_ms must be a whole multiple of dt_ms");
  EXPECT_EQ(ErrorOf([] {
              Make("[controller]\nmodel = \"lif\"\nlif_threshold_mv = -70\n", {1, 1});
            }),
            "s.toml:3: controller.lif_threshold_mv: must be above lif_reset_mv");
  EXPECT_EQ(ErrorOf([] {
              Make("[controller]\nsynapse_kick = 3\n", {1, 1});
            }),
            "s.toml:2: controller.synapse_kick: unknown key (did you mean `synapse_kick_mv`?)");
}

TEST(SnnControllerTest, SerializeLoadRoundTripIsExact) {
  for (const char* config :
       {"[controller]\npreset = \"FS\"\nrecurrent = true\ninitialization = \"eant\"\n",
        "[controller]\nmodel = \"lif\"\ninput_encoding = \"rate\"\noutput_decoding = "
        "\"membrane\"\ndt_ms = 0.25\nstep_ms = 10\n"}) {
    auto c = Make(config, {2, 2});
    Rng rng(8);
    c->Initialize(rng);
    for (int i = 0; i < 15; ++i) c->Mutate(rng, true);
    const std::string text = c->Serialize();
    EXPECT_EQ(text.rfind("evorof-genome 1 snn\n", 0), 0u);
    auto loaded = ControllerFactory::Instance().Load(text, "saved.txt");
    EXPECT_EQ(loaded->Serialize(), text);
    EXPECT_EQ(Outputs(*loaded, 30), Outputs(*c, 30));
  }
}

TEST(SnnControllerTest, LoadRejectsBadSettingsAndParameters) {
  const std::string head = "evorof-genome 1 snn\ninputs 1\noutputs 1\n";
  EXPECT_EQ(ErrorOf([&] {
              ControllerFactory::Instance().Load(head + "model hh\nneuron 0 0 1\n bias 1\n",
                                                 "b.txt");
            }),
            "b.txt:4: model: 'hh' is not one of izhikevich, lif");
  EXPECT_EQ(ErrorOf([&] {
              ControllerFactory::Instance().Load(
                  head + "model lif\nneuron 0 0 1 10 -70 -65 2\n bias 1\n", "b.txt");
            }),
            "b.txt:5: neuron: LIF neuron parameters must be tau_m > 0, V_th > V_reset, t_ref >= 0");
  EXPECT_EQ(ErrorOf([&] {
              ControllerFactory::Instance().Load(
                  head + "dt_ms 0.3\nneuron 0 0 1 0.02 0.2 -65 8\n bias 1\n", "b.txt");
            }),
            "b.txt:4: dt_ms: step_ms must be a whole multiple of dt_ms");
  EXPECT_EQ(ErrorOf([&] {
              ControllerFactory::Instance().Load(
                  head + "dt_ms 1e-300\nneuron 0 0 1 0.02 0.2 -65 8\n bias 1\n", "b.txt");
            }),
            "b.txt:4: dt_ms: value 1e-300 is out of range [0.001, 10]");
}

TEST(SnnControllerTest, KeysDeclaredOnceAndDocumented) {
  const SnnOptions defaults;
  const std::string table = FieldsMarkdown(defaults);
  EXPECT_EQ(testing::DocsBlock("docs/controllers.md", "snn"), table)
      << "paste this table into docs/controllers.md:\n"
      << table;
}

TEST(SnnControllerTest, SavedGenomesGrowNeuronsAsConfigured) {
  // the parameters of new neurons come back with a saved genome, so it evolves on as it was
  // configured (here: structural mutation adds a neuron at every step)
  const std::string common =
      "add_subgenome_probability = 1\nadd_forward_jumper_probability = 0\n"
      "parameter_mutation_probability = 0\n";
  const std::array<double, 4> fs{0.1, 0.2, -65, 2}, lif{25, -52, -70, 3};
  for (const auto& [config, expected] :
       {std::pair{"[controller]\npreset = \"FS\"\n" + common, fs},
        std::pair{"[controller]\nmodel = \"lif\"\nlif_tau_ms = 25\nlif_threshold_mv = -52\n"
                  "lif_reset_mv = -70\nlif_refractory_ms = 3\n" +
                      common,
                  lif}}) {
    auto c = Make(config, {2, 1});
    Rng rng(3);
    c->Initialize(rng);
    auto loaded = ControllerFactory::Instance().Load(c->Serialize(), "saved.txt");
    const auto& snn = dynamic_cast<const SnnController&>(*loaded);
    const std::size_t before = snn.genome().genes.size();
    loaded->Mutate(rng, true);
    int neurons = 0;
    for (const Gene& g : snn.genome().genes) {
      if (g.kind != GeneKind::kNeuron) continue;
      ++neurons;
      EXPECT_EQ(g.params, expected) << config;
    }
    EXPECT_GT(snn.genome().genes.size(), before);
    EXPECT_GE(neurons, 2) << config;  // the output and the new one
  }
}

TEST(SnnControllerTest, ParameterMutationStaysInRange) {
  auto c = Make(
      "[controller]\nparameter_mutation_probability = 1\nparameter_sigma_scale = 10\n"
      "add_subgenome_probability = 1\n",
      {2, 1});
  Rng rng(4);
  c->Initialize(rng);
  const auto& snn = dynamic_cast<SnnController&>(*c);
  const ParameterMutationOptions r = SnnController::ParameterRanges(NeuronModel::kIzhikevich, 1, 1);
  bool moved = false;
  for (int i = 0; i < 50; ++i) {
    c->Mutate(rng, i % 2 == 0);
    for (const Gene& g : snn.genome().genes) {
      if (g.kind != GeneKind::kNeuron) continue;
      for (int k = 0; k < 4; ++k) {
        EXPECT_GE(g.params[static_cast<std::size_t>(k)], r.min[k]);
        EXPECT_LE(g.params[static_cast<std::size_t>(k)], r.max[k]);
      }
      moved |= g.params[0] != 0.02;
    }
  }
  EXPECT_TRUE(moved);
  // structural false: the structure stays, parameters still move
  const std::size_t size = c->size();
  const std::string before = c->Serialize();
  c->Mutate(rng, false);
  EXPECT_EQ(c->size(), size);
  EXPECT_NE(c->Serialize(), before);
}

TEST(SnnControllerTest, LifNeuronsKeepThresholdAboveReset) {
  auto c = Make(
      "[controller]\nmodel = \"lif\"\nparameter_mutation_probability = 1\n"
      "parameter_sigma_scale = 20\n",
      {1, 1});
  Rng rng(4);
  c->Initialize(rng);
  const auto& snn = dynamic_cast<SnnController&>(*c);
  EXPECT_EQ(snn.genome().genes[0].params, (std::array<double, 4>{10, -50, -65, 2}));
  for (int i = 0; i < 100; ++i) {
    c->Mutate(rng, true);
    for (const Gene& g : snn.genome().genes) {
      if (g.kind == GeneKind::kNeuron) {
        EXPECT_GT(g.params[1], g.params[2]);
      }
    }
  }
}

TEST(SnnControllerTest, CrossoverAndDeterminism) {
  auto run = [] {
    auto a = Make("[controller]\nrecurrent = true\n", {2, 1});
    Rng rng(DeriveSeed(5, "snn"));
    a->Initialize(rng);
    auto b = a->Clone();
    b->Initialize(rng);
    for (int g = 0; g < 20; ++g) {
      a->Mutate(rng, true);
      b->Mutate(rng, true);
      if (g % 4 == 0) a = a->Crossover(*b, rng);
    }
    return a->Serialize() + std::to_string(Outputs(*a, 10).back());
  };
  EXPECT_EQ(run(), run());
  auto ann_toml = toml::parse("[controller]\n"sv);
  ConfigSection section(ann_toml["controller"].as_table(), "a.toml", "controller", nullptr);
  auto ann = ControllerFactory::Instance().Make("ann", section, {2, 1});
  auto snn = Make("[controller]\n", {2, 1});
  Rng rng(1);
  EXPECT_THROW(snn->Crossover(*ann, rng), std::invalid_argument);
}

}  // namespace
}  // namespace evorof
