#pragma once
// A CSV file of the run directory that grows by one row at a time and is continued
// from a checkpoint: an environment's own rows (an organism's windows.csv, collision
// avoidance's collisions.csv). Each row is flushed as it is written, so a killed run
// keeps it; a checkpoint records bytes(), and Resume drops the rows written after it.

#include <cstdint>
#include <fstream>
#include <string>

namespace evorof {

class RowFile {
 public:
  /// Starts `path` anew with its `header` line (no newline). Throws "cannot write FILE: ...".
  void Begin(const std::string& path, const std::string& header);
  /// Continues `path` at `bytes` (what bytes() said at the checkpoint); rows after it are
  /// dropped. Throws evorof::Error naming the file when it is shorter than that.
  void Resume(const std::string& path, std::int64_t bytes);
  bool is_open() const { return out_.is_open(); }
  /// Appends one row (no newline) and flushes it. Throws "cannot write FILE: ...".
  void Append(const std::string& row);
  /// The file's length so far (0 when not open).
  std::int64_t bytes();
  void Close();

 private:
  std::ofstream out_;
  std::string path_;
};

}  // namespace evorof
