#include "robot3d/render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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

// luma of one pixel; chroma of the sums of a 2x2 block's four pixels (weights / 4 in the shift)
inline std::uint8_t Luma(unsigned r, unsigned g, unsigned b) {
  return static_cast<std::uint8_t>((kYr * r + kYg * g + kYb * b + (16 << 16) + 32768) >> 16);
}
inline std::uint8_t ChromaU(int r, int g, int b) {
  return static_cast<std::uint8_t>((kUr * r + kUg * g + kUb * b + (128 << 18) + (1 << 17)) >> 18);
}
inline std::uint8_t ChromaV(int r, int g, int b) {
  return static_cast<std::uint8_t>((kVr * r + kVg * g + kVb * b + (128 << 18) + (1 << 17)) >> 18);
}

// the planes of a width x height YUV 4:2:0 buffer
struct Planes {
  std::uint8_t* y;
  std::uint8_t* u;
  std::uint8_t* v;
  Planes(std::uint8_t* yuv, int width, int height)
      : y(yuv),
        u(yuv + static_cast<std::size_t>(width) * height),
        v(u + static_cast<std::size_t>(width / 2) * (height / 2)) {}
};

// writes the 2x2 output block at (x, y) from its four RGB pixels p[0..3] (top left, top right,
// bottom left, bottom right)
inline void StoreBlock(const Planes& planes, int width, int x, int y, const unsigned (&p)[4][3]) {
  std::uint8_t* y0 = planes.y + static_cast<std::size_t>(y) * width + x;
  y0[0] = Luma(p[0][0], p[0][1], p[0][2]);
  y0[1] = Luma(p[1][0], p[1][1], p[1][2]);
  y0[width] = Luma(p[2][0], p[2][1], p[2][2]);
  y0[width + 1] = Luma(p[3][0], p[3][1], p[3][2]);
  const int r = static_cast<int>(p[0][0] + p[1][0] + p[2][0] + p[3][0]);
  const int g = static_cast<int>(p[0][1] + p[1][1] + p[2][1] + p[3][1]);
  const int b = static_cast<int>(p[0][2] + p[1][2] + p[2][2] + p[3][2]);
  const std::size_t c = static_cast<std::size_t>(y / 2) * (width / 2) + x / 2;
  planes.u[c] = ChromaU(r, g, b);
  planes.v[c] = ChromaV(r, g, b);
}

// converts width x height pixels of kBytes bytes each (RGB, then alpha if 4), rows packed
template <int kBytes>
void ConvertPixels(const std::uint8_t* pixels, int width, int height, const Planes& planes) {
  const std::size_t stride = static_cast<std::size_t>(width) * kBytes;
  unsigned p[4][3];
  for (int y = 0; y < height; y += 2) {
    const std::uint8_t* a = pixels + static_cast<std::size_t>(y) * stride;
    const std::uint8_t* b = a + stride;
    for (int x = 0; x < width; x += 2, a += 2 * kBytes, b += 2 * kBytes) {
      for (int c = 0; c < 3; ++c) {
        p[0][c] = a[c];
        p[1][c] = a[kBytes + c];
        p[2][c] = b[c];
        p[3][c] = b[kBytes + c];
      }
      StoreBlock(planes, width, x, y, p);
    }
  }
}

}  // namespace

void DownsampleToYuv420(const RgbaFrame& frame, std::uint8_t* yuv, Image& rgb,
                        std::vector<std::uint16_t>& rows) {
  const int width = frame.size.width, height = frame.size.height;
  const Planes planes(yuv, width, height);
  const std::size_t stride = static_cast<std::size_t>(frame.width) * 4;
  const std::uint8_t* source = frame.rgba.data();
  unsigned p[4][3];
  if (!IsExactAreaFactor({frame.width, frame.height}, frame.size)) {
    if (rgb.size() != frame.size) rgb = Image(width, height);
    AreaDownsampleRgba(source, frame.width, frame.height, rgb, rows);
    RgbToYuv420(rgb.data(), width, height, yuv);
  } else if (frame.width == width) {
    ConvertPixels<4>(source, width, height, planes);
  } else if (frame.width == 2 * width) {
    // each output pixel the rounded mean of a 2x2 source block (AreaDownsampleRgba's kernel)
    for (int y = 0; y < height; y += 2) {
      const std::uint8_t* r0 = source + static_cast<std::size_t>(2 * y) * stride;
      const std::uint8_t* r1 = r0 + stride;
      const std::uint8_t* r2 = r1 + stride;
      const std::uint8_t* r3 = r2 + stride;
      for (int x = 0; x < width; x += 2, r0 += 16, r1 += 16, r2 += 16, r3 += 16) {
        for (int c = 0; c < 3; ++c) {
          p[0][c] = AreaMean2x(r0, r1, c);
          p[1][c] = AreaMean2x(r0 + 8, r1 + 8, c);
          p[2][c] = AreaMean2x(r2, r3, c);
          p[3][c] = AreaMean2x(r2 + 8, r3 + 8, c);
        }
        StoreBlock(planes, width, x, y, p);
      }
    }
  } else {
    // 1.5x: every 3x3 source block gives one 2x2 output block (AreaDownsampleRgba's kernel)
    for (int y = 0; y < height; y += 2) {
      const std::uint8_t* r0 = source + static_cast<std::size_t>(3 * (y / 2)) * stride;
      const std::uint8_t* r1 = r0 + stride;
      const std::uint8_t* r2 = r1 + stride;
      for (int x = 0; x < width; x += 2, r0 += 12, r1 += 12, r2 += 12) {
        for (int c = 0; c < 3; ++c) {
          unsigned q[4];
          AreaMean15x(r0, r1, r2, c, q);
          for (int k = 0; k < 4; ++k) p[k][c] = q[k];
        }
        StoreBlock(planes, width, x, y, p);
      }
    }
  }
}

void RgbToYuv420(const std::uint8_t* rgb, int width, int height, std::uint8_t* yuv) {
  ConvertPixels<3>(rgb, width, height, Planes(yuv, width, height));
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
  QueuedFrame queued;
  {
    std::lock_guard lock(mutex_);
    if (!spare_rgb_.empty()) {
      queued.rgb = std::move(spare_rgb_.back());
      spare_rgb_.pop_back();
    }
  }
  queued.rgb.assign(frame.data(), frame.data() + frame.byte_size());
  Enqueue(std::move(queued));
}

void VideoWriter::Write(RgbaFrame&& frame, const Image& top) {
  if (closed_) throw Error("video '" + path_ + "': write after close");
  if (frame.size != size_ || frame.width < size_.width || frame.height < size_.height ||
      frame.rgba.size() != static_cast<std::size_t>(frame.width) * frame.height * 4) {
    throw Error("video '" + path_ + "': a drawing of " + std::to_string(frame.width) + "x" +
                std::to_string(frame.height) + " for " + std::to_string(frame.size.width) + "x" +
                std::to_string(frame.size.height) + " in a video of " +
                std::to_string(size_.width) + "x" + std::to_string(size_.height));
  }
  if (!top.empty() && (top.width() != size_.width || top.height() % 2 != 0 ||
                       top.height() > size_.height)) {
    throw Error("video '" + path_ + "': top rows of " + std::to_string(top.width()) + "x" +
                std::to_string(top.height()) + " (the video's width and an even height needed)");
  }
  QueuedFrame queued;
  queued.drawing = std::move(frame);
  if (!top.empty()) {
    {
      std::lock_guard lock(mutex_);
      if (!spare_tops_.empty()) {
        queued.top = std::move(spare_tops_.back());
        spare_tops_.pop_back();
      }
    }
    if (queued.top.size() != top.size()) queued.top = Image(top.width(), top.height());
    std::copy(top.data(), top.data() + top.byte_size(), queued.top.data());
  }
  Enqueue(std::move(queued));
}

RgbaFrame VideoWriter::SpareDrawing() {
  std::lock_guard lock(mutex_);
  if (spare_drawings_.empty()) return {};
  RgbaFrame drawing = std::move(spare_drawings_.back());
  spare_drawings_.pop_back();
  return drawing;
}

void VideoWriter::Enqueue(QueuedFrame&& frame) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock,
                [&] { return failed_ || static_cast<int>(queue_.size()) < options_.queue_frames; });
  if (failed_) {
    lock.unlock();
    throw Error("cannot write " + path_ + ": ffmpeg stopped (" + failure_ +
                "): " + FfmpegMessage());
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
  std::vector<std::uint8_t> yuv(static_cast<std::size_t>(size_.width) * size_.height * 3 / 2);
  std::vector<std::uint8_t> top_yuv;
  Image scratch_rgb;
  std::vector<std::uint16_t> scratch_rows;
  for (;;) {
    QueuedFrame frame;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return done_ || !queue_.empty(); });
      if (queue_.empty()) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    if (!frame.rgb.empty()) {
      RgbToYuv420(frame.rgb.data(), size_.width, size_.height, yuv.data());
    } else {
      DownsampleToYuv420(frame.drawing, yuv.data(), scratch_rgb, scratch_rows);
      if (!frame.top.empty()) {
        // the top rows' planes replace the frame's: Y rows 0..h, Cb and Cr rows 0..h/2
        const int w = size_.width, h = frame.top.height();
        top_yuv.resize(static_cast<std::size_t>(w) * h * 3 / 2);
        RgbToYuv420(frame.top.data(), w, h, top_yuv.data());
        const std::size_t luma = static_cast<std::size_t>(w) * h;
        const std::size_t chroma = static_cast<std::size_t>(w / 2) * (h / 2);
        const std::size_t frame_luma = static_cast<std::size_t>(w) * size_.height;
        const std::size_t frame_chroma = static_cast<std::size_t>(w / 2) * (size_.height / 2);
        std::copy_n(top_yuv.data(), luma, yuv.data());
        std::copy_n(top_yuv.data() + luma, chroma, yuv.data() + frame_luma);
        std::copy_n(top_yuv.data() + luma + chroma, chroma,
                    yuv.data() + frame_luma + frame_chroma);
      }
    }
    {
      std::lock_guard lock(mutex_);
      if (!frame.rgb.empty()) spare_rgb_.push_back(std::move(frame.rgb));
      if (!frame.drawing.rgba.empty()) spare_drawings_.push_back(std::move(frame.drawing));
      if (!frame.top.empty()) spare_tops_.push_back(std::move(frame.top));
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
