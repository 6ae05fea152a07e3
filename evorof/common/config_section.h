#pragma once
// Typed, validated reading of one table of a TOML experiment file.
//
// Each reader asks for its keys with a default and a range; the value read
// (or the default) is recorded in the resolved configuration that is written
// into the run directory. Finish() rejects every key nobody asked for, so a
// typo never passes silently. Errors name the file, the line and the key.

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "evorof/common/error.h"

namespace evorof {

class ConfigSection {
 public:
  /// Reads `table` (may be null: every key takes its default), a table found
  /// at `path` ("controller", "mutation.structure") of `file`. Values are
  /// recorded into `resolved` (may be null) at the same path.
  ConfigSection(const toml::table* table, std::string file, std::string path,
                toml::table* resolved);

  /// A floating-point (or integer) value in [min, max].
  double Number(std::string_view key, double default_value, double min, double max);
  /// An integer value in [min, max].
  std::int64_t Integer(std::string_view key, std::int64_t default_value, std::int64_t min,
                       std::int64_t max);
  bool Boolean(std::string_view key, bool default_value);
  /// A string; when `allowed` is not empty the value must be one of them.
  std::string String(std::string_view key, std::string_view default_value,
                     std::initializer_list<std::string_view> allowed = {});
  /// A string that must be present.
  std::string RequiredString(std::string_view key);
  /// A list of numbers (any length when `length` is 0).
  std::vector<double> Numbers(std::string_view key, const std::vector<double>& default_value,
                              std::size_t length = 0);

  /// True when the key is present in the file.
  bool Has(std::string_view key) const;
  /// The nested table `key` (absent: an empty section whose keys take defaults).
  ConfigSection Section(std::string_view key);

  /// Throws evorof::Error naming the first key that was never read, with the nearest key
  /// that was read as a suggestion ("did you mean `max_generations`?").
  void Finish() const;

  /// The keys read so far (valid or not present), in reading order.
  const std::vector<std::string>& read_keys() const { return read_; }
  /// Of `keys`, those present and not read yet; they count as read from now on (Finish
  /// accepts them). For keys of a type other than the one chosen, e.g. after --set switched it.
  std::vector<std::string> Ignore(const std::vector<std::string>& keys);

  /// Where the key is: its file and line, "--set" for a value given there, or the file alone
  /// for a key that is not present. For errors found after reading (a minimum above a maximum).
  SourceLocation Location(std::string_view key) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  const toml::node* Find(std::string_view key);
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const;
  /// The file and line of a key's node, or "--set" for a value given on the command line.
  SourceLocation Where(const toml::node* node, std::string_view key) const;
  toml::table* Resolved();
  std::string KeyPath(std::string_view key) const;

  const toml::table* table_;
  std::string file_;
  std::string path_;
  toml::table* resolved_root_;
  std::vector<std::string> read_;
};

/// The source path of TOML nodes made from `--set key=value` (ApplyOverride): errors about
/// them name "--set", not the experiment file.
inline constexpr std::string_view kOverrideSource = "--set";

/// Parses a TOML file; a syntax error or a missing file becomes evorof::Error
/// with the file and line.
toml::table ParseTomlFile(const std::string& path);

}  // namespace evorof
