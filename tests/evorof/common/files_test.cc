#include "evorof/common/files.h"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/common/error_of.h"
#include "tests/common/scratch_dir.h"

namespace evorof {
namespace {

using test_support::ErrorOf;
using ::testing::HasSubstr;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FilesTest, WritesAtomicallyAndLeavesNoTemporary) {
  const test_support::ScratchDir scratch("evorof_files_test");
  const std::string path = scratch / "a.json";
  WriteFileAtomically(path, "{}\n");
  EXPECT_EQ(Read(path), "{}\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

// a full device, a missing directory: "cannot write FILE: reason"
TEST(FilesTest, FailedWritesNameTheFileAndTheReason) {
  EXPECT_EQ(ErrorOf<Error>([] { WriteFile("/dev/full", "text"); }),
            "cannot write /dev/full: No space left on device");
  EXPECT_EQ(ErrorOf<Error>([] { WriteFileAtomically("/no/such/dir/summary.json", "{}"); }),
            "cannot write /no/such/dir/summary.json: No such file or directory");
}

// a read is of a regular file: a directory, a device without end or a pipe is named so
TEST(FilesTest, ReadsOnlyRegularFiles) {
  const test_support::ScratchDir scratch("evorof_read_test");
  const std::string file = scratch / "a.txt";
  WriteFile(file, "text\n");
  EXPECT_EQ(ReadFile(file), "text\n");
  EXPECT_EQ(ErrorOf<Error>([&] { ReadFile(scratch / "none.txt"); }),
            (scratch / "none.txt") + ": no such file");
  EXPECT_EQ(ErrorOf<Error>([&] { ReadFile(scratch.path()); }),
            scratch.path() + ": is a directory, not a file");
  EXPECT_EQ(ErrorOf<Error>([] { ReadFile("/dev/zero"); }), "/dev/zero: is a device, not a file");
  const std::string fifo = scratch / "fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(ErrorOf<Error>([&] { ReadFile(fifo); }), fifo + ": is a named pipe (FIFO), not a file");
  EXPECT_EQ(NotAFile(file), "");
  EXPECT_EQ(NotAFile(scratch.path()), "is a directory, not a file");
}

// an output that is one of the inputs, by path or by link, is refused before anything is written
TEST(FilesTest, AnOutputThatIsAnInputIsRefused) {
  const test_support::ScratchDir scratch("evorof_output_test");
  const std::string input = scratch / "robot.urdf", link = scratch / "link.urdf";
  WriteFile(input, "<robot/>\n");
  std::filesystem::create_symlink(input, link);
  EXPECT_THAT(ErrorOf<Error>([&] {
                CheckNotAnInput(link, "--csv", {"", input});
              }),
              HasSubstr("command line: --csv: '" + link + "' is the input file " + input));
  EXPECT_EQ(ErrorOf<Error>([&] { CheckNotAnInput(scratch / "out.csv", "--csv", {input}); }), "");
  EXPECT_EQ(ErrorOf<Error>([&] { CheckNotAnInput("", "--csv", {input}); }), "");
  EXPECT_EQ(Read(input), "<robot/>\n");
  // two outputs, one file: by path (neither exists yet), through ./ and a dangling link
  const std::string video = scratch / "X.mp4", dangling = scratch / "dangling.csv";
  std::filesystem::create_symlink(video, dangling);
  EXPECT_EQ(ErrorOf<Error>([&] {
              CheckNotAnInput({{"--video", video}, {"--csv", video}}, {input});
            }),
            "command line: --csv: '" + video +
                "' is also the file of --video: one output would replace the other");
  EXPECT_THAT(ErrorOf<Error>([&] {
                CheckNotAnInput({{"--video", scratch / "./X.mp4"}, {"--csv", dangling}}, {});
              }),
              HasSubstr("--csv: '" + dangling + "' is also the file of --video"));
  EXPECT_EQ(ErrorOf<Error>([&] {
              CheckNotAnInput({{"--video", video}, {"--filmstrip", ""}, {"--csv", scratch / "a"}},
                              {input});
            }),
            "");
}

// output printed piece by piece to a full stdout: CheckStdout reports it (in a child process,
// whose stdout is /dev/full)
TEST(FilesTest, CheckStdoutReportsAFailedPrintf) {
  std::fflush(stdout);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (std::freopen("/dev/full", "w", stdout) == nullptr) _exit(10);
    std::printf("a line\n");
    try {
      CheckStdout();
    } catch (const Error& e) {
      _exit(std::string(e.what()) == "cannot write stdout: No space left on device" ? 0 : 11);
    }
    _exit(12);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_NO_THROW(CheckStdout());
}

// one writer per directory: a second lock is refused naming the holder's pid, the lock goes
// with its holder (a process that ends, kill -9 too) and a forked worker does not keep it
TEST(FilesTest, ADirectoryHasOneWriterAtATime) {
  const test_support::ScratchDir scratch("evorof_lock_test");
  const std::string dir = scratch.path();
  EXPECT_EQ(DirectoryLock::Holder(dir), 0);
  pid_t worker = -1;
  {
    DirectoryLock lock(dir);
    EXPECT_EQ(DirectoryLock::Holder(dir), getpid());
    EXPECT_EQ(ErrorOf<Error>([&] { DirectoryLock second(dir); }),
              dir + ": is being written by another process (pid " + std::to_string(getpid()) +
                  "): one writer at a time; wait for it to end or stop it");
    // a worker forked without exec drops its copy: the lock goes with the parent's
    int released[2];
    ASSERT_EQ(pipe(released), 0);
    worker = fork();
    ASSERT_GE(worker, 0);
    if (worker == 0) {
      DirectoryLock::ReleaseInheritedLocks();
      (void)!write(released[1], "r", 1);
      sleep(30);
      _exit(0);
    }
    char byte = 0;
    ASSERT_EQ(read(released[0], &byte, 1), 1);
    close(released[0]);
    close(released[1]);
    const DirectoryLock moved(std::move(lock));  // moved, still held
    EXPECT_EQ(DirectoryLock::Holder(dir), getpid());
  }
  EXPECT_EQ(DirectoryLock::Holder(dir), 0);  // the worker still lives
  kill(worker, SIGKILL);
  waitpid(worker, nullptr, 0);
  // a holder killed with SIGKILL: the kernel frees its lock
  const pid_t holder = fork();
  ASSERT_GE(holder, 0);
  if (holder == 0) {
    const DirectoryLock lock(dir);
    sleep(30);
    _exit(0);
  }
  for (int k = 0; k < 500 && DirectoryLock::Holder(dir) != holder; ++k) usleep(10000);
  EXPECT_EQ(DirectoryLock::Holder(dir), holder);
  EXPECT_THAT(ErrorOf<Error>([&] { DirectoryLock second(dir); }),
              HasSubstr("(pid " + std::to_string(holder) + ")"));
  kill(holder, SIGKILL);
  waitpid(holder, nullptr, 0);
  EXPECT_EQ(DirectoryLock::Holder(dir), 0);
  EXPECT_EQ(ErrorOf<Error>([&] { DirectoryLock again(dir); }), "");
  // a directory that cannot hold the lock file
  EXPECT_THAT(ErrorOf<Error>([&] { DirectoryLock none(dir + "/missing"); }),
              HasSubstr("cannot write " + dir + "/missing/lock: No such file or directory"));
}

}  // namespace
}  // namespace evorof
