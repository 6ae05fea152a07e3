#include "evorof/common/files.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace evorof {
namespace {

// the whole of `text` into `out`, flushed; the errno of the first failure, or 0
int WriteAll(std::FILE* out, const std::string& text) {
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), out) != text.size() || std::fflush(out) != 0)
    return errno != 0 ? errno : EIO;
  return 0;
}

}  // namespace

Error WriteError(const std::string& file, int error_number) {
  return Error("cannot write " + file + ": " + std::strerror(error_number));
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  std::FILE* out = std::fopen(temporary.c_str(), "wb");
  if (out == nullptr) throw WriteError(path, errno);
  int failure = WriteAll(out, text);
  if (std::fclose(out) != 0 && failure == 0) failure = errno != 0 ? errno : EIO;
  std::error_code ec;
  if (failure != 0) {
    std::filesystem::remove(temporary, ec);
    throw WriteError(path, failure);
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    const std::string reason = ec.message();
    std::filesystem::remove(temporary, ec);
    throw Error("cannot write " + path + ": " + reason);
  }
}

std::string ReadFile(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw Error(SourceLocation{path, 0, ""}, "no such file");
  if (std::filesystem::is_directory(status))
    throw Error(SourceLocation{path, 0, ""}, "is a directory, not a file");
  // a device or a pipe could hold no end (/dev/zero) or block for ever
  if (!std::filesystem::is_regular_file(status))
    throw Error(SourceLocation{path, 0, ""}, "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(SourceLocation{path, 0, ""}, "cannot open: " + std::string(std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw Error(SourceLocation{path, 0, ""}, "cannot read");
  return text.str();
}

void CheckNotAnInput(const std::string& output, const std::string& flag,
                     const std::vector<std::string>& inputs) {
  if (output.empty()) return;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (input.empty() || !std::filesystem::equivalent(output, input, ec)) continue;
    std::string message = "'";
    message.append(output).append("' is the input file ").append(input);
    message.append(": it would be overwritten");
    throw Error(SourceLocation{"command line", 0, flag}, message);
  }
}

void WriteFile(const std::string& path, const std::string& text) {
  std::FILE* out = std::fopen(path.c_str(), "wb");
  if (out == nullptr) throw WriteError(path, errno);
  int failure = WriteAll(out, text);
  if (std::fclose(out) != 0 && failure == 0) failure = errno != 0 ? errno : EIO;
  if (failure != 0) throw WriteError(path, failure);
}

void WriteStdout(const std::string& text) {
  if (const int failure = WriteAll(stdout, text); failure != 0) throw WriteError("stdout", failure);
}

void WriteStderr(const std::string& text) {
  if (const int failure = WriteAll(stderr, text); failure != 0) throw WriteError("stderr", failure);
}

void CheckStdout() {
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0)
    throw WriteError("stdout", errno != 0 ? errno : EIO);
}

}  // namespace evorof
