#pragma once
// The error type of evorof: what failed and where (file, line, element).
//
// Thrown for bad user input (configuration, genome, protocol line). The
// executables catch it, print what() as one line on stderr and exit with 2.

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace evorof {

/// Where a piece of user input sits: any field may be empty / zero.
struct SourceLocation {
  std::string file;     ///< path of the file (or a command / stream name)
  int line = 0;         ///< 1-based line number, 0 when unknown
  std::string element;  ///< key, gene, element or field name
};

/// `text` with its control characters (a NUL in a key, a tab, a newline or an escape sequence
/// in a file name) as \xHH: the one place that keeps an error one line showing what it names.
std::string VisibleText(std::string_view text);

/// Formats "file:line: element: message", leaving out what is unknown, as VisibleText.
std::string FormatError(const SourceLocation& where, const std::string& message);

/// " (did you mean `max_generations`?)" naming the candidate nearest to `name` (fewest
/// single-character edits, at most a third of the name's length and at least 2), or "" when
/// none is that near. For unknown keys and flags.
std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates);
/// The candidate DidYouMean names, or "" when none is that near.
std::string NearestName(std::string_view name, const std::vector<std::string>& candidates);

/// Exit codes shared by the executables.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;  ///< a bug: an invariant broke
inline constexpr int kExitBadInput = 2;  ///< the user's input was wrong
inline constexpr int kExitDiverged = 3;  ///< the simulation blew up

/// Bad input to evorof: a configuration key, a genome line, a protocol line; or, with another
/// exit code, a failure that is not the input's but keeps what was done (a worker process
/// killed by a signal: kExitInternal).
class Error : public std::runtime_error {
 public:
  /// `message` as VisibleText (a path in it may hold a newline)
  explicit Error(const std::string& message)
      : std::runtime_error(VisibleText(message)), message_(message) {}
  Error(SourceLocation where, const std::string& message, int exit_code = kExitBadInput)
      : std::runtime_error(FormatError(where, message)),
        where_(std::move(where)),
        message_(message),
        exit_code_(exit_code) {}

  const SourceLocation& where() const { return where_; }
  /// What is wrong, without where(): to name the same fault at another place.
  const std::string& message() const { return message_; }
  /// The exit code the executables end with: kExitBadInput unless said otherwise.
  int exit_code() const { return exit_code_; }

 private:
  SourceLocation where_;
  std::string message_;
  int exit_code_ = kExitBadInput;
};

}  // namespace evorof
