#pragma once
// The one-line message of a command-line mistake, shared by build/bin/evorof and
// build/bin/robot3d (header-only: each executable links CLI11 itself):
//
//   evorof: command line: The following argument was not expected: --seeds (did you mean `--seed`?)

#include <charconv>
#include <cstdint>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "evorof/common/error.h"

namespace evorof {

/// CLI11's message, with the nearest flag of the (sub)command given when an argument was not
/// expected or a flag is unknown.
inline std::string CommandLineMessage(const CLI::App& app, const CLI::ParseError& error) {
  std::string message = error.what();
  const CLI::App* command = &app;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : command->get_subcommands()) {
      command = sub;
      deeper = true;
      break;
    }
  }
  std::vector<std::string> flags;
  for (const CLI::Option* option : command->get_options()) {
    for (const std::string& name : option->get_lnames()) flags.push_back("--" + name);
  }
  for (const std::string& argument : command->remaining(true)) {
    if (argument.rfind("--", 0) != 0) continue;
    const std::string flag = argument.substr(0, argument.find('='));
    const std::string suggestion = DidYouMean(flag, flags);
    if (!suggestion.empty()) return message.append(suggestion);
  }
  return message;
}

/// The check of a --seed flag: an integer in [0, 2^63 - 1], the range of `[run] seed` (CLI11
/// would wrap a negative one, saturate one beyond 2^64 - 1 and take an empty one as no value).
inline CLI::Validator SeedValidator() {
  return CLI::Validator(
      [](const std::string& text) {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        const bool valid =
            !text.empty() && text.front() != '-' && text.front() != '+' && error == std::errc() &&
            stop == end &&
            value <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
        return valid ? std::string() : "must be an integer in [0, 2^63 - 1]";
      },
      "UINT");
}

}  // namespace evorof
