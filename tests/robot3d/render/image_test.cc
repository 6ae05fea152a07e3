#include "robot3d/render/image.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "robot3d/common/error.h"
#include "tests/common/error_of.h"
#include "tests/common/scratch_dir.h"

namespace robot3d::render {
namespace {

using ::testing::HasSubstr;

const auto ErrorOf = &test_support::ErrorOf<Error>;

TEST(ImageSizeTest, ParsesWidthTimesHeight) {
  EXPECT_EQ(ParseImageSize("1280x720"), (ImageSize{1280, 720}));
  EXPECT_EQ(ParseImageSize("16X16"), (ImageSize{16, 16}));
  EXPECT_EQ(ParseImageSize("8192x8192"), (ImageSize{8192, 8192}));
}

TEST(ImageSizeTest, RejectsMalformedAndOutOfRangeSizes) {
  for (const char* text : {"12x", "x12", "", "1280", "1280x720x3", "-5x10", "12.5x10", "axb",
                           "1280 x 720", "99999999999x5"}) {
    const std::string message = ErrorOf([&] { ParseImageSize(text); });
    EXPECT_THAT(message, HasSubstr("expected WIDTHxHEIGHT")) << text;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
  for (const char* text : {"0x0", "100000x5", "15x100", "100x8193"}) {
    EXPECT_THAT(ErrorOf([&] { ParseImageSize(text); }), HasSubstr("out of range")) << text;
  }
}

TEST(ImageTest, PixelsAreRowsFromTheTop) {
  Image image(4, 3, {1, 2, 3});
  image.set(3, 2, {200, 100, 50});
  EXPECT_EQ(image.at(0, 0), (Rgb8{1, 2, 3}));
  EXPECT_EQ(image.at(3, 2), (Rgb8{200, 100, 50}));
  // last pixel of the last row is the last three bytes
  EXPECT_EQ(image.data()[image.byte_size() - 3], 200);
  EXPECT_EQ(image.byte_size(), 4u * 3u * 3u);
}

TEST(ImageTest, PasteClipsToTheImage) {
  Image target(5, 5, {0, 0, 0});
  const Image source(3, 3, {9, 9, 9});
  target.Paste(source, 3, -1);
  EXPECT_EQ(target.at(3, 0), (Rgb8{9, 9, 9}));
  EXPECT_EQ(target.at(4, 1), (Rgb8{9, 9, 9}));
  EXPECT_EQ(target.at(4, 2), (Rgb8{0, 0, 0}));
  EXPECT_EQ(target.at(2, 0), (Rgb8{0, 0, 0}));
}

// the mean of the source over the area an output pixel covers, in double precision
double ReferenceArea(const std::vector<std::uint8_t>& rgba, int width, int height, int out_width,
                     int out_height, int x, int y, int channel) {
  const double sx = static_cast<double>(width) / out_width;
  const double sy = static_cast<double>(height) / out_height;
  double sum = 0;
  for (int j = 0; j < height; ++j) {
    const double wy =
        std::max(0.0, std::min<double>((y + 1) * sy, j + 1) - std::max(y * sy, 1.0 * j));
    if (wy <= 0) continue;
    for (int i = 0; i < width; ++i) {
      const double wx =
          std::max(0.0, std::min<double>((x + 1) * sx, i + 1) - std::max(x * sx, 1.0 * i));
      sum += wx * wy * rgba[(static_cast<std::size_t>(j) * width + i) * 4 + channel];
    }
  }
  return sum / (sx * sy);
}

TEST(AreaDownsampleTest, MatchesTheAreaMeanForWholeAndFractionalFactors) {
  std::vector<std::uint16_t> scratch;
  const int out_width = 20, out_height = 14;
  for (const double factor : {1.0, 1.5, 2.0, 2.5, 3.0, 1.3}) {
    const int width = static_cast<int>(std::lround(out_width * factor));
    const int height = static_cast<int>(std::lround(out_height * factor));
    // a pattern with hard edges and gradients; alpha must be ignored
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
    for (int j = 0; j < height; ++j) {
      for (int i = 0; i < width; ++i) {
        std::uint8_t* p = &rgba[(static_cast<std::size_t>(j) * width + i) * 4];
        p[0] = static_cast<std::uint8_t>((i * 37 + j * 11) % 256);
        p[1] = (i / 3 + j / 2) % 2 == 0 ? 255 : 0;
        p[2] = static_cast<std::uint8_t>(j * 255 / height);
        p[3] = static_cast<std::uint8_t>(i);
      }
    }
    Image image(out_width, out_height);
    AreaDownsampleRgba(rgba.data(), width, height, image, scratch);
    for (int y = 0; y < out_height; ++y) {
      for (int x = 0; x < out_width; ++x) {
        const Rgb8 c = image.at(x, y);
        const std::uint8_t got[3] = {c.r, c.g, c.b};
        for (int channel = 0; channel < 3; ++channel) {
          EXPECT_NEAR(got[channel],
                      ReferenceArea(rgba, width, height, out_width, out_height, x, y, channel), 0.6)
              << "factor " << factor << " pixel " << x << "," << y << " channel " << channel;
        }
      }
    }
  }
}

TEST(PngTest, RoundTripsExactly) {
  const test_support::ScratchDir scratch("robot3d-image-test-roundtrip");
  Image image(37, 21);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      image.set(x, y,
                {static_cast<std::uint8_t>(7 * x), static_cast<std::uint8_t>(11 * y),
                 static_cast<std::uint8_t>(x * y)});
    }
  }
  const std::string path = scratch / "a.png";
  WritePng(path, image);
  const Image back = ReadPng(path);
  ASSERT_EQ(back.size(), image.size());
  EXPECT_TRUE(std::equal(back.data(), back.data() + back.byte_size(), image.data()));
  // the PNG signature: the file is a real PNG
  FILE* f = std::fopen(path.c_str(), "rb");
  unsigned char signature[8] = {};
  ASSERT_EQ(std::fread(signature, 1, 8, f), 8u);
  std::fclose(f);
  EXPECT_EQ(signature[1], 'P');
  EXPECT_EQ(signature[2], 'N');
  EXPECT_EQ(signature[3], 'G');
}

TEST(PngTest, UnwritableAndUnreadablePathsAreErrors) {
  const Image image(16, 16);
  // a failed write is the project's write error, "cannot write FILE: reason"
  const auto WriteErrorOf = &test_support::ErrorOf<evorof::Error>;
  const std::string message = WriteErrorOf([&] { WritePng("/nonexistent-dir/x/a.png", image); });
  EXPECT_EQ(message, "cannot write /nonexistent-dir/x/a.png: No such file or directory");
  EXPECT_EQ(WriteErrorOf([&] { WritePng("/dev/full", image); }),
            "cannot write /dev/full: No space left on device");
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_THAT(ErrorOf([&] { ReadPng("/nonexistent-dir/a.png"); }), HasSubstr("cannot read PNG"));
  EXPECT_THAT(ErrorOf([&] { WritePng("/tmp/empty.png", Image()); }), HasSubstr("empty"));
}

TEST(FilmstripTest, PlacesFramesSideBySide) {
  std::vector<Image> frames;
  for (int i = 0; i < 5; ++i)
    frames.emplace_back(40, 30, Rgb8{static_cast<std::uint8_t>(i * 50), 0, 0});
  const Image strip = MakeFilmstrip(frames, {0, 4, {255, 255, 255}});
  EXPECT_EQ(strip.width(), 5 * 40 + 6 * 4);
  EXPECT_EQ(strip.height(), 30 + 2 * 4);
  EXPECT_EQ(strip.at(0, 0), (Rgb8{255, 255, 255}));
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(strip.at(4 + i * 44 + 20, 4 + 15), frames[i].at(0, 0)) << i;
    EXPECT_EQ(strip.at(4 + i * 44 + 40, 19), (Rgb8{255, 255, 255})) << "gap after frame " << i;
  }
  // rows of two: three rows, the last one half empty
  const Image grid = MakeFilmstrip(frames, {2, 0, {1, 1, 1}});
  EXPECT_EQ(grid.size(), (ImageSize{80, 90}));
  EXPECT_EQ(grid.at(50, 75), (Rgb8{1, 1, 1}));
  EXPECT_EQ(grid.at(10, 75), frames[4].at(0, 0));
}

TEST(FilmstripTest, RejectsNoFramesMixedSizesAndHugeStrips) {
  EXPECT_THAT(ErrorOf([] { MakeFilmstrip({}); }), HasSubstr("no frame"));
  EXPECT_THAT(ErrorOf([] {
                MakeFilmstrip({Image(20, 20), Image(20, 21)});
              }),
              HasSubstr("differ in size"));
  std::vector<Image> many(30, Image(1200, 16));
  EXPECT_THAT(ErrorOf([&] { MakeFilmstrip(many); }), HasSubstr("at most 32768"));
}

}  // namespace
}  // namespace robot3d::render
