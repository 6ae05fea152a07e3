#include "evorof/common/config_section.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "evorof/common/error.h"
#include "evorof/common/files.h"

namespace evorof {

ConfigSection::ConfigSection(const toml::table* table, std::string file, std::string path,
                             toml::table* resolved)
    : table_(table), file_(std::move(file)), path_(std::move(path)), resolved_root_(resolved) {}

std::string ConfigSection::KeyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const toml::node* ConfigSection::Find(std::string_view key) {
  read_.emplace_back(key);
  return table_ ? table_->get(key) : nullptr;
}

SourceLocation ConfigSection::Where(const toml::node* node, std::string_view key) const {
  if (node == nullptr) return SourceLocation{file_, 0, KeyPath(key)};
  const toml::source_region& source = node->source();
  if (source.path && *source.path == kOverrideSource)
    return SourceLocation{std::string(kOverrideSource), 0, KeyPath(key)};
  return SourceLocation{file_, static_cast<int>(source.begin.line), KeyPath(key)};
}

SourceLocation ConfigSection::Location(std::string_view key) const {
  return Where(table_ ? table_->get(key) : nullptr, key);
}

void ConfigSection::Fail(std::string_view key, const std::string& message) const {
  throw Error(Location(key), message);
}

toml::table* ConfigSection::Resolved() {
  if (!resolved_root_) return nullptr;
  toml::table* table = resolved_root_;
  std::string_view rest = path_;
  while (!rest.empty()) {
    const std::size_t dot = rest.find('.');
    const std::string_view part = rest.substr(0, dot);
    auto [it, inserted] = table->insert(part, toml::table{});
    table = it->second.as_table();
    if (!table) return nullptr;
    rest = dot == std::string_view::npos ? std::string_view{} : rest.substr(dot + 1);
  }
  return table;
}

double ConfigSection::Number(std::string_view key, double default_value, double min, double max) {
  double value = default_value;
  if (const toml::node* node = Find(key)) {
    if (auto v = node->value<double>(); v && (node->is_floating_point() || node->is_integer())) {
      value = *v;
    } else {
      Fail(key, "expected a number");
    }
    // an infinity only where the range itself is unbounded (e.g. no fitness threshold)
    if (std::isnan(value) || (std::isinf(value) && value != min && value != max))
      Fail(key, "must be a finite number");
    if (value < min || value > max) {
      std::ostringstream range;
      range << "value " << value << " is out of range [" << min << ", " << max << "]";
      Fail(key, range.str());
    }
  }
  if (auto* resolved = Resolved()) resolved->insert_or_assign(key, value);
  return value;
}

std::int64_t ConfigSection::Integer(std::string_view key, std::int64_t default_value,
                                    std::int64_t min, std::int64_t max) {
  std::int64_t value = default_value;
  if (const toml::node* node = Find(key)) {
    if (!node->is_integer()) Fail(key, "expected an integer");
    value = *node->value<std::int64_t>();
    if (value < min || value > max) {
      Fail(key, "value " + std::to_string(value) + " is out of range [" + std::to_string(min) +
                    ", " + std::to_string(max) + "]");
    }
  }
  if (auto* resolved = Resolved()) resolved->insert_or_assign(key, value);
  return value;
}

bool ConfigSection::Boolean(std::string_view key, bool default_value) {
  bool value = default_value;
  if (const toml::node* node = Find(key)) {
    if (!node->is_boolean()) Fail(key, "expected true or false");
    value = *node->value<bool>();
  }
  if (auto* resolved = Resolved()) resolved->insert_or_assign(key, value);
  return value;
}

std::string ConfigSection::String(std::string_view key, std::string_view default_value,
                                  std::initializer_list<std::string_view> allowed) {
  std::string value(default_value);
  if (const toml::node* node = Find(key)) {
    if (!node->is_string()) Fail(key, "expected a string");
    value = *node->value<std::string>();
    if (allowed.size() > 0 && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      Fail(key, "'" + value + "' is not one of: " + list);
    }
  }
  if (auto* resolved = Resolved()) resolved->insert_or_assign(key, value);
  return value;
}

std::string ConfigSection::RequiredString(std::string_view key) {
  if (!Has(key)) {
    read_.emplace_back(key);
    throw Error(SourceLocation{file_, 0, KeyPath(key)}, "required key is missing");
  }
  return String(key, "");
}

std::vector<double> ConfigSection::Numbers(std::string_view key,
                                           const std::vector<double>& default_value,
                                           std::size_t length) {
  std::vector<double> values = default_value;
  if (const toml::node* node = Find(key)) {
    const toml::array* array = node->as_array();
    if (!array) Fail(key, "expected a list of numbers");
    values.clear();
    for (const toml::node& element : *array) {
      auto v = element.value<double>();
      if (!v || !(element.is_floating_point() || element.is_integer()) || !std::isfinite(*v))
        Fail(key, "expected a list of finite numbers");
      values.push_back(*v);
    }
    if (length != 0 && values.size() != length)
      Fail(key,
           "expected " + std::to_string(length) + " numbers, got " + std::to_string(values.size()));
  }
  if (auto* resolved = Resolved()) {
    toml::array array;
    for (double v : values) array.push_back(v);
    resolved->insert_or_assign(key, std::move(array));
  }
  return values;
}

bool ConfigSection::Has(std::string_view key) const {
  return table_ && table_->get(key) != nullptr;
}

ConfigSection ConfigSection::Section(std::string_view key) {
  const toml::table* sub = nullptr;
  if (const toml::node* node = Find(key)) {
    sub = node->as_table();
    if (!sub) Fail(key, "expected a table");
  }
  return ConfigSection(sub, file_, KeyPath(key), resolved_root_);
}

void ConfigSection::Finish() const {
  if (!table_) return;
  for (auto&& [key, node] : *table_) {
    if (std::find(read_.begin(), read_.end(), key.str()) == read_.end()) {
      std::string message("unknown key");
      message.append(DidYouMean(key.str(), read_));
      throw Error(Where(&node, key.str()), message);
    }
  }
}

std::vector<std::string> ConfigSection::Ignore(const std::vector<std::string>& keys) {
  std::vector<std::string> ignored;
  for (const std::string& key : keys) {
    if (!Has(key) || std::find(read_.begin(), read_.end(), key) != read_.end() ||
        std::find(ignored.begin(), ignored.end(), key) != ignored.end())
      continue;
    ignored.push_back(key);
  }
  read_.insert(read_.end(), ignored.begin(), ignored.end());
  return ignored;
}

toml::table ParseTomlFile(const std::string& path) {
  if (const std::string reason = NotAFile(path); !reason.empty())
    throw Error(SourceLocation{path, 0, ""}, reason);
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw Error(SourceLocation{path, static_cast<int>(e.source().begin.line), ""},
                std::string(e.description()));
  }
}

}  // namespace evorof
