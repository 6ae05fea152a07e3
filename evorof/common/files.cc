#include "evorof/common/files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace evorof {
namespace {

// the whole of `text` into `out`, flushed; the errno of the first failure, or 0
int WriteAll(std::FILE* out, const std::string& text) {
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), out) != text.size() || std::fflush(out) != 0)
    return errno != 0 ? errno : EIO;
  return 0;
}

// the lock files this process holds, closed by ReleaseInheritedLocks in a forked child
std::vector<int>& HeldLocks() {
  static std::vector<int> held;
  return held;
}

// the pid written in the lock file `fd`, -1 when there is none yet
long PidIn(int fd) {
  char text[32] = {};
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return -1;
  char* end = nullptr;
  const long pid = std::strtol(text, &end, 10);
  return end != text && pid > 0 ? pid : -1;
}

}  // namespace

DirectoryLock::DirectoryLock(const std::string& directory) {
  const std::string file = directory + "/" + kFileName;
  fd_ = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw WriteError(file, errno);
  // a moment's patience: Holder() of another process looks with a shared lock for an instant
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  while (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int failure = errno;
    if ((failure == EWOULDBLOCK || failure == EINTR) &&
        std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    const long pid = PidIn(fd_);
    close(fd_);
    fd_ = -1;
    if (failure != EWOULDBLOCK)
      throw Error(SourceLocation{directory, 0, ""},
                  std::string("cannot lock ") + kFileName + ": " + std::strerror(failure));
    throw Error(SourceLocation{directory, 0, ""},
                "is being written by another process (pid " +
                    (pid > 0 ? std::to_string(pid) : std::string("unknown")) +
                    "): one writer at a time; wait for it to end or stop it");
  }
  const std::string pid = std::to_string(static_cast<long>(getpid())) + "\n";
  if (ftruncate(fd_, 0) != 0 ||
      pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int failure = errno != 0 ? errno : EIO;
    close(fd_);
    fd_ = -1;
    throw WriteError(file, failure);
  }
  HeldLocks().push_back(fd_);
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

DirectoryLock& DirectoryLock::operator=(DirectoryLock&& other) noexcept {
  if (this != &other) {
    this->~DirectoryLock();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

DirectoryLock::~DirectoryLock() {
  if (fd_ < 0) return;
  std::vector<int>& held = HeldLocks();
  const auto it = std::find(held.begin(), held.end(), fd_);
  // not there: a forked child released its copy already (the number may be reused)
  if (it != held.end()) {
    held.erase(it);
    close(fd_);  // the kernel drops the lock with the last descriptor
  }
  fd_ = -1;
}

long DirectoryLock::Holder(const std::string& directory) {
  const std::string file = directory + "/" + kFileName;
  const int fd = open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  long holder = 0;
  if (flock(fd, LOCK_SH | LOCK_NB) == 0)
    flock(fd, LOCK_UN);
  else
    holder = PidIn(fd);
  close(fd);
  return holder;
}

void DirectoryLock::ReleaseInheritedLocks() {
  for (const int fd : HeldLocks()) close(fd);
  HeldLocks().clear();
}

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

std::string NotAFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_regular_file(status)) return "";
  if (!fs::exists(status)) return "no such file";
  if (fs::is_directory(status)) return "is a directory, not a file";
  // a device or a pipe could hold no end (/dev/zero) or block for ever
  if (fs::is_fifo(status)) return "is a named pipe (FIFO), not a file";
  if (fs::is_block_file(status) || fs::is_character_file(status))
    return "is a device, not a file";
  if (fs::is_socket(status)) return "is a socket, not a file";
  return "not a regular file";
}

std::string ReadFile(const std::string& path) {
  if (const std::string reason = NotAFile(path); !reason.empty())
    throw Error(SourceLocation{path, 0, ""}, reason);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(SourceLocation{path, 0, ""}, "cannot open: " + std::string(std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw Error(SourceLocation{path, 0, ""}, "cannot read");
  return text.str();
}

namespace {

// `a` and `b` name one file: by link when both exist, else by their resolved paths
bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (std::filesystem::equivalent(a, b, ec)) return true;
  // absolute, through links (one whose target does not exist yet too), then normalized
  auto resolved = [&ec](const std::string& path) {
    std::filesystem::path p = std::filesystem::absolute(path, ec);
    for (int k = 0; k < 40 && std::filesystem::is_symlink(p, ec); ++k) {
      const std::filesystem::path target = std::filesystem::read_symlink(p, ec);
      p = target.is_absolute() ? target : p.parent_path() / target;
    }
    return std::filesystem::weakly_canonical(p, ec);
  };
  const std::filesystem::path resolved_a = resolved(a);
  if (ec) return false;
  const std::filesystem::path resolved_b = resolved(b);
  return !ec && resolved_a == resolved_b;
}

}  // namespace

void CheckNotAnInput(const std::vector<OutputFile>& outputs,
                     const std::vector<std::string>& inputs) {
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const OutputFile& output = outputs[k];
    if (output.path.empty()) continue;
    const SourceLocation where{"command line", 0, output.flag};
    for (const std::string& input : inputs) {
      std::error_code ec;
      if (input.empty() || !std::filesystem::equivalent(output.path, input, ec)) continue;
      throw Error(where,
                  "'" + output.path + "' is the input file " + input + ": it would be overwritten");
    }
    for (std::size_t e = 0; e < k; ++e) {
      if (outputs[e].path.empty() || !SameFile(outputs[e].path, output.path)) continue;
      throw Error(where, "'" + output.path + "' is also the file of " + outputs[e].flag +
                             ": one output would replace the other");
    }
  }
}

void CheckNotAnInput(const std::string& output, const std::string& flag,
                     const std::vector<std::string>& inputs) {
  CheckNotAnInput({OutputFile{flag, output}}, inputs);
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
