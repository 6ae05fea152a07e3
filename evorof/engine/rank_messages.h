#pragma once
// Messages between the ranks of spread islands (RankExchange, rank_exchange.h): frames
// "<tag> <bytes>\n<text>", one after another, so a text may hold any bytes (genomes, island
// texts, episode records). A malformed message can only come from a bug: the readers throw
// std::runtime_error.

#include <string>
#include <vector>

#include "evorof/engine/run_directory.h"

namespace evorof {

/// One frame of a message: its tag ("best 3", "episode", ...) and its text.
struct RankFrame {
  std::string tag;
  std::string text;
};

/// Appends the frame "<tag> <bytes>\n<text>" to `out`.
void AppendFrame(std::string& out, const std::string& tag, const std::string& text);
/// The frames of a message, in order.
std::vector<RankFrame> ReadFrames(const std::string& message);
/// The island of a frame tagged "<word> <island>" (`word` checked), one of `islands`.
int TagIsland(const std::string& tag, const std::string& word, int islands);

/// A row of fitness.csv as text, but its evaluation number and metrics (rank 0 numbers the
/// rows, the metrics travel in the episode record); DecodeRow reads it back.
std::string EncodeRow(const EvaluationRow& row);
EvaluationRow DecodeRow(const std::string& text);

}  // namespace evorof
