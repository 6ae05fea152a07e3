#pragma once
// The error type of robot3d: bad input (URDF, arena, command line) with
// the file and element it concerns. It is an evorof::Error, so one
// `catch (const evorof::Error&)` reports bad input (exit code 2) for both;
// a handler for robot3d::Error alone must come before one for evorof::Error.

#include <string>
#include <utility>

#include "evorof/common/error.h"
#include "evorof/common/files.h"

namespace robot3d {

using evorof::FormatError;
using evorof::SourceLocation;

/// Bad input to robot3d: a URDF element, an arena line, a command-line value.
class Error : public evorof::Error {
 public:
  explicit Error(const std::string& message) : evorof::Error(message) {}
  Error(SourceLocation where, const std::string& message)
      : evorof::Error(std::move(where), message) {}
  /// With the exit code the executables end with (evorof::kExitInternal: a bug, not input).
  Error(SourceLocation where, const std::string& message, int exit_code)
      : evorof::Error(std::move(where), message, exit_code) {}
  // what() and where() are evorof::Error's
};

/// The whole text of an input file (evorof::ReadFile: no directories, devices or pipes), its
/// errors as robot3d::Error ("FILE: no such file").
inline std::string ReadInputFile(const std::string& path) {
  try {
    return evorof::ReadFile(path);
  } catch (const evorof::Error& e) {
    throw Error(e.what());
  }
}

}  // namespace robot3d
