#include "evorof/common/options.h"

#include <charconv>

#include "evorof/genome/text_format.h"

namespace evorof {

std::string OptionNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return FormatExact(value);
}

const TextSetting* FieldTextReader::Find(std::string_view key) {
  const std::string full = prefix_ + std::string(key);
  const TextSetting* found = nullptr;
  for (std::size_t k = 0; k < settings_.size(); ++k) {
    if (settings_[k].key != full) continue;
    if (found) Fail(settings_[k], "given twice");
    found = &settings_[k];
    used_[k] = true;
  }
  return found;
}

double FieldTextReader::ParseNumber(const TextSetting& s, double min, double max) const {
  const std::string& text = s.value;
  double v = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (text == "inf" || text == "-inf") {
    v = text == "inf" ? std::numeric_limits<double>::infinity()
                      : -std::numeric_limits<double>::infinity();
  } else if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
    Fail(s, "not a number: '" + text + "'");
  }
  if (std::isinf(v) && v != min && v != max) Fail(s, "must be a finite number");
  if (v < min || v > max)
    Fail(s, "value " + text + " is out of range [" + OptionNumber(min) + ", " + OptionNumber(max) +
                "]");
  return v;
}

std::int64_t FieldTextReader::ParseInteger(const TextSetting& s, std::int64_t min,
                                           std::int64_t max) const {
  std::int64_t v = 0;
  const char* end = s.value.data() + s.value.size();
  auto [ptr, ec] = std::from_chars(s.value.data(), end, v);
  if (ec != std::errc() || ptr != end) Fail(s, "expected an integer: '" + s.value + "'");
  if (v < min || v > max)
    Fail(s, "value " + s.value + " is out of range [" + std::to_string(min) + ", " +
                std::to_string(max) + "]");
  return v;
}

void FieldTextReader::Finish(std::initializer_list<std::string_view> tolerated) const {
  for (std::size_t k = 0; k < settings_.size(); ++k) {
    if (used_[k]) continue;
    bool ok = false;
    for (std::string_view t : tolerated) ok = ok || settings_[k].key == t;
    if (!ok) Fail(settings_[k], "unknown setting");
  }
}

}  // namespace evorof
