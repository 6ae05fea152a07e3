#include "evorof/engine/rank_messages.h"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "evorof/common/options.h"

namespace evorof {

void AppendFrame(std::string& out, const std::string& tag, const std::string& text) {
  out.append(tag).append(" ").append(std::to_string(text.size())).append("\n").append(text);
}

std::vector<RankFrame> ReadFrames(const std::string& message) {
  std::vector<RankFrame> frames;
  std::size_t at = 0;
  while (at < message.size()) {
    const std::size_t end = message.find('\n', at);
    const std::size_t space = end == std::string::npos ? end : message.rfind(' ', end);
    if (end == std::string::npos || space == std::string::npos || space < at)
      throw std::runtime_error("Engine: a malformed message between ranks");
    const unsigned long long bytes = std::strtoull(message.c_str() + space + 1, nullptr, 10);
    if (bytes > message.size() - end - 1)
      throw std::runtime_error("Engine: a truncated message between ranks");
    frames.push_back({message.substr(at, space - at), message.substr(end + 1, bytes)});
    at = end + 1 + bytes;
  }
  return frames;
}

int TagIsland(const std::string& tag, const std::string& word, int islands) {
  const std::string prefix = word + ' ';
  char* end = nullptr;
  const long island =
      tag.rfind(prefix, 0) == 0 ? std::strtol(tag.c_str() + prefix.size(), &end, 10) : -1;
  if (island < 0 || island >= islands || !end || *end != '\0')
    throw std::runtime_error("Engine: a malformed message between ranks ('" + tag + "')");
  return static_cast<int>(island);
}

std::string EncodeRow(const EvaluationRow& row) {
  std::string text = "row " + std::to_string(row.generation) + ' ' + std::to_string(row.island) +
                     ' ' + std::to_string(row.individual) + ' ';
  text.append(row.parents.empty() ? "-" : row.parents)
      .append(" ")
      .append(OptionNumber(row.fitness))
      .append(" ")
      .append(std::to_string(row.genome_size));
  return text;
}

EvaluationRow DecodeRow(const std::string& text) {
  std::istringstream in(text);
  std::string word, parents, fitness;
  EvaluationRow row;
  if (!(in >> word >> row.generation >> row.island >> row.individual >> parents >> fitness >>
        row.genome_size) ||
      word != "row")
    throw std::runtime_error("Engine: a malformed row between ranks");
  row.parents = parents == "-" ? "" : parents;
  row.fitness = std::strtod(fitness.c_str(), nullptr);
  return row;
}

}  // namespace evorof
