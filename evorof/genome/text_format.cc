#include "evorof/genome/text_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string_view>

#include "evorof/common/error.h"

namespace evorof {
namespace {

constexpr const char* kMagic = "evorof-genome";

std::vector<std::string> SplitWords(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  std::string word;
  while (in >> word) {
    if (word[0] == '#') break;
    words.push_back(word);
  }
  return words;
}

bool ParseDouble(const std::string& word, double& value) {
  const char* end = word.data() + word.size();
  auto [ptr, ec] = std::from_chars(word.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

bool ParseInt(const std::string& word, int& value) {
  const char* end = word.data() + word.size();
  auto [ptr, ec] = std::from_chars(word.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// the lines of a genome text, without CR line ends and a leading UTF-8 byte-order mark (an
// editor's, as in TOML files)
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text.rfind("\xEF\xBB\xBF", 0) == 0 ? text.substr(3) : text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// the controller type of a checked header line
std::string ParseHeader(const std::vector<std::string>& lines, const std::string& source) {
  int version = 0;
  const std::vector<std::string> words =
      lines.empty() ? std::vector<std::string>{} : SplitWords(lines[0]);
  if (words.size() != 3 || words[0] != kMagic || !ParseInt(words[1], version))
    throw Error(SourceLocation{source, 1, "header"},
                std::string("expected the header line '") + kMagic + " " +
                    std::to_string(kGenomeFormatVersion) + " <controller type>'");
  if (version != kGenomeFormatVersion)
    throw Error(SourceLocation{source, 1, "header"},
                "genome format version " + words[1] + " is not supported (this is version " +
                    std::to_string(kGenomeFormatVersion) + ")");
  return words[2];
}

}  // namespace

std::string FormatExact(double value) {
  char buffer[64];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, ec == std::errc() ? ptr : buffer);
}

const GenomeSetting* GenomeText::Find(const std::string& key) const {
  for (const GenomeSetting& s : settings)
    if (s.key == key) return &s;
  return nullptr;
}

void GenomeText::Fail(const GenomeSetting& setting, const std::string& message) const {
  throw Error(SourceLocation{source, setting.line, setting.key}, message);
}

std::string ReadGenomeType(const std::string& text, const std::string& source) {
  std::vector<std::string> first = Lines(text.substr(0, text.find('\n')));
  if (first.empty()) first.emplace_back();
  return ParseHeader({first[0]}, source);
}

GenomeText ParseGenomeText(const std::string& text, const std::string& source) {
  GenomeText result;
  result.source = source;
  const std::vector<std::string> lines = Lines(text);
  result.type = ParseHeader(lines, source);
  Genome& genome = result.genome;
  bool has_inputs = false, has_outputs = false, has_next_id = false;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    const int line = static_cast<int>(n) + 1;
    const std::vector<std::string> words = SplitWords(lines[n]);
    if (words.empty()) continue;
    const std::string& key = words[0];
    auto fail = [&](const std::string& message) {
      throw Error(SourceLocation{source, line, key}, message);
    };
    auto integer = [&](std::size_t k, const char* what) {
      int value = 0;
      if (k >= words.size() || !ParseInt(words[k], value))
        fail(std::string("expected an integer ") + what);
      return value;
    };
    auto number = [&](std::size_t k, const char* what) {
      double value = 0;
      if (k >= words.size() || !ParseDouble(words[k], value))
        fail(std::string("expected a finite number ") + what);
      return value;
    };
    auto count = [&](std::size_t min, std::size_t max, const char* form) {
      if (words.size() < min || words.size() > max) fail(std::string("expected '") + form + "'");
    };
    if (key == "inputs" || key == "outputs" || key == "next_id") {
      count(2, 2, (key + " <integer>").c_str());
      const int value = integer(1, "");
      if (value < 0 || (key == "outputs" && value < 1) || value > kMaxNeuronId)
        fail("value " + words[1] + " is out of range");
      if (key == "inputs") {
        if (has_inputs) fail("given twice");
        genome.inputs = value, has_inputs = true;
      } else if (key == "outputs") {
        if (has_outputs) fail("given twice");
        genome.outputs = value, has_outputs = true;
      } else {
        if (has_next_id) fail("given twice");
        genome.next_id = value, has_next_id = true;
      }
      continue;
    }
    Gene gene;
    if (key == "neuron") {
      if (words.size() != 4 && words.size() != 4 + kNeuronParameters)
        fail("expected 'neuron <id> <weight> <inputs>' and optionally " +
             std::to_string(kNeuronParameters) + " neuron parameters");
      gene.kind = GeneKind::kNeuron;
      gene.ref = integer(1, "neuron id");
      if (gene.ref < 0 || gene.ref >= kMaxNeuronId)
        fail("neuron id " + words[1] + " outside [0, " + std::to_string(kMaxNeuronId) + ")");
      gene.weight = number(2, "weight");
      gene.arity = integer(3, "number of inputs");
      for (int p = 0; p < kNeuronParameters && words.size() > 4; ++p)
        gene.params[static_cast<std::size_t>(p)] =
            number(4 + static_cast<std::size_t>(p), "neuron parameter");
    } else if (key == "input") {
      count(3, 3, "input <index> <weight>");
      gene.kind = GeneKind::kInput;
      gene.ref = integer(1, "input index");
      gene.weight = number(2, "weight");
    } else if (key == "bias") {
      count(2, 2, "bias <weight>");
      gene.kind = GeneKind::kBias;
      gene.weight = number(1, "weight");
    } else if (key == "forward" || key == "recurrent") {
      count(3, 3, (key + " <source neuron id> <weight>").c_str());
      gene.kind = key == "forward" ? GeneKind::kForward : GeneKind::kRecurrent;
      gene.ref = integer(1, "source neuron id");
      gene.weight = number(2, "weight");
    } else {
      if (!genome.genes.empty()) fail("settings must come before the genes");
      GenomeSetting setting;
      setting.key = key;
      setting.values.assign(words.begin() + 1, words.end());
      setting.line = line;
      if (result.Find(key)) fail("given twice");
      result.settings.push_back(std::move(setting));
      continue;
    }
    genome.genes.push_back(gene);
    result.gene_lines.push_back(line);
  }
  const int last_line = static_cast<int>(lines.size());
  if (!has_inputs || !has_outputs)
    throw Error(SourceLocation{source, last_line, has_inputs ? "outputs" : "inputs"},
                "the genome's shape line is missing");
  if (!has_next_id) {
    for (const Gene& g : genome.genes)
      if (g.kind == GeneKind::kNeuron) genome.next_id = std::max(genome.next_id, g.ref + 1);
  }
  if (auto p = FindProblem(genome)) {
    const bool at_gene = p->gene < result.gene_lines.size();
    throw Error(SourceLocation{source, at_gene ? result.gene_lines[p->gene] : last_line,
                               at_gene ? GeneKindName(genome.genes[p->gene].kind) : "genome"},
                p->message);
  }
  return result;
}

static_assert(kNeuronParameters == 4, "the writer spells out four parameters");

std::string WriteGenomeText(const std::string& type,
                            const std::vector<std::pair<std::string, std::string>>& settings,
                            const Genome& genome) {
  std::string out;
  auto words = [&out](std::initializer_list<std::string_view> parts) {
    bool first = true;
    for (std::string_view part : parts) {
      if (!first) out.push_back(' ');
      out.append(part);
      first = false;
    }
    out.push_back('\n');
  };
  words({kMagic, std::to_string(kGenomeFormatVersion), type});
  words({"inputs", std::to_string(genome.inputs)});
  words({"outputs", std::to_string(genome.outputs)});
  words({"next_id", std::to_string(genome.next_id)});
  for (const auto& [key, value] : settings) words({key, value});
  // indentation shows the depth of each gene
  std::vector<int> open;
  for (const Gene& gene : genome.genes) {
    out.append(2 * open.size(), ' ');
    if (!open.empty()) --open.back();
    const std::string weight = FormatExact(gene.weight);
    switch (gene.kind) {
      case GeneKind::kNeuron: {
        const bool any =
            std::any_of(gene.params.begin(), gene.params.end(), [](double p) { return p != 0.0; });
        if (any) {
          words({"neuron", std::to_string(gene.ref), weight, std::to_string(gene.arity),
                 FormatExact(gene.params[0]), FormatExact(gene.params[1]),
                 FormatExact(gene.params[2]), FormatExact(gene.params[3])});
        } else {
          words({"neuron", std::to_string(gene.ref), weight, std::to_string(gene.arity)});
        }
        if (gene.arity > 0) open.push_back(gene.arity);
        break;
      }
      case GeneKind::kBias:
        words({"bias", weight});
        break;
      default:
        words({GeneKindName(gene.kind), std::to_string(gene.ref), weight});
        break;
    }
    while (!open.empty() && open.back() == 0) open.pop_back();
  }
  return out;
}

}  // namespace evorof
