#pragma once
// UTF-8 validation of text read from users (URDF files, protocol lines).

#include <cstddef>
#include <string_view>

namespace evorof {

/// Byte offset of the first byte of `text` that is not part of well-formed UTF-8
/// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF), or
/// std::string_view::npos when all of it is.
std::size_t FirstInvalidUtf8(std::string_view text);

}  // namespace evorof
