#include "robot3d/render/video_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "robot3d/common/error.h"
#include "robot3d/render/recorder.h"
#include "tests/common/error_of.h"
#include "tests/common/scratch_dir.h"

namespace robot3d::render {
namespace {

using ::testing::HasSubstr;

const auto ErrorOf = &test_support::ErrorOf<Error>;

// ffprobe's view of the first video stream and the container: key -> value
std::map<std::string, std::string> Probe(const std::string& path) {
  const std::string command =
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,pix_fmt,width,height,r_frame_rate,nb_read_frames:format=duration "
      "-of default=noprint_wrappers=1 '" +
      path + "' 2>&1";
  std::map<std::string, std::string> values;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return values;
  char line[512];
  while (std::fgets(line, sizeof(line), pipe) != nullptr) {
    std::string text(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    const auto eq = text.find('=');
    if (eq != std::string::npos) values[text.substr(0, eq)] = text.substr(eq + 1);
  }
  pclose(pipe);
  return values;
}

// a frame whose colour changes with k, so that the encoder has something to encode
Image Frame(ImageSize size, int k) {
  Image image(size.width, size.height, {static_cast<std::uint8_t>(10 * k), 80, 160});
  for (int y = 0; y < size.height; ++y) image.set((k * 3) % size.width, y, {255, 255, 255});
  return image;
}

TEST(VideoWriterTest, WritesH264Yuv420pWithTheFrameCountFpsAndSize) {
  const test_support::ScratchDir scratch("robot3d-video-test-probe");
  const std::filesystem::path dir = scratch.path();
  const std::string path = (dir / "out.mp4").string();
  const ImageSize size{160, 96};
  {
    VideoWriter video(path, size, {.fps = 25});
    for (int k = 0; k < 50; ++k) video.Write(Frame(size, k));
    video.Close();
    EXPECT_EQ(video.frames_written(), 50);
  }
  const auto probe = Probe(path);
  EXPECT_EQ(probe.at("codec_name"), "h264");
  EXPECT_EQ(probe.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(probe.at("width"), "160");
  EXPECT_EQ(probe.at("height"), "96");
  EXPECT_EQ(probe.at("r_frame_rate"), "25/1");
  EXPECT_EQ(probe.at("nb_read_frames"), "50");
  EXPECT_NEAR(std::stod(probe.at("duration")), 2.0, 0.05);
}

TEST(VideoWriterTest, YuvConversionFollowsBt709LimitedRange) {
  // Rec. ITU-R BT.709: Y' = Kr R + Kg G + Kb B, Cb = (B - Y') / 1.8556, Cr = (R - Y') / 1.5748;
  // 8-bit limited range: Y 16 + 219 Y', C 128 + 224 C
  Image image(4, 2);
  const Rgb8 colours[4] = {{255, 0, 0}, {0, 255, 0}, {20, 40, 250}, {255, 255, 255}};
  for (int block = 0; block < 2; ++block) {
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 2; ++x) image.set(2 * block + x, y, colours[block + 2 * (x ^ y)]);
    }
  }
  std::vector<std::uint8_t> yuv(4 * 2 * 3 / 2);
  RgbToYuv420(image.data(), 4, 2, yuv.data());
  auto luma = [](Rgb8 c) { return 0.2126 * c.r / 255 + 0.7152 * c.g / 255 + 0.0722 * c.b / 255; };
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 4; ++x) {
      EXPECT_NEAR(yuv[y * 4 + x], 16 + 219 * luma(image.at(x, y)), 0.51) << x << "," << y;
    }
  }
  for (int block = 0; block < 2; ++block) {
    double r = 0, g = 0, b = 0;
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 2; ++x) {
        const Rgb8 c = image.at(2 * block + x, y);
        r += c.r / 255.0 / 4;
        g += c.g / 255.0 / 4;
        b += c.b / 255.0 / 4;
      }
    }
    const double l = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    EXPECT_NEAR(yuv[8 + block], 128 + 224 * (b - l) / 1.8556, 0.51) << "Cb of block " << block;
    EXPECT_NEAR(yuv[10 + block], 128 + 224 * (r - l) / 1.5748, 0.51) << "Cr of block " << block;
  }
  // white is Y 235, Cb = Cr = 128; black Y 16
  Image white(2, 2, {255, 255, 255});
  RgbToYuv420(white.data(), 2, 2, yuv.data());
  EXPECT_EQ(yuv[0], 235);
  EXPECT_EQ(yuv[4], 128);
  EXPECT_EQ(yuv[5], 128);
}

TEST(VideoWriterTest, DownsampleToYuv420IsAreaDownsampleThenRgbToYuv420) {
  const ImageSize size{64, 48};
  std::uint32_t state = 12345;  // a fixed pseudo-random drawing
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<std::uint8_t>(state >> 24);
  };
  // 1x, 1.5x and 2x take the one-pass kernels; 1.25x goes through both functions
  for (const ImageSize drawing :
       {ImageSize{64, 48}, ImageSize{96, 72}, ImageSize{128, 96}, ImageSize{80, 60}}) {
    RgbaFrame frame;
    frame.width = drawing.width;
    frame.height = drawing.height;
    frame.size = size;
    frame.rgba.resize(static_cast<std::size_t>(drawing.width) * drawing.height * 4);
    for (std::uint8_t& byte : frame.rgba) byte = next();
    Image rgb(size.width, size.height);
    std::vector<std::uint16_t> rows;
    AreaDownsampleRgba(frame.rgba.data(), drawing.width, drawing.height, rgb, rows);
    std::vector<std::uint8_t> want(static_cast<std::size_t>(size.width) * size.height * 3 / 2);
    RgbToYuv420(rgb.data(), size.width, size.height, want.data());
    std::vector<std::uint8_t> got(want.size());
    Image scratch;
    DownsampleToYuv420(frame, got.data(), scratch, rows);
    EXPECT_EQ(got, want) << drawing.width << "x" << drawing.height;
    EXPECT_EQ(IsExactAreaFactor(drawing, size), drawing.width != 80);
  }
  EXPECT_FALSE(IsExactAreaFactor({96, 96}, {64, 48}));  // 1.5x across, 2x down
  EXPECT_FALSE(IsExactAreaFactor({64, 96}, {64, 48}));  // 1x across, 2x down
}

TEST(VideoWriterTest, DrawingsWithTopRowsAreCheckedAgainstTheVideo) {
  const test_support::ScratchDir scratch("robot3d-video-test-drawings");
  const std::filesystem::path dir = scratch.path();
  VideoWriter video((dir / "v.mp4").string(), {64, 48});
  RgbaFrame frame;
  frame.width = 96;
  frame.height = 72;
  frame.size = {64, 48};
  frame.rgba.assign(96 * 72 * 4, 100);
  EXPECT_THAT(ErrorOf([&] {
                RgbaFrame wrong = frame;
                wrong.size = {32, 24};
                video.Write(std::move(wrong), Image());
              }),
              HasSubstr("a drawing of 96x72 for 32x24 in a video of 64x48"));
  EXPECT_THAT(ErrorOf([&] {
                RgbaFrame copy = frame;
                video.Write(std::move(copy), Image(64, 5));
              }),
              HasSubstr("top rows of 64x5"));
  video.Write(std::move(frame), Image(64, 8));
  RgbaFrame again;
  again.width = 64;
  again.height = 48;
  again.size = {64, 48};
  again.rgba.assign(64 * 48 * 4, 50);
  video.Write(std::move(again), Image());
  video.Close();
  // the writer thread keeps the drawings it has finished with, for the next frames
  EXPECT_EQ(video.SpareDrawing().rgba.size(), 64u * 48 * 4);
  EXPECT_EQ(video.SpareDrawing().rgba.size(), 96u * 72 * 4);
  EXPECT_TRUE(video.SpareDrawing().rgba.empty());
  EXPECT_EQ(Probe((dir / "v.mp4").string()).at("nb_read_frames"), "2");
}

TEST(VideoWriterTest, DecodedColoursMatchTheFramesWritten) {
  // ffmpeg decodes the file (tagged BT.709) back to RGB: flat colours come back within a few
  // levels; a BT.601/709 mix-up would shift saturated red or green by 20 or more
  const test_support::ScratchDir scratch("robot3d-video-test-colours");
  const std::filesystem::path dir = scratch.path();
  const std::string path = (dir / "colours.mp4").string();
  const Rgb8 colours[4] = {{220, 30, 30}, {30, 200, 40}, {40, 60, 210}, {128, 128, 128}};
  {
    VideoWriter video(path, {64, 64}, {.fps = 10, .crf = 10});
    for (const Rgb8& c : colours) {
      video.Write(Image(64, 64, c));
      video.Write(Image(64, 64, c));
    }
    video.Close();
  }
  const std::string command = "ffmpeg -v error -i '" + path + "' -f rawvideo -pix_fmt rgb24 -";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::vector<std::uint8_t> frame(64 * 64 * 3);
  int k = 0;
  while (std::fread(frame.data(), 1, frame.size(), pipe) == frame.size()) {
    const Rgb8& want = colours[k / 2];
    const std::uint8_t* centre = &frame[(32 * 64 + 32) * 3];
    EXPECT_NEAR(centre[0], want.r, 4) << "frame " << k;
    EXPECT_NEAR(centre[1], want.g, 4) << "frame " << k;
    EXPECT_NEAR(centre[2], want.b, 4) << "frame " << k;
    ++k;
  }
  pclose(pipe);
  EXPECT_EQ(k, 8);
}

TEST(VideoWriterTest, EmptyAndOneFrameVideosAreErrorsAndLeaveNoFile) {
  const test_support::ScratchDir scratch("robot3d-video-test-short");
  const std::filesystem::path dir = scratch.path();
  for (int frames : {0, 1}) {
    const std::string path = (dir / ("v" + std::to_string(frames) + ".mp4")).string();
    VideoWriter video(path, {64, 64});
    for (int k = 0; k < frames; ++k) video.Write(Frame({64, 64}, k));
    const std::string message = ErrorOf([&] { video.Close(); });
    EXPECT_THAT(message, HasSubstr("a video needs at least 2")) << frames;
    EXPECT_FALSE(std::filesystem::exists(path));
  }
}

TEST(VideoWriterTest, BadSettingsAreOneLineErrors) {
  const test_support::ScratchDir scratch("robot3d-video-test-bad");
  const std::filesystem::path dir = scratch.path();
  const std::string path = (dir / "v.mp4").string();
  std::vector<std::pair<std::function<void()>, std::string>> cases = {
      {[&] {
         VideoWriter(path, {0, 0});
       },
       "out of range"},
      {[&] {
         VideoWriter(path, {100000, 6});
       },
       "out of range"},
      {[&] {
         VideoWriter(path, {65, 64});
       },
       "even width and height"},
      {[&] {
         VideoWriter(path, {64, 64}, {.fps = 0});
       },
       "fps 0 is out of range"},
      {[&] {
         VideoWriter(path, {64, 64}, {.preset = "quick"});
       },
       "unknown x264 preset"},
      {[&] {
         VideoWriter(path, {64, 64}, {.crf = 60});
       },
       "crf 60"},
      {[&] {
         VideoWriter("/nonexistent-dir/v.mp4", {64, 64});
       },
       "cannot create"},
      {[&] {
         VideoWriter(dir.string(), {64, 64});
       },
       "is a directory"},
      {[&] {
         VideoWriter(path, {64, 64}, {.ffmpeg = "/nonexistent/ffmpeg"});
       },
       "install the Debian package 'ffmpeg'"},
      {[&] {
         VideoWriter(path, {64, 64}, {.ffmpeg = "no-such-ffmpeg-here"});
       },
       "not found on PATH"},
  };
  for (const auto& [make, expected] : cases) {
    const std::string message = ErrorOf(make);
    EXPECT_THAT(message, HasSubstr(expected));
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  VideoWriter video(path, {64, 64});
  EXPECT_THAT(ErrorOf([&] { video.Write(Image(32, 32)); }), HasSubstr("frame of 32x32"));
}

TEST(VideoWriterTest, FfmpegFailingIsReportedNotACrash) {
  // a "ffmpeg" that exits at once with a message: the pipe breaks, the writer reports it
  const test_support::ScratchDir scratch("robot3d-video-test-failing");
  const std::filesystem::path dir = scratch.path();
  const std::string fake = (dir / "ffmpeg").string();
  {
    FILE* f = std::fopen(fake.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("#!/bin/sh\necho 'Unknown encoder libx264' >&2\nexit 1\n", f);
    std::fclose(f);
  }
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  const std::string message = ErrorOf([&] {
    VideoWriter video((dir / "v.mp4").string(), {320, 240}, {.ffmpeg = fake});
    for (int k = 0; k < 200; ++k) video.Write(Frame({320, 240}, k));
    video.Close();
  });
  EXPECT_THAT(message, HasSubstr("cannot write " + (dir / "v.mp4").string() + ": ffmpeg"));
  EXPECT_THAT(message, HasSubstr("Unknown encoder libx264"));
}

TEST(VideoWriterTest, FindsExecutablesOnPath) {
  EXPECT_FALSE(FindExecutable("sh").empty());
  EXPECT_EQ(FindExecutable("/bin/sh"), "/bin/sh");
  EXPECT_EQ(FindExecutable("surely-not-an-executable-name"), "");
  EXPECT_EQ(FindExecutable("/etc/passwd"), "");  // not executable
  const char* saved = std::getenv("PATH");
  const std::string path = saved != nullptr ? saved : "";
  setenv("PATH", "/nonexistent", 1);
  EXPECT_THAT(ErrorOf([] { RequireFfmpeg({}); }), HasSubstr("ffmpeg ('ffmpeg') not found"));
  setenv("PATH", path.c_str(), 1);
  EXPECT_FALSE(RequireFfmpeg({}).empty());
}

// a box rolling along x: the scene of a state at time t
Scene MovingScene(double t) {
  Scene scene;
  scene.drawables.push_back(
      Drawable::Box({0.05, 0.05, 0.05}, {0.1 * t, 0, 0.05}).WithModule(0, ModuleType::kBackbone));
  return scene;
}

void RunRecording(Recorder& recorder, double dt) {
  for (std::int64_t step = 0;; ++step) {
    if (recorder.WantsStep(step)) {
      const double t = step * dt;
      recorder.Record(step, MovingScene(t), {0.1 * t, 0, 0.05});
    }
    if (step == recorder.total_steps()) break;
  }
}

TEST(RecorderTest, RecordsVideoFramesSnapshotsAndFilmstrip) {
  const test_support::ScratchDir scratch("robot3d-video-test-recorder");
  const std::filesystem::path dir = scratch.path();
  RecordingOptions options;
  options.video = (dir / "run.mp4").string();
  options.frames_dir = (dir / "frames").string();
  options.snapshot_times = {0, 0.5, 1.0};
  options.snapshot_dir = (dir / "snapshots").string();
  options.filmstrip = (dir / "strip.png").string();
  options.filmstrip_every = 0.25;
  options.fps = 20;
  options.size = {128, 96};
  options.render.supersample = 1;
  options.progress = false;
  const double dt = 0.005;
  Recorder recorder(options, dt, 1.0);
  RunRecording(recorder, dt);
  const RecordingSummary summary = recorder.Finish();
  EXPECT_EQ(summary.video_frames, 20);
  EXPECT_EQ(summary.sequence_frames, 20);
  EXPECT_EQ(summary.filmstrip_frames, 5);  // 0, 0.25, 0.5, 0.75, 1.0
  ASSERT_EQ(summary.snapshots.size(), 3u);
  const auto probe = Probe(options.video);
  EXPECT_EQ(probe.at("nb_read_frames"), "20");
  EXPECT_EQ(probe.at("r_frame_rate"), "20/1");
  EXPECT_NEAR(std::stod(probe.at("duration")), 1.0, 0.05);
  EXPECT_TRUE(std::filesystem::exists(dir / "frames" / "frame_000000.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "frames" / "frame_000019.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frames" / "frame_000020.png"));
  EXPECT_EQ(ReadPng((dir / "frames" / "frame_000007.png").string()).size(), options.size);
  EXPECT_EQ(summary.snapshots[1], (dir / "snapshots" / "snapshot_0.500s.png").string());
  EXPECT_EQ(ReadPng(summary.snapshots[2]).size(), options.size);
  // filmstrip: 5 frames of 128x96 (the default tile is at most 320 wide) with 4-pixel gaps
  const Image strip = ReadPng(options.filmstrip);
  EXPECT_EQ(strip.width(), 5 * 128 + 6 * 4);
  EXPECT_EQ(strip.height(), 96 + 2 * 4);
}

// the decoded YUV 4:2:0 frames of a video, concatenated
std::vector<std::uint8_t> DecodedYuv(const std::string& path) {
  const std::string command = "ffmpeg -v error -i '" + path + "' -f rawvideo -pix_fmt yuv420p -";
  std::vector<std::uint8_t> bytes;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return bytes;
  std::uint8_t buffer[65536];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;) {
    bytes.insert(bytes.end(), buffer, buffer + n);
  }
  pclose(pipe);
  return bytes;
}

TEST(RecorderTest, AVideoAveragedInTheWriterThreadIsTheVideoAveragedBeforeIt) {
  // a video alone hands drawings to the writer thread; with a frame sequence beside it, each
  // frame is averaged down (and the overlay drawn) before it is written: the same video
  const test_support::ScratchDir scratch("robot3d-video-test-drawing-path");
  const std::filesystem::path dir = scratch.path();
  for (const double supersample : {1.5, 2.0, 1.25}) {
    std::vector<std::uint8_t> decoded[2];
    for (int with_frames = 0; with_frames < 2; ++with_frames) {
      RecordingOptions options;
      options.video = (dir / ("v" + std::to_string(with_frames) + ".mp4")).string();
      if (with_frames == 1) options.frames_dir = (dir / "frames").string();
      options.fps = 20;
      options.size = {128, 96};
      options.video_supersample = supersample;
      options.progress = false;
      Recorder recorder(options, 0.005, 0.5);
      RunRecording(recorder, 0.005);
      EXPECT_EQ(recorder.Finish().video_frames, 10);
      decoded[with_frames] = DecodedYuv(options.video);
    }
    EXPECT_EQ(decoded[0].size(), 10u * 128 * 96 * 3 / 2) << supersample;
    EXPECT_TRUE(decoded[0] == decoded[1]) << "supersampling " << supersample;
  }
}

TEST(RecorderTest, ChecksEverythingBeforeTheSimulationStarts) {
  const test_support::ScratchDir scratch("robot3d-video-test-recorder-errors");
  const std::filesystem::path dir = scratch.path();
  auto error_of = [&](const std::function<void(RecordingOptions&)>& edit, double duration = 1) {
    RecordingOptions options;
    options.progress = false;
    options.size = {64, 48};
    edit(options);
    return ErrorOf([&] { Recorder recorder(options, 0.005, duration); });
  };
  const std::string video = (dir / "v.mp4").string();
  EXPECT_THAT(error_of([&](auto& o) { o.video = video; }, 0.03), HasSubstr("gives 1 frame"));
  EXPECT_THAT(error_of([&](auto& o) { o.video = "/nonexistent-dir/v.mp4"; }),
              HasSubstr("cannot create"));
  EXPECT_THAT(error_of([&](auto& o) {
                o.video = video;
                o.video_options.ffmpeg = "/nonexistent/ffmpeg";
              }),
              HasSubstr("install the Debian package 'ffmpeg'"));
  EXPECT_THAT(error_of([&](auto& o) {
                o.video = video;
                o.size = {0, 0};
              }),
              HasSubstr("out of range"));
  EXPECT_THAT(error_of([&](auto& o) { o.snapshot_times = {2.0}; }), HasSubstr("outside the run"));
  EXPECT_THAT(error_of([&](auto& o) { o.frames_dir = "/proc/robot3d-frames"; }),
              HasSubstr("--frames"));
  EXPECT_THAT(error_of([&](auto& o) {
                o.filmstrip = (dir / "s.png").string();
                o.filmstrip_every = 0;
              }),
              HasSubstr("must be > 0"));
  EXPECT_THAT(error_of([&](auto& o) {
                o.filmstrip = (dir / "s.png").string();
                o.filmstrip_every = 0.001;
              }),
              HasSubstr("at most 200"));
  EXPECT_FALSE(std::filesystem::exists(video));
  // nothing requested: nothing to do
  RecordingOptions none;
  Recorder idle(none, 0.005, 1);
  EXPECT_FALSE(idle.active());
  EXPECT_FALSE(idle.WantsStep(0));
}

TEST(RecorderTest, ARunThatStoppedEarlyKeepsWhatWasRecorded) {
  const test_support::ScratchDir scratch("robot3d-video-test-recorder-early");
  const std::filesystem::path dir = scratch.path();
  RecordingOptions options;
  options.video = (dir / "run.mp4").string();
  options.filmstrip = (dir / "strip.png").string();
  options.size = {64, 48};
  options.progress = false;
  options.video_supersample = 1;
  {
    // stopped after step 3 (diverged): one video frame, one filmstrip frame
    Recorder recorder(options, 0.005, 1.0);
    for (std::int64_t step = 0; step <= 3; ++step) {
      if (recorder.WantsStep(step)) recorder.Record(step, MovingScene(0), Eigen::Vector3d::Zero());
    }
    const RecordingSummary summary = recorder.Finish(false);
    EXPECT_EQ(summary.video_frames, 0);
    ASSERT_EQ(summary.notes.size(), 1u);
    EXPECT_THAT(summary.notes[0], HasSubstr("not written, the run stopped after 1 frame"));
    EXPECT_FALSE(std::filesystem::exists(options.video));
    EXPECT_EQ(summary.filmstrip_frames, 1);
    EXPECT_TRUE(std::filesystem::exists(options.filmstrip));
  }
  {
    // the same as a complete run is an error
    Recorder recorder(options, 0.005, 1.0);
    recorder.Record(0, MovingScene(0), Eigen::Vector3d::Zero());
    EXPECT_THAT(ErrorOf([&] { recorder.Finish(); }), HasSubstr("a video needs at least 2"));
  }
  {
    // stopped after 10 frames: the partial video is kept
    Recorder recorder(options, 0.005, 1.0);
    for (std::int64_t step = 0; step <= 60; ++step) {
      if (recorder.WantsStep(step)) recorder.Record(step, MovingScene(0), Eigen::Vector3d::Zero());
    }
    EXPECT_EQ(recorder.Finish(false).video_frames, 10);  // frames at steps 0, 7, 13, ..., 60
    EXPECT_EQ(Probe(options.video).at("nb_read_frames"), "10");
  }
}

TEST(RecorderTest, ParsesTimeLists) {
  EXPECT_EQ(ParseTimeList("0,2.5,10"), (std::vector<double>{0, 2.5, 10}));
  EXPECT_EQ(ParseTimeList("3"), (std::vector<double>{3}));
  for (const char* bad : {"", "1,,2", "a", "1;2", "-1", "nan", "2s"}) {
    EXPECT_THAT(ErrorOf([&] { ParseTimeList(bad); }), HasSubstr("time list")) << bad;
  }
}

}  // namespace
}  // namespace robot3d::render
