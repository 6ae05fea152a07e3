#pragma once
// Test helper: a fresh, uniquely named directory in the system temporary directory for a
// test's files, removed with everything in it when the test is done. Tests can run twice
// or side by side without meeting each other's files; a failed test keeps its directory
// (and says where) so it can be inspected.

#include <stdlib.h>  // mkdtemp

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include <gtest/gtest.h>

namespace test_support {

class ScratchDir {
 public:
  /// Makes `<temp_directory_path()>/<name>_XXXXXX`; throws std::runtime_error on failure.
  explicit ScratchDir(std::string_view name) {
    std::string pattern = std::filesystem::temp_directory_path().string();
    pattern.append("/").append(name).append("_XXXXXX");
    std::string made = pattern;  // mkdtemp fills in the X's
    if (mkdtemp(made.data()) == nullptr) {
      const int error = errno;
      std::string message = "cannot make the scratch directory ";
      message.append(pattern).append(": ").append(std::strerror(error));
      throw std::runtime_error(message);
    }
    path_ = std::move(made);
  }

  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  /// Removes the directory and everything in it, unless the current test has failed:
  /// then it stays and its path goes to stderr. Never throws.
  ~ScratchDir() {
    if (::testing::Test::HasFailure()) {
      std::cerr << "kept " << path_ << "\n";
      return;
    }
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }

  /// The directory.
  const std::string& path() const { return path_; }

  /// A path inside the directory (not created).
  std::string operator/(std::string_view leaf) const {
    std::string result = path_;
    result.append("/").append(leaf);
    return result;
  }

 private:
  std::string path_;
};

}  // namespace test_support
