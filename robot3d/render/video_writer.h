#pragma once
// H.264 video through an ffmpeg child process. A writer thread converts each
// RGB frame to YUV 4:2:0 (BT.709, limited range) and pipes it to ffmpeg's
// stdin, so the next frame renders while this one is converted and encoded;
// ffmpeg writes an MP4 (H.264, yuv420p, tagged BT.709: plays everywhere).

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "robot3d/render/image.h"

namespace robot3d::render {

/// Encoder settings of a video.
struct VideoOptions {
  double fps = 30;                  ///< frames per second of the video, (0, 240]
  std::string preset = "veryfast";  ///< x264 preset (ultrafast ... veryslow)
  int crf = 20;                     ///< x264 constant rate factor, 0 (lossless) .. 51
  std::string ffmpeg = "ffmpeg";    ///< the ffmpeg executable: a name looked up on PATH, or a path
  int queue_frames = 3;             ///< frames buffered between the renderer and ffmpeg
};

/// The full path of an executable: `name` itself when it contains a '/', else the first
/// executable regular file `name` on PATH; empty when there is none.
std::string FindExecutable(const std::string& name);

/// The full path of the ffmpeg in `options`; throws robot3d::Error with a one-line message
/// (install the Debian package 'ffmpeg') when it cannot be found. Call it before simulating.
std::string RequireFfmpeg(const VideoOptions& options);

/// Converts an RGB8 image with even width and height to planar YUV 4:2:0 (BT.709 limited
/// range: Y 16..235, Cb/Cr 16..240; chroma from the mean of each 2x2 block) into `yuv`
/// (width * height * 3 / 2 bytes: the Y plane, then Cb, then Cr).
void RgbToYuv420(const std::uint8_t* rgb, int width, int height, std::uint8_t* yuv);

/// Averages `frame` down to frame.size (even sides) and converts it to YUV 4:2:0 as
/// RgbToYuv420 does: the same bytes as AreaDownsampleRgba followed by RgbToYuv420, in one pass
/// when IsExactAreaFactor (1x, 1.5x, 2x), else through both using `rgb` and `rows` as scratch.
void DownsampleToYuv420(const RgbaFrame& frame, std::uint8_t* yuv, Image& rgb,
                        std::vector<std::uint16_t>& rows);

/// Throws robot3d::Error when a file cannot be created at `path` (missing directory, no
/// permission); `what` names the output ("--video"). Leaves no file behind.
void CheckWritable(const std::string& path, const std::string& what);

/// Writes frames of one size to an H.264 MP4 through ffmpeg.
class VideoWriter {
 public:
  /// Starts ffmpeg writing `path`; throws robot3d::Error for a missing ffmpeg, an unwritable
  /// path, odd or out-of-range sizes (yuv420p needs even sides) or a bad fps/preset/crf.
  VideoWriter(const std::string& path, ImageSize size, const VideoOptions& options = {});
  /// Closes ffmpeg if Close() was not called (keeps what was written; never throws).
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Queues a copy of one frame (must have the video's size); blocks while the queue is full.
  /// Throws robot3d::Error when ffmpeg has failed, with its last message.
  void Write(const Image& frame);

  /// Queues a frame as the renderer drew it (frame.size must be the video's), averaged down
  /// and converted in the writer thread, so the next frame is drawn meanwhile; `top` (the
  /// video's width, an even height, or empty) replaces the frame's top rows: an overlay drawn
  /// on them. Blocks while the queue is full; throws as Write(const Image&).
  void Write(RgbaFrame&& frame, const Image& top);

  /// A drawing for the next Write(RgbaFrame&&): one the writer thread has finished with
  /// (its memory kept), or an empty one.
  RgbaFrame SpareDrawing();

  /// Sends the last frames, closes the pipe and waits for ffmpeg. Throws robot3d::Error when
  /// ffmpeg failed or fewer than 2 frames were written (the file is then removed).
  void Close();

  std::int64_t frames_written() const { return frames_queued_; }
  const std::string& path() const { return path_; }

 private:
  void WriterLoop();
  void Finish(bool throw_errors);
  std::string FfmpegMessage() const;

  std::string path_;
  ImageSize size_;
  VideoOptions options_;
  int pipe_fd_ = -1;
  int pid_ = -1;
  std::string log_path_;  // ffmpeg's stderr
  std::int64_t frames_queued_ = 0;
  bool closed_ = false;

  // a frame waiting for the writer: RGB bytes of the video's size, or else a drawing and the
  // rows that replace its top
  struct QueuedFrame {
    std::vector<std::uint8_t> rgb;
    RgbaFrame drawing;
    Image top;
  };
  void Enqueue(QueuedFrame&& frame);

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<QueuedFrame> queue_;
  std::vector<std::vector<std::uint8_t>> spare_rgb_;  // buffers to reuse
  std::vector<RgbaFrame> spare_drawings_;
  std::vector<Image> spare_tops_;
  bool done_ = false;
  bool failed_ = false;
  std::string failure_;
  std::thread writer_;
};

}  // namespace robot3d::render
