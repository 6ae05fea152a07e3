#pragma once
// The error type of robot3d: bad input (URDF, arena, command line) with
// the file and element it concerns. Executables print what() as one line on
// stderr and exit with code 2.

#include <stdexcept>
#include <string>

#include "evorof/common/error.h"

namespace robot3d {

using evorof::FormatError;
using evorof::SourceLocation;

/// Bad input to robot3d: a URDF element, an arena line, a command-line value.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  Error(SourceLocation where, const std::string& message)
      : std::runtime_error(FormatError(where, message)), where_(std::move(where)) {}

  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

}  // namespace robot3d
