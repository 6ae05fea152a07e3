#pragma once

#include "evorof_version.h"

namespace evorof {

/// The project's version, "MAJOR.MINOR.PATCH".
inline constexpr const char* kVersion = EVOROF_VERSION_STRING;

}  // namespace evorof
