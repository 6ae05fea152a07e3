#include "robot3d/render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "robot3d/common/error.h"

extern char** environ;

namespace robot3d::render {
namespace {

constexpr std::array<const char*, 10> kPresets = {"ultrafast", "superfast", "veryfast", "faster",
                                                  "fast",      "medium",    "slow",     "slower",
                                                  "veryslow",  "placebo"};

bool IsExecutableFile(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && access(path.c_str(), X_OK) == 0;
}

std::string FormatNumber(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

}  // namespace

std::string FindExecutable(const std::string& name) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return IsExecutableFile(name) ? name : "";
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  const std::string entries = path;
  std::size_t start = 0;
  while (start <= entries.size()) {
    std::size_t end = entries.find(':', start);
    if (end == std::string::npos) end = entries.size();
    const std::string dir = end > start ? entries.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + name;
    if (IsExecutableFile(candidate)) return candidate;
    start = end + 1;
  }
  return "";
}

std::string RequireFfmpeg(const VideoOptions& options) {
  const std::string found = FindExecutable(options.ffmpeg);
  if (found.empty()) {
    throw Error("video: ffmpeg ('" + options.ffmpeg +
                "') not found on PATH: install the Debian package 'ffmpeg' to write videos");
  }
  return found;
}

void CheckWritable(const std::string& path, const std::string& what) {
  if (path.empty()) throw Error(what + ": empty output path");
  struct stat info;
  if (stat(path.c_str(), &info) == 0) {
    if (S_ISDIR(info.st_mode)) throw Error(what + " '" + path + "': is a directory, not a file");
    if (access(path.c_str(), W_OK) != 0) {
      throw Error(what + " '" + path + "': cannot write: " + std::strerror(errno));
    }
    return;
  }
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(what + " '" + path + "': cannot create: " + std::strerror(errno));
  close(fd);
  unlink(path.c_str());
}

VideoWriter::VideoWriter(const std::string& path, ImageSize size, const VideoOptions& options)
    : path_(path), size_(size), options_(options) {
  ValidateImageSize(size, "video '" + path + "' size");
  if (size.width % 2 != 0 || size.height % 2 != 0) {
    throw Error("video '" + path + "': size " + std::to_string(size.width) + "x" +
                std::to_string(size.height) + " must have even width and height (yuv420p)");
  }
  if (!(std::isfinite(options.fps) && options.fps > 0 && options.fps <= 240)) {
    throw Error("video '" + path + "': fps " + FormatNumber(options.fps) +
                " is out of range (0, 240]");
  }
  if (options.crf < 0 || options.crf > 51) {
    throw Error("video '" + path + "': crf " + std::to_string(options.crf) +
                " is out of range (0..51)");
  }
  bool known_preset = false;
  for (const char* preset : kPresets) known_preset = known_preset || options.preset == preset;
  if (!known_preset) {
    throw Error("video '" + path + "': unknown x264 preset '" + options.preset +
                "' (ultrafast, superfast, veryfast, faster, fast, medium, slow, ...)");
  }
  if (options_.queue_frames < 1) options_.queue_frames = 1;
  const std::string ffmpeg = RequireFfmpeg(options);
  CheckWritable(path, "video");

  // ffmpeg's stderr goes to a temporary file, read when it fails
  const char* tmp = std::getenv("TMPDIR");
  std::string log_template =
      std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/robot3d-ffmpeg-XXXXXX";
  std::vector<char> log_name(log_template.begin(), log_template.end());
  log_name.push_back('\0');
  const int log_fd = mkostemp(log_name.data(), O_CLOEXEC);
  if (log_fd < 0)
    throw Error("video: cannot create a temporary file: " + std::string(std::strerror(errno)));
  log_path_ = log_name.data();

  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    close(log_fd);
    unlink(log_path_.c_str());
    throw Error("video: cannot create a pipe: " + std::string(std::strerror(errno)));
  }
  const std::string video_size = std::to_string(size.width) + "x" + std::to_string(size.height);
  const std::string fps = FormatNumber(options.fps);
  const std::string crf = std::to_string(options.crf);
  std::vector<std::string> args = {
      ffmpeg,      "-hide_banner", "-loglevel", "error",       "-y",       "-f",
      "rawvideo",  "-pix_fmt",     "rgb24",     "-video_size", video_size, "-framerate",
      fps,         "-i",           "pipe:0",    "-an",         "-c:v",     "libx264",
      "-preset",   options.preset, "-crf",      crf,           "-pix_fmt", "yuv420p",
      "-movflags", "+faststart",   "-f",        "mp4",         path};
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  close(log_fd);
  if (spawned != 0) {
    close(fds[1]);
    unlink(log_path_.c_str());
    throw Error("video: cannot start '" + ffmpeg + "': " + std::strerror(spawned));
  }
  pid_ = pid;
  pipe_fd_ = fds[1];
  writer_ = std::thread([this] { WriterLoop(); });
}

VideoWriter::~VideoWriter() { Finish(false); }

void VideoWriter::Write(Image frame) {
  if (closed_) throw Error("video '" + path_ + "': write after close");
  if (frame.size() != size_) {
    throw Error("video '" + path_ + "': frame of " + std::to_string(frame.width()) + "x" +
                std::to_string(frame.height()) + " in a video of " + std::to_string(size_.width) +
                "x" + std::to_string(size_.height));
  }
  std::unique_lock lock(mutex_);
  changed_.wait(lock,
                [&] { return failed_ || static_cast<int>(queue_.size()) < options_.queue_frames; });
  if (failed_) {
    lock.unlock();
    throw Error("video '" + path_ + "': ffmpeg stopped (" + failure_ + "): " + FfmpegMessage());
  }
  queue_.push_back(std::move(frame));
  ++frames_queued_;
  changed_.notify_all();
}

void VideoWriter::WriterLoop() {
  // a write to a pipe ffmpeg has closed gives EPIPE here instead of killing the process
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
  for (;;) {
    Image frame;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return done_ || !queue_.empty(); });
      if (queue_.empty()) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    changed_.notify_all();
    const std::uint8_t* data = frame.data();
    std::size_t left = frame.byte_size();
    while (left > 0) {
      const ssize_t n = write(pipe_fd_, data, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int error = errno;
        const timespec zero{0, 0};
        sigtimedwait(&pipe_signal, nullptr, &zero);
        std::lock_guard lock(mutex_);
        failed_ = true;
        failure_ = std::strerror(error);
        queue_.clear();
        changed_.notify_all();
        return;
      }
      data += n;
      left -= static_cast<std::size_t>(n);
    }
  }
}

std::string VideoWriter::FfmpegMessage() const {
  std::ifstream log(log_path_);
  std::string line, last;
  while (std::getline(log, line)) {
    if (!line.empty()) last = line;
  }
  return last.empty() ? "no message" : last;
}

void VideoWriter::Close() { Finish(true); }

void VideoWriter::Finish(bool throw_errors) {
  if (closed_ || pid_ < 0) return;
  closed_ = true;
  {
    std::lock_guard lock(mutex_);
    done_ = true;
  }
  changed_.notify_all();
  if (writer_.joinable()) writer_.join();
  close(pipe_fd_);
  pipe_fd_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  const std::string message = FfmpegMessage();
  unlink(log_path_.c_str());
  if (!throw_errors) return;
  if (frames_queued_ < 2) {
    unlink(path_.c_str());
    throw Error("video '" + path_ + "': " + std::to_string(frames_queued_) +
                " frame(s) written; a video needs at least 2 (lengthen the run or raise the fps)");
  }
  if (failed_ || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("video '" + path_ + "': ffmpeg failed" +
                (WIFEXITED(status) ? " (exit " + std::to_string(WEXITSTATUS(status)) + ")"
                                   : std::string(" (killed by a signal)")) +
                ": " + message);
  }
}

}  // namespace robot3d::render
