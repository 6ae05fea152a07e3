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

// BT.709 luma and chroma weights scaled to limited range (219 and 224 steps), 16-bit fixed point
constexpr double kKr = 0.2126, kKb = 0.0722, kKg = 1 - kKr - kKb;
constexpr int Fixed(double v) { return static_cast<int>(v * 65536.0 + (v < 0 ? -0.5 : 0.5)); }
constexpr int kYr = Fixed(219.0 / 255 * kKr), kYg = Fixed(219.0 / 255 * kKg),
              kYb = Fixed(219.0 / 255 * kKb);
constexpr int kUr = Fixed(-224.0 / 255 * 0.5 * kKr / (1 - kKb)),
              kUg = Fixed(-224.0 / 255 * 0.5 * kKg / (1 - kKb)), kUb = Fixed(224.0 / 255 * 0.5);
constexpr int kVr = Fixed(224.0 / 255 * 0.5), kVg = Fixed(-224.0 / 255 * 0.5 * kKg / (1 - kKr)),
              kVb = Fixed(-224.0 / 255 * 0.5 * kKb / (1 - kKr));

}  // namespace

void RgbToYuv420(const std::uint8_t* rgb, int width, int height, std::uint8_t* yuv) {
  std::uint8_t* y_plane = yuv;
  std::uint8_t* u_plane = yuv + static_cast<std::size_t>(width) * height;
  std::uint8_t* v_plane = u_plane + static_cast<std::size_t>(width / 2) * (height / 2);
  const std::size_t stride = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; y += 2) {
    const std::uint8_t* row0 = rgb + static_cast<std::size_t>(y) * stride;
    const std::uint8_t* row1 = row0 + stride;
    std::uint8_t* y0 = y_plane + static_cast<std::size_t>(y) * width;
    std::uint8_t* y1 = y0 + width;
    std::uint8_t* u = u_plane + static_cast<std::size_t>(y / 2) * (width / 2);
    std::uint8_t* v = v_plane + static_cast<std::size_t>(y / 2) * (width / 2);
    for (int x = 0; x < width; x += 2) {
      const std::uint8_t* a = row0 + 3 * x;
      const std::uint8_t* b = row1 + 3 * x;
      // luma per pixel: 16 + weights . rgb, rounded
      y0[x] = static_cast<std::uint8_t>(
          (kYr * a[0] + kYg * a[1] + kYb * a[2] + (16 << 16) + 32768) >> 16);
      y0[x + 1] = static_cast<std::uint8_t>(
          (kYr * a[3] + kYg * a[4] + kYb * a[5] + (16 << 16) + 32768) >> 16);
      y1[x] = static_cast<std::uint8_t>(
          (kYr * b[0] + kYg * b[1] + kYb * b[2] + (16 << 16) + 32768) >> 16);
      y1[x + 1] = static_cast<std::uint8_t>(
          (kYr * b[3] + kYg * b[4] + kYb * b[5] + (16 << 16) + 32768) >> 16);
      // chroma of the 2x2 block's mean colour (sums of four, weights divided by 4 in the shift)
      const int r = a[0] + a[3] + b[0] + b[3];
      const int g = a[1] + a[4] + b[1] + b[4];
      const int bl = a[2] + a[5] + b[2] + b[5];
      u[x / 2] =
          static_cast<std::uint8_t>((kUr * r + kUg * g + kUb * bl + (128 << 18) + (1 << 17)) >> 18);
      v[x / 2] =
          static_cast<std::uint8_t>((kVr * r + kVg * g + kVb * bl + (128 << 18) + (1 << 17)) >> 18);
    }
  }
}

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
  // input: raw yuv420p frames on stdin; output: H.264 in MP4, tagged BT.709 limited range
  std::vector<std::string> args = {ffmpeg, "-hide_banner", "-loglevel", "error", "-y"};
  for (const char* a : {"-f", "rawvideo", "-pix_fmt", "yuv420p", "-video_size"}) args.push_back(a);
  args.insert(args.end(), {video_size, "-framerate", fps, "-i", "pipe:0", "-an"});
  args.insert(args.end(), {"-c:v", "libx264", "-preset", options.preset, "-crf", crf});
  for (const char* a :
       {"-pix_fmt", "yuv420p", "-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc",
        "bt709", "-color_range", "tv", "-movflags", "+faststart", "-f", "mp4"}) {
    args.push_back(a);
  }
  args.push_back(path);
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

void VideoWriter::Write(const Image& frame) {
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
    throw Error("cannot write " + path_ + ": ffmpeg stopped (" + failure_ +
                "): " + FfmpegMessage());
  }
  std::vector<std::uint8_t> buffer;
  if (!spare_.empty()) {
    buffer = std::move(spare_.back());
    spare_.pop_back();
  }
  buffer.assign(frame.data(), frame.data() + frame.byte_size());
  queue_.push_back(std::move(buffer));
  ++frames_queued_;
  changed_.notify_all();
}

void VideoWriter::WriterLoop() {
  // a write to a pipe ffmpeg has closed gives EPIPE here instead of killing the process
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
  std::vector<std::uint8_t> yuv(static_cast<std::size_t>(size_.width) * size_.height * 3 / 2);
  for (;;) {
    std::vector<std::uint8_t> frame;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return done_ || !queue_.empty(); });
      if (queue_.empty()) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    RgbToYuv420(frame.data(), size_.width, size_.height, yuv.data());
    {
      std::lock_guard lock(mutex_);
      spare_.push_back(std::move(frame));
    }
    changed_.notify_all();
    const std::uint8_t* data = yuv.data();
    std::size_t left = yuv.size();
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
    throw Error("cannot write " + path_ + ": ffmpeg failed" +
                (WIFEXITED(status) ? " (exit " + std::to_string(WEXITSTATUS(status)) + ")"
                                   : std::string(" (killed by a signal)")) +
                ": " + message);
  }
}

}  // namespace robot3d::render
