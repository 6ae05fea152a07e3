#include "evorof/genome/text_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iterator>
#include <sstream>

#include "evorof/common/error.h"
#include "evorof/common/rng.h"
#include "evorof/genome/initialization.h"
#include "evorof/genome/mutation.h"
#include "tests/common/error_of.h"

namespace evorof {
namespace {

const auto ErrorOf = &test_support::ErrorOf<Error>;

constexpr const char* kExample = R"(evorof-genome 1 ann
# a comment line
inputs 2
outputs 2
next_id 3
activation tanh
neuron 0 0 2
  forward 2 1.5
  input 0 -0.25
neuron 1 0 3
  neuron 2 0.5 2
    input 0 1
    input 1 1e-3   # trailing comment
  recurrent 0 2
  bias -1
)";

TEST(TextFormatTest, ParsesGenesSettingsAndLines) {
  const GenomeText t = ParseGenomeText(kExample, "g.txt");
  EXPECT_EQ(t.type, "ann");
  EXPECT_EQ(t.genome.inputs, 2);
  EXPECT_EQ(t.genome.outputs, 2);
  EXPECT_EQ(t.genome.next_id, 3);
  ASSERT_EQ(t.genome.genes.size(), 9u);
  EXPECT_EQ(t.genome.genes[1].kind, GeneKind::kForward);
  EXPECT_EQ(t.genome.genes[1].ref, 2);
  EXPECT_EQ(t.genome.genes[1].weight, 1.5);
  EXPECT_EQ(t.genome.genes[4].arity, 2);
  EXPECT_EQ(t.genome.genes[6].weight, 1e-3);
  EXPECT_EQ(t.genome.genes[7].kind, GeneKind::kRecurrent);
  EXPECT_EQ(t.genome.genes[8].kind, GeneKind::kBias);
  EXPECT_EQ(t.gene_lines.front(), 7);
  EXPECT_EQ(t.gene_lines.back(), 15);
  ASSERT_EQ(t.settings.size(), 1u);
  ASSERT_NE(t.Find("activation"), nullptr);
  EXPECT_EQ(t.Find("activation")->values, std::vector<std::string>{"tanh"});
  EXPECT_EQ(t.Find("activation")->line, 6);
  EXPECT_EQ(t.Find("steepness"), nullptr);
  EXPECT_EQ(ReadGenomeType(kExample, "g.txt"), "ann");
  EXPECT_EQ(ErrorOf([&] { t.Fail(*t.Find("activation"), "unknown setting"); }),
            "g.txt:6: activation: unknown setting");
}

// an editor's byte-order mark and CRLF line ends read as the plain text does
TEST(TextFormatTest, AByteOrderMarkAndCrlfLineEndsAreRead) {
  std::string crlf = "\xEF\xBB\xBF";
  for (const char c : std::string(kExample))
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const GenomeText plain = ParseGenomeText(kExample, "g.txt"),
                   edited = ParseGenomeText(crlf, "g.txt");
  EXPECT_EQ(edited.type, "ann");
  ASSERT_EQ(edited.genome.genes.size(), plain.genome.genes.size());
  for (std::size_t g = 0; g < plain.genome.genes.size(); ++g)
    EXPECT_EQ(edited.genome.genes[g].weight, plain.genome.genes[g].weight);
  EXPECT_EQ(edited.gene_lines, plain.gene_lines);
  EXPECT_EQ(ReadGenomeType(crlf, "g.txt"), "ann");
}

TEST(TextFormatTest, WriteReadIsExactAndIndented) {
  Rng rng(7);
  Genome g = HiddenLayerGenome(3, 2, 4, true, rng, 3.0);
  for (Gene& gene : g.genes)
    if (gene.kind == GeneKind::kNeuron && gene.ref == 2) gene.params = {0.02, 0.2, -65, 8};
  const std::string text = WriteGenomeText("snn", {{"model", "izhikevich"}}, g);
  const GenomeText back = ParseGenomeText(text, "w.txt");
  EXPECT_EQ(back.genome, g);  // weights bit-identical
  EXPECT_EQ(back.type, "snn");
  ASSERT_NE(back.Find("model"), nullptr);
  EXPECT_EQ(back.Find("model")->values, std::vector<std::string>{"izhikevich"});
  EXPECT_EQ(WriteGenomeText("snn", {{"model", "izhikevich"}}, back.genome), text);
  EXPECT_NE(text.find("\n  neuron 2 "), std::string::npos) << text;
  EXPECT_NE(text.find("\n    input 0 "), std::string::npos) << text;
  EXPECT_EQ(FormatExact(0.1), "0.1");
  EXPECT_EQ(std::stod(FormatExact(std::nextafter(0.1, 1.0))), std::nextafter(0.1, 1.0));
}

TEST(TextFormatTest, ErrorsNameTheLine) {
  auto error = [](const std::string& text) {
    return ErrorOf([&] { ParseGenomeText(text, "e.txt"); });
  };
  const std::string head = "evorof-genome 1 ann\ninputs 1\noutputs 1\n";
  EXPECT_EQ(error(""),
            "e.txt:1: header: expected the header line 'evorof-genome 1 <controller type>'");
  EXPECT_EQ(error("evorof-genome 2 ann\n"),
            "e.txt:1: header: genome format version 2 is not supported (this is version 1)");
  EXPECT_EQ(error(head + "neuron 0 0 1\n  input 0 x\n"),
            "e.txt:5: input: expected a finite number weight");
  EXPECT_EQ(error(head + "neuron 0 0 1\n  input 0 nan\n"),
            "e.txt:5: input: expected a finite number weight");
  EXPECT_EQ(error(head + "neuron 0 0 1\n  synapse 0 1\n"),
            "e.txt:5: synapse: settings must come before the genes");
  EXPECT_EQ(error(head + "neuron 0 0 2\n  input 0 1\n  forward 7 1\n"),
            "e.txt:6: forward: forward jumper names neuron 7, which does not exist");
  EXPECT_EQ(error(head + "neuron 0 0 2\n  input 0 1\n"),
            "e.txt:5: genome: neuron 0 lacks 1 of its 2 inputs");
  EXPECT_EQ(error(head + "neuron 0 0 1\n  input 3 1\n"),
            "e.txt:5: input: input index 3 outside [0, 1)");
  EXPECT_EQ(error(head + "neuron 0 0 1 2\n  bias 1\n"),
            "e.txt:4: neuron: expected 'neuron <id> <weight> <inputs>' and optionally 4 neuron "
            "parameters");
  EXPECT_EQ(error("evorof-genome 1 ann\ninputs 1\nneuron 0 0 1\n bias 1\n"),
            "e.txt:4: outputs: the genome's shape line is missing");
  EXPECT_EQ(error(head + "inputs 2\n"), "e.txt:4: inputs: given twice");
  EXPECT_EQ(error(head + "next_id 99999999\n"), "e.txt:4: next_id: value 99999999 is out of range");
  EXPECT_EQ(error(head + "neuron 99999999 0 1\n bias 1\n"),
            "e.txt:4: neuron: neuron id 99999999 outside [0, 16777216)");
  EXPECT_EQ(ErrorOf([] { ReadGenomeType("hello\n", "r.txt"); }),
            "r.txt:1: header: expected the header line 'evorof-genome 1 <controller type>'");
}

TEST(TextFormatTest, NextIdDefaultsAboveTheLargestId) {
  const GenomeText t = ParseGenomeText(
      "evorof-genome 1 ann\ninputs 0\noutputs 1\nneuron 4 0 1\n neuron 9 1 1\n  bias 1\n", "n.txt");
  EXPECT_EQ(t.genome.next_id, 10);
}

}  // namespace
}  // namespace evorof

namespace evorof {
namespace {

// damaged files never crash the reader: they load as a valid genome or
// raise evorof::Error naming the file
TEST(TextFormatTest, DamagedFilesAreRejectedCleanly) {
  Rng rng(99);
  StructuralMutationOptions s;
  s.add_recurrent_probability = 0.5;
  const Genome g = EantGenome(3, 2, 8, rng, 1.0, s);
  const std::string text = WriteGenomeText("ann", {}, g);
  std::vector<std::string> lines;
  for (std::size_t at = 0, next; at < text.size(); at = next + 1) {
    next = text.find('\n', at);
    lines.push_back(text.substr(at, next - at));
  }
  const char* words[] = {"-1",          "0",     "1",   "7", "2147483647",
                         "99999999999", "nan",   "inf", "x", "neuron",
                         "forward",     "1e308", "",    "#"};
  int rejected = 0, accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<std::string> damaged = lines;
    const int edits = 1 + static_cast<int>(rng.Below(3));
    for (int e = 0; e < edits; ++e) {
      const std::size_t k = 1 + rng.Below(damaged.size() - 1);
      switch (rng.Below(4)) {
        case 0:
          damaged.erase(damaged.begin() + static_cast<std::ptrdiff_t>(k));
          break;
        case 1:
          damaged.insert(damaged.begin() + static_cast<std::ptrdiff_t>(k), damaged[k]);
          break;
        case 2: {
          // replace one word of the line
          std::vector<std::string> w;
          std::istringstream in(damaged[k]);
          for (std::string x; in >> x;) w.push_back(x);
          if (w.empty()) break;
          w[rng.Below(w.size())] = words[rng.Below(std::size(words))];
          std::string line;
          for (const std::string& x : w) line += x + " ";
          damaged[k] = line;
          break;
        }
        default:
          std::swap(damaged[k], damaged[1 + rng.Below(damaged.size() - 1)]);
          break;
      }
      if (damaged.size() < 2) break;
    }
    std::string joined;
    for (const std::string& l : damaged) joined += l + "\n";
    try {
      const GenomeText t = ParseGenomeText(joined, "d.txt");
      EXPECT_FALSE(FindProblem(t.genome));
      ++accepted;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("d.txt:", 0), 0u) << e.what();
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 2000);
  EXPECT_GT(accepted, 10);  // e.g. a changed weight
}

}  // namespace
}  // namespace evorof
