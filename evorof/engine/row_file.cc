#include "evorof/engine/row_file.h"

#include <cerrno>
#include <filesystem>

#include "evorof/common/error.h"
#include "evorof/common/files.h"

namespace evorof {

void RowFile::Begin(const std::string& path, const std::string& header) {
  Close();
  path_ = path;
  out_.open(path_, std::ios::trunc);
  if (!out_) throw WriteError(path_, errno);
  Append(header);
}

void RowFile::Resume(const std::string& path, std::int64_t bytes) {
  Close();
  path_ = path;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path_, ec);
  if (ec || bytes < 0 || static_cast<std::int64_t>(size) < bytes)
    throw Error(SourceLocation{path_, 0, ""},
                "shorter than the checkpoint says: the run directory was changed");
  std::filesystem::resize_file(path_, static_cast<std::uintmax_t>(bytes), ec);
  if (ec) throw Error(SourceLocation{path_, 0, ""}, "cannot shorten: " + ec.message());
  out_.open(path_, std::ios::app);
  if (!out_) throw WriteError(path_, errno);
}

void RowFile::Append(const std::string& row) {
  out_ << row << '\n';
  out_.flush();
  if (!out_) throw WriteError(path_, errno);
}

std::int64_t RowFile::bytes() {
  return out_.is_open() ? static_cast<std::int64_t>(out_.tellp()) : 0;
}

void RowFile::Close() {
  if (out_.is_open()) out_.close();
}

}  // namespace evorof
