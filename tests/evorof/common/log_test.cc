#include "evorof/common/log.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "evorof/common/error.h"
#include "tests/common/scratch_dir.h"

namespace evorof {
namespace {

TEST(LogTest, PerModuleLevels) {
  SetLogLevels("warn,engine=debug");
  EXPECT_TRUE(Logger("engine")->should_log(spdlog::level::debug));
  EXPECT_FALSE(Logger("island")->should_log(spdlog::level::info));
  EXPECT_TRUE(Logger("island")->should_log(spdlog::level::warn));
  SetLogLevels("island=trace");
  EXPECT_TRUE(Logger("island")->should_log(spdlog::level::trace));
  SetLogLevels("warn,island=warn,engine=warn");
}

TEST(LogTest, BadLevelNamesTheEntry) {
  try {
    SetLogLevels("info,engine=loud");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("engine=loud"), std::string::npos) << e.what();
  }
}

TEST(LogTest, WritesToFile) {
  const test_support::ScratchDir scratch("evorof_log_test");
  const std::string path = scratch / "evorof_log_test.txt";
  SetLogFile(path);
  SetLogLevels("warn,filetest=info");
  Logger("filetest")->info("hello {}", 42);
  Logger("filetest")->flush();
  SetLogFile("");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("[filetest] [info] hello 42"), std::string::npos) << text.str();
}

// the console filter hides info lines from stderr while the file still gets them
TEST(LogTest, ConsoleLevelFiltersOnlyTheTerminal) {
  const test_support::ScratchDir scratch("evorof_log_console_test");
  const std::string path = scratch / "evorof_log_console_test.txt";
  SetLogFile(path);
  SetLogLevels("warn,consoletest=info");
  SetConsoleLogLevel(spdlog::level::warn);
  testing::internal::CaptureStderr();
  Logger("consoletest")->info("only in the file");
  Logger("consoletest")->warn("in both");
  Logger("consoletest")->flush();
  const std::string console = testing::internal::GetCapturedStderr();
  SetConsoleLogLevel(spdlog::level::trace);
  SetLogFile("");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(console.find("only in the file"), std::string::npos) << console;
  EXPECT_NE(console.find("in both"), std::string::npos) << console;
  EXPECT_NE(text.str().find("only in the file"), std::string::npos) << text.str();
}

}  // namespace
}  // namespace evorof
