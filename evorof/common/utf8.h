#pragma once
// UTF-8 validation of text read from users (URDF files, protocol lines).

#include <cstddef>
#include <string>
#include <string_view>

namespace evorof {

/// Byte offset of the first byte of `text` that is not part of well-formed UTF-8
/// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF), or
/// std::string_view::npos when all of it is.
std::size_t FirstInvalidUtf8(std::string_view text);

/// At most `max_bytes` of `text` for a message, as printable ASCII: every other byte (a
/// control character, UTF-8 beyond ASCII, a sequence the cut split) as \xHH, and "..." when
/// cut, so the message is safe on any terminal and valid UTF-8 wherever it goes.
std::string PrintableExcerpt(std::string_view text, std::size_t max_bytes = 200);

}  // namespace evorof
