#pragma once
// Options declared once. An options struct lists each of its fields a single
// time -- key, default (the member's initial value), range and a one-line
// doc -- in a template member `Fields(Visitor&)`; every reader and writer is
// a visitor of that one list (in the spirit of Drake's Serialize(Archive*)):
//
//   struct CpgOptions {
//     double frequency_hz = 1.0;
//     template <class V> void Fields(V& v) {
//       v.Number("frequency_hz", frequency_hz, 0.0, 100.0, "base frequency f, Hz");
//     }
//   };
//
// Visitors here: ReadFields (a [table] of an experiment file, with ranges and
// the resolved configuration), FieldsToText / FieldsFromText (`key value`
// lines, as genome headers use them), FieldsToJson / FieldsFromJson, and
// FieldsMarkdown (the key table of the docs, checked against the docs by a
// test). Cross-field rules (a minimum below a maximum) stay with the struct's
// own code after reading.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "evorof/common/config_section.h"
#include "evorof/common/error.h"

namespace evorof {

/// Shortest round-trip text of a number ("inf", "-inf" for infinities).
std::string OptionNumber(double value);

namespace internal {

// the integer types a field may have
template <class T>
constexpr bool kIntegerField = std::is_integral_v<T> && !std::is_same_v<T, bool>;

}  // namespace internal

/// Reads the fields from a table of an experiment file (defaults: the values
/// the struct holds); unknown keys are left for the caller's Finish().
class FieldReader {
 public:
  explicit FieldReader(ConfigSection& section) : section_(section) {}
  void Number(std::string_view key, double& field, double min, double max, std::string_view) {
    field = section_.Number(key, field, min, max);
  }
  template <class T>
  void Integer(std::string_view key, T& field, std::int64_t min, std::int64_t max,
               std::string_view) {
    field = static_cast<T>(section_.Integer(key, static_cast<std::int64_t>(field), min, max));
  }
  void Boolean(std::string_view key, bool& field, std::string_view) {
    field = section_.Boolean(key, field);
  }
  void Choice(std::string_view key, std::string& field,
              std::initializer_list<std::string_view> choices, std::string_view) {
    field = section_.String(key, field, choices);
  }
  /// Free text (the default may be empty).
  void Text(std::string_view key, std::string& field, std::string_view) {
    field = section_.String(key, field);
  }
  /// Free text that must be given.
  void RequiredText(std::string_view key, std::string& field, std::string_view) {
    field = section_.RequiredString(key);
  }
  void Numbers(std::string_view key, std::span<double> field, std::string_view) {
    const std::vector<double> values =
        section_.Numbers(key, std::vector<double>(field.begin(), field.end()), field.size());
    for (std::size_t k = 0; k < field.size(); ++k) field[k] = values[k];
  }
  /// A nested table: the fields of `options` from [path.key].
  template <class Options>
  void Table(std::string_view key, Options& options, std::string_view) {
    ConfigSection nested = section_.Section(key);
    FieldReader reader(nested);
    options.Fields(reader);
    nested.Finish();
  }

 private:
  ConfigSection& section_;
};

/// Reads the fields of `options` from `section` (the caller calls Finish()).
template <class Options>
void ReadFields(Options& options, ConfigSection& section) {
  FieldReader reader(section);
  options.Fields(reader);
}

/// Writes the fields as `key value` pairs in declaration order (nested tables as `table.key`).
class FieldTextWriter {
 public:
  std::vector<std::pair<std::string, std::string>> pairs;
  void Number(std::string_view key, const double& field, double, double, std::string_view) {
    Add(key, OptionNumber(field));
  }
  template <class T>
  void Integer(std::string_view key, const T& field, std::int64_t, std::int64_t, std::string_view) {
    Add(key, std::to_string(field));
  }
  void Boolean(std::string_view key, const bool& field, std::string_view) {
    Add(key, field ? "true" : "false");
  }
  void Choice(std::string_view key, const std::string& field,
              std::initializer_list<std::string_view>, std::string_view) {
    Add(key, field);
  }
  void Text(std::string_view key, const std::string& field, std::string_view) { Add(key, field); }
  void RequiredText(std::string_view key, const std::string& field, std::string_view) {
    Add(key, field);
  }
  void Numbers(std::string_view key, std::span<const double> field, std::string_view) {
    std::string text;
    for (double v : field) text += (text.empty() ? "" : ",") + OptionNumber(v);
    Add(key, text);
  }
  template <class Options>
  void Table(std::string_view key, const Options& options, std::string_view) {
    const std::string saved = prefix_;
    prefix_ += std::string(key) + ".";
    const_cast<Options&>(options).Fields(*this);
    prefix_ = saved;
  }

 private:
  void Add(std::string_view key, std::string value) {
    pairs.emplace_back(prefix_ + std::string(key), std::move(value));
  }
  std::string prefix_;
};

/// The fields of `options` as `key value` pairs (numbers in shortest round-trip form).
template <class Options>
std::vector<std::pair<std::string, std::string>> FieldsToText(const Options& options) {
  FieldTextWriter writer;
  const_cast<Options&>(options).Fields(writer);
  return writer.pairs;
}

/// One `key value` setting read from a text (e.g. a genome header), with its line.
struct TextSetting {
  std::string key;
  std::string value;
  int line = 0;
};

/// Reads fields from `key value` settings: each must be a known key, in range;
/// missing keys keep the struct's value. Errors name `source`, the line and the key.
class FieldTextReader {
 public:
  FieldTextReader(const std::vector<TextSetting>& settings, std::string source)
      : settings_(settings), source_(std::move(source)), used_(settings.size(), false) {}

  void Number(std::string_view key, double& field, double min, double max, std::string_view) {
    if (const TextSetting* s = Find(key)) field = ParseNumber(*s, min, max);
  }
  template <class T>
  void Integer(std::string_view key, T& field, std::int64_t min, std::int64_t max,
               std::string_view) {
    if (const TextSetting* s = Find(key)) field = static_cast<T>(ParseInteger(*s, min, max));
  }
  void Boolean(std::string_view key, bool& field, std::string_view) {
    if (const TextSetting* s = Find(key)) {
      if (s->value != "true" && s->value != "false") Fail(*s, "expected true or false");
      field = s->value == "true";
    }
  }
  void Choice(std::string_view key, std::string& field,
              std::initializer_list<std::string_view> choices, std::string_view) {
    if (const TextSetting* s = Find(key)) {
      bool known = false;
      std::string list;
      for (std::string_view c : choices) {
        known = known || c == s->value;
        list += (list.empty() ? "" : ", ") + std::string(c);
      }
      if (!known) Fail(*s, "'" + s->value + "' is not one of " + list);
      field = s->value;
    }
  }
  void Text(std::string_view key, std::string& field, std::string_view) {
    if (const TextSetting* s = Find(key)) field = s->value;
  }
  void RequiredText(std::string_view key, std::string& field, std::string_view doc) {
    Text(key, field, doc);
  }
  void Numbers(std::string_view key, std::span<double> field, std::string_view) {
    if (const TextSetting* s = Find(key)) {
      std::vector<std::string> parts;
      std::stringstream in(s->value);
      std::string part;
      while (std::getline(in, part, ',')) parts.push_back(part);
      if (parts.size() != field.size())
        Fail(*s, "expected " + std::to_string(field.size()) + " numbers separated by commas");
      const double inf = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < field.size(); ++k)
        field[k] = ParseNumber(TextSetting{s->key, parts[k], s->line}, -inf, inf);
    }
  }
  template <class Options>
  void Table(std::string_view key, Options& options, std::string_view) {
    const std::string saved = prefix_;
    prefix_ += std::string(key) + ".";
    options.Fields(*this);
    prefix_ = saved;
  }
  /// Throws for the first setting no field took (`tolerated` keys excepted).
  void Finish(std::initializer_list<std::string_view> tolerated = {}) const;

 private:
  const TextSetting* Find(std::string_view key);
  double ParseNumber(const TextSetting& s, double min, double max) const;
  std::int64_t ParseInteger(const TextSetting& s, std::int64_t min, std::int64_t max) const;
  [[noreturn]] void Fail(const TextSetting& s, const std::string& message) const {
    throw Error(SourceLocation{source_, s.line, s.key}, message);
  }

  const std::vector<TextSetting>& settings_;
  std::string source_;
  std::vector<bool> used_;
  std::string prefix_;
};

/// Reads the fields of `options` from `settings`; every setting must be a field.
template <class Options>
void FieldsFromText(Options& options, const std::vector<TextSetting>& settings,
                    const std::string& source,
                    std::initializer_list<std::string_view> tolerated = {}) {
  FieldTextReader reader(settings, source);
  options.Fields(reader);
  reader.Finish(tolerated);
}

/// The fields as a JSON object (nested tables as objects).
template <class Options>
nlohmann::json FieldsToJson(const Options& options);
/// Reads the fields from a JSON object written by FieldsToJson; missing keys
/// keep the struct's value; errors name `source` and the key.
template <class Options>
void FieldsFromJson(Options& options, const nlohmann::json& json, const std::string& source);

class FieldJsonWriter {
 public:
  nlohmann::json json = nlohmann::json::object();
  void Number(std::string_view key, const double& field, double, double, std::string_view) {
    json[std::string(key)] = field;
  }
  template <class T>
  void Integer(std::string_view key, const T& field, std::int64_t, std::int64_t, std::string_view) {
    json[std::string(key)] = field;
  }
  void Boolean(std::string_view key, const bool& field, std::string_view) {
    json[std::string(key)] = field;
  }
  void Choice(std::string_view key, const std::string& field,
              std::initializer_list<std::string_view>, std::string_view) {
    json[std::string(key)] = field;
  }
  void Text(std::string_view key, const std::string& field, std::string_view) {
    json[std::string(key)] = field;
  }
  void RequiredText(std::string_view key, const std::string& field, std::string_view) {
    json[std::string(key)] = field;
  }
  void Numbers(std::string_view key, std::span<const double> field, std::string_view) {
    json[std::string(key)] = std::vector<double>(field.begin(), field.end());
  }
  template <class Options>
  void Table(std::string_view key, const Options& options, std::string_view) {
    json[std::string(key)] = FieldsToJson(options);
  }
};

class FieldJsonReader {
 public:
  FieldJsonReader(const nlohmann::json& json, std::string source)
      : json_(json), source_(std::move(source)) {}
  void Number(std::string_view key, double& field, double min, double max, std::string_view) {
    if (const nlohmann::json* v = Find(key)) field = InRange(key, Get<double>(key, *v), min, max);
  }
  template <class T>
  void Integer(std::string_view key, T& field, std::int64_t min, std::int64_t max,
               std::string_view) {
    if (const nlohmann::json* v = Find(key)) {
      // exactly, as a 64-bit integer (a double would round large seeds)
      if (!v->is_number_integer()) Fail(key, "expected an integer");
      const bool negative = v->is_number_unsigned() ? false : v->get<std::int64_t>() < 0;
      if (v->is_number_unsigned() &&
          v->get<std::uint64_t>() >
              static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
        Fail(key, "out of range");
      const std::int64_t i =
          negative ? v->get<std::int64_t>() : static_cast<std::int64_t>(v->get<std::uint64_t>());
      if (i < min || i > max)
        Fail(key, "value " + std::to_string(i) + " is out of range [" + std::to_string(min) + ", " +
                      std::to_string(max) + "]");
      field = static_cast<T>(i);
    }
  }
  void Boolean(std::string_view key, bool& field, std::string_view) {
    if (const nlohmann::json* v = Find(key)) field = Get<bool>(key, *v);
  }
  void Choice(std::string_view key, std::string& field,
              std::initializer_list<std::string_view> choices, std::string_view) {
    if (const nlohmann::json* v = Find(key)) {
      const std::string value = Get<std::string>(key, *v);
      bool known = false;
      for (std::string_view c : choices) known = known || c == value;
      if (!known) Fail(key, "'" + value + "' is not one of the allowed values");
      field = value;
    }
  }
  void Text(std::string_view key, std::string& field, std::string_view) {
    if (const nlohmann::json* v = Find(key)) field = Get<std::string>(key, *v);
  }
  void RequiredText(std::string_view key, std::string& field, std::string_view doc) {
    Text(key, field, doc);
  }
  void Numbers(std::string_view key, std::span<double> field, std::string_view) {
    if (const nlohmann::json* v = Find(key)) {
      if (!v->is_array() || v->size() != field.size())
        Fail(key, "expected " + std::to_string(field.size()) + " numbers");
      for (std::size_t k = 0; k < field.size(); ++k) {
        const double d = Get<double>(key, (*v)[k]);
        if (!std::isfinite(d)) Fail(key, "must be finite");
        field[k] = d;
      }
    }
  }
  template <class Options>
  void Table(std::string_view key, Options& options, std::string_view) {
    if (const nlohmann::json* v = Find(key))
      FieldsFromJson(options, *v, source_ + " " + std::string(key));
  }

 private:
  const nlohmann::json* Find(std::string_view key) {
    if (!json_.is_object()) Fail("", "expected an object");
    known_.emplace_back(key);
    auto it = json_.find(std::string(key));
    return it == json_.end() ? nullptr : &*it;
  }
  template <class T>
  T Get(std::string_view key, const nlohmann::json& v) const {
    try {
      return v.get<T>();
    } catch (const nlohmann::json::exception&) {
      Fail(key, "value of the wrong type");
    }
  }
  double InRange(std::string_view key, double v, double min, double max) const {
    if (std::isnan(v) || v < min || v > max)
      Fail(key, "value " + OptionNumber(v) + " is out of range [" + OptionNumber(min) + ", " +
                    OptionNumber(max) + "]");
    return v;
  }
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const {
    throw Error(SourceLocation{source_, 0, std::string(key)}, message);
  }
  const nlohmann::json& json_;
  std::string source_;
  std::vector<std::string> known_;  ///< the keys the fields looked for

 public:
  /// After Fields: a key of the object that no field looked for is an error (a misspelt key
  /// is never ignored), naming the nearest known one.
  void Finish() const {
    if (!json_.is_object()) return;
    for (const auto& [key, value] : json_.items())
      if (std::find(known_.begin(), known_.end(), key) == known_.end())
        Fail(key, "unknown key" + DidYouMean(key, known_));
  }
};

template <class Options>
nlohmann::json FieldsToJson(const Options& options) {
  FieldJsonWriter writer;
  const_cast<Options&>(options).Fields(writer);
  return writer.json;
}

template <class Options>
void FieldsFromJson(Options& options, const nlohmann::json& json, const std::string& source) {
  FieldJsonReader reader(json, source);
  options.Fields(reader);
  reader.Finish();
}

/// The rows of a docs key table, `| \`prefix.key\` | default | range | meaning |`.
class FieldMarkdownWriter {
 public:
  explicit FieldMarkdownWriter(std::string prefix = "") : prefix_(std::move(prefix)) {}
  std::vector<std::string> rows;
  void Number(std::string_view key, const double& field, double min, double max,
              std::string_view doc) {
    Row(key, OptionNumber(field), OptionNumber(min) + " – " + OptionNumber(max), doc);
  }
  template <class T>
  void Integer(std::string_view key, const T& field, std::int64_t min, std::int64_t max,
               std::string_view doc) {
    Row(key, std::to_string(field), std::to_string(min) + " – " + std::to_string(max), doc);
  }
  void Boolean(std::string_view key, const bool& field, std::string_view doc) {
    Row(key, field ? "`true`" : "`false`", "bool", doc);
  }
  void Choice(std::string_view key, const std::string& field,
              std::initializer_list<std::string_view> choices, std::string_view doc) {
    std::string list;
    for (std::string_view c : choices) list += (list.empty() ? "`" : ", `") + std::string(c) + "`";
    Row(key, "`\"" + field + "\"`", list, doc);
  }
  void Text(std::string_view key, const std::string& field, std::string_view doc) {
    Row(key, "`\"" + field + "\"`", "text", doc);
  }
  void RequiredText(std::string_view key, const std::string&, std::string_view doc) {
    Row(key, "required", "text", doc);
  }
  void Numbers(std::string_view key, std::span<const double> field, std::string_view doc) {
    std::string list;
    for (double v : field) list += (list.empty() ? "" : ", ") + OptionNumber(v);
    Row(key, "`[" + list + "]`", std::to_string(field.size()) + " finite numbers", doc);
  }
  template <class Options>
  void Table(std::string_view key, const Options& options, std::string_view) {
    const std::string saved = prefix_;
    prefix_ += std::string(key) + ".";
    const_cast<Options&>(options).Fields(*this);
    prefix_ = saved;
  }

 private:
  void Row(std::string_view key, const std::string& value, const std::string& range,
           std::string_view doc) {
    rows.push_back("| `" + prefix_ + std::string(key) + "` | " + value + " | " + range + " | " +
                   std::string(doc) + " |");
  }
  std::string prefix_;
};

/// A table of fields that a struct declares among others (a struct with several
/// tables, e.g. [stop] and [evolution]): `list(target, visitor)` lists them.
template <class T, class List>
struct FieldTable {
  T& target;
  List list;
  template <class Visitor>
  void Fields(Visitor& v) {
    list(target, v);
  }
};
template <class T, class List>
FieldTable(T&, List) -> FieldTable<T, List>;

/// The docs key table of `options` (a default-constructed struct: its defaults).
template <class Options>
std::string FieldsMarkdown(const Options& options, const std::string& prefix = "") {
  FieldMarkdownWriter writer(prefix);
  const_cast<Options&>(options).Fields(writer);
  std::string table = "| key | default | range | meaning |\n|---|---|---|---|\n";
  for (const std::string& row : writer.rows) table += row + "\n";
  return table;
}

}  // namespace evorof
