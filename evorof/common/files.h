#pragma once
// Checked file input and output: every write of a result either completes or throws
// evorof::Error "cannot write FILE: reason" (a full disk, a read-only place, /dev/full);
// a file read is whole or an error naming the file.

#include <string>
#include <vector>

#include "evorof/common/error.h"

namespace evorof {

/// The error of a failed write: "cannot write FILE: reason" (strerror of `error_number`).
Error WriteError(const std::string& file, int error_number);

/// Writes `text` to `path` through a temporary file renamed over it, so a reader
/// never sees half a file; the temporary is removed when a write fails. Throws WriteError.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// Writes `text` to `path` in place (a path the user named, which may be a device or a
/// pipe), replacing what it held. Throws WriteError.
void WriteFile(const std::string& path, const std::string& text);

/// What keeps `path` from being read as a file: "" for a regular file (or a link to one), else
/// "no such file", "is a directory, not a file", "is a named pipe (FIFO), not a file", "is a
/// device, not a file", "is a socket, not a file". The one wording of every such message.
std::string NotAFile(const std::string& path);

/// The whole text of the regular file `path`; throws evorof::Error naming it (NotAFile's
/// reason, "cannot open: reason", "cannot read").
std::string ReadFile(const std::string& path);

/// An output file of a command and the flag that names it (an empty path: not asked for).
struct OutputFile {
  std::string flag;
  std::string path;
};

/// Throws evorof::Error naming the output's flag on the command line when an output file is
/// one of `inputs` (by path, symbolic link or hard link: a result never overwrites what it is
/// made from), or the same file as an earlier output (also when it does not exist yet: one
/// would replace the other). Empty paths are skipped.
void CheckNotAnInput(const std::vector<OutputFile>& outputs,
                     const std::vector<std::string>& inputs);

/// The same for one output.
void CheckNotAnInput(const std::string& output, const std::string& flag,
                     const std::vector<std::string>& inputs);

/// One writer per directory: an advisory lock (flock) on DIRECTORY/lock, which holds the
/// holder's pid, taken for the object's life and released by the kernel when the process
/// ends however it ends (kill -9 too). Children started with exec do not inherit it; forked
/// children that do not exec drop their copy with ReleaseInheritedLocks.
class DirectoryLock {
 public:
  /// Takes the lock of the existing directory `directory`. Throws evorof::Error naming the
  /// directory and the holder's pid when another process holds it ("is being written by
  /// another process (pid N)"), or when the lock file cannot be made.
  explicit DirectoryLock(const std::string& directory);
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock& operator=(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  ~DirectoryLock();

  /// The pid of the process holding the lock of `directory`, 0 when none does (-1 when one
  /// does whose pid is not written yet).
  static long Holder(const std::string& directory);
  /// In a forked child that goes on without exec (a worker): closes its copies of this
  /// process's locks, so that only the parent holds them.
  static void ReleaseInheritedLocks();

  /// The lock file's name inside the directory.
  static constexpr const char* kFileName = "lock";

 private:
  int fd_ = -1;
};

/// Writes `text` to stdout and flushes it. Throws WriteError naming "stdout".
void WriteStdout(const std::string& text);

/// Writes `text` to stderr (unbuffered). Throws WriteError naming "stderr".
void WriteStderr(const std::string& text);

/// Flushes stdout and throws WriteError naming "stdout" if that or any earlier write to it
/// (printf and the like) failed: the check after output printed piece by piece.
void CheckStdout();

}  // namespace evorof
