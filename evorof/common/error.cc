#include "evorof/common/error.h"

#include <algorithm>
#include <string_view>

namespace evorof {

namespace {

// control characters of a user's text (a NUL in a TOML key, an escape sequence) as \xHH: an
// error stays one line and shows what the file holds, whatever prints it
void AppendVisible(std::string& out, std::string_view text) {
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7F) {
      out.push_back(c);
    } else {
      static const char kHex[] = "0123456789ABCDEF";
      out.append("\\x").push_back(kHex[byte >> 4]);
      out.push_back(kHex[byte & 15]);
    }
  }
}

}  // namespace

std::string VisibleText(std::string_view text) {
  std::string out;
  AppendVisible(out, text);
  return out;
}

std::string FormatError(const SourceLocation& where, const std::string& message) {
  std::string out;
  if (!where.file.empty()) {
    AppendVisible(out, where.file);
    if (where.line > 0) out.append(":").append(std::to_string(where.line));
    out.append(": ");
  } else if (where.line > 0) {
    out.append("line ").append(std::to_string(where.line)).append(": ");
  }
  if (!where.element.empty()) {
    AppendVisible(out, where.element);
    out.append(": ");
  }
  AppendVisible(out, message);
  return out;
}

namespace {

// Levenshtein distance
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string nearest = NearestName(name, candidates);
  if (nearest.empty()) return {};
  std::string out(" (did you mean `");
  out.append(nearest).append("`?)");
  return out;
}

std::string NearestName(std::string_view name, const std::vector<std::string>& candidates) {
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  const std::string* best = nullptr;
  std::size_t best_distance = limit + 1;
  for (const std::string& candidate : candidates) {
    if (candidate == name) continue;
    const std::size_t d = EditDistance(name, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = &candidate;
    }
  }
  return best == nullptr ? std::string() : *best;
}

}  // namespace evorof
