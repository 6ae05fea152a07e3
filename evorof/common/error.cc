#include "evorof/common/error.h"

namespace evorof {

std::string FormatError(const SourceLocation& where, const std::string& message) {
  std::string out;
  if (!where.file.empty()) {
    out.append(where.file);
    if (where.line > 0) out.append(":").append(std::to_string(where.line));
    out.append(": ");
  } else if (where.line > 0) {
    out.append("line ").append(std::to_string(where.line)).append(": ");
  }
  if (!where.element.empty()) out.append(where.element).append(": ");
  out.append(message);
  return out;
}

}  // namespace evorof
